// benchmarks/closed_loop — controller step latency in closed loop, Ipopt and the native solver.
//
//   build/benchmarks/closed_loop [--runs N] [--servo-budget-ms MS] [--probe-seconds S] [--out FILE.json]
//
// The servo of Section III-C (4 nodes, model mismatch, four targets) at 200 Hz with each
// solver, at 1 kHz and 10 kHz with the native one (full warm solves, and the real-time
// iteration with its feedback latency apart), and the rocket with 0.1 s sampling (4 nodes) with
// each solver, all with the controller's real-time settings (wall-clock step budget: 3 ms
// or --servo-budget-ms for Ipopt at 200 Hz, 80% of the period capped at 0.8 ms for the
// native solver). Per step: median, p99 and max wall time of the whole step (shift, solve,
// bookkeeping), iterations, status counts; the first step (the cold initialisation,
// budgeted separately) is reported on its own and excluded from the per-step figures.
//
// The machine's own floor: before the cases, `machine_probe` reads the clock back to back for
// --probe-seconds (10 s) and reports the gaps, i.e. the times this process was not running
// (preempted in the guest or the whole vCPU stalled by the host). No step can be shorter than
// a gap that falls inside it, so a max step above 1 ms is judged against these.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>

#include "bench_stats.hpp"

namespace {

/// Back-to-back steady_clock reads for `seconds`: how often, and how long, the process was
/// held off the CPU. Steps of a closed loop run back to back, so they meet the same gaps.
bench::Json machine_probe(double seconds) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  long long over_200us = 0, over_500us = 0, over_1ms = 0;
  double max_gap_ms = 0.0;
  for (;;) {
    const auto now = Clock::now();
    const double gap_ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    over_200us += gap_ms > 0.2;
    over_500us += gap_ms > 0.5;
    over_1ms += gap_ms > 1.0;
    max_gap_ms = std::max(max_gap_ms, gap_ms);
    if (std::chrono::duration<double>(now - start).count() >= seconds) break;
  }
  std::fprintf(stderr,
               "machine probe, %.0f s of back-to-back clock reads: gaps > 0.2 ms %lld, > 0.5 ms %lld, > 1 ms "
               "%lld, longest %.2f ms\n",
               seconds, over_200us, over_500us, over_1ms, max_gap_ms);
  bench::Json o;
  o["seconds"] = seconds;
  o["gaps_over_0_2_ms"] = over_200us;
  o["gaps_over_0_5_ms"] = over_500us;
  o["gaps_over_1_ms"] = over_1ms;
  o["longest_gap_ms"] = max_gap_ms;
  return o;
}

template <class Plant>
bench::Json summarize(const char* name, const std::vector<mintime::ClosedLoopLog<Plant>>& runs,
                      const std::vector<bool>& reached) {
  bench::Samples step_ms, feedback_ms, iterations, first_ms;
  std::map<std::string, long long> counts;
  mintime::ControlStep<Plant> slowest;
  slowest.step_ms = -1.0;
  long long over_1ms = 0, over_1ms_without_iterations = 0;
  for (const auto& log : runs)
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (i == 0) {
        first_ms.add(log[i].step.step_ms);
        continue;
      }
      if (log[i].step.step_ms > slowest.step_ms) slowest = log[i].step;
      if (log[i].step.step_ms > 1.0) {
        ++over_1ms;
        over_1ms_without_iterations += log[i].step.iterations == 0;
      }
      step_ms.add(log[i].step.step_ms);
      feedback_ms.add(log[i].step.feedback_ms);
      iterations.add(log[i].step.iterations);
      ++counts[mintime::to_string(log[i].step.status)];
    }
  int ok = 0;
  for (bool r : reached) ok += r;
  bench::Json o;
  o["runs"] = static_cast<long long>(runs.size());
  o["runs_reaching_all_targets"] = ok;
  o["step_ms"] = step_ms.json();
  o["feedback_ms"] = feedback_ms.json();  // until u was known: the feedback alone in real-time iteration
  o["iterations_per_step"] = iterations.json();
  o["first_step_ms"] = first_ms.json();
  o["status_counts"] = counts;
  // A step over 1 ms that ran no iteration lost its time before the solver could start one.
  o["steps_over_1_ms"] = over_1ms;
  o["steps_over_1_ms_without_iterations"] = over_1ms_without_iterations;
  // What the slowest step did: tells a solve that overran its budget from a machine hiccup.
  bench::Json slow;
  slow["ms"] = slowest.step_ms;
  slow["status"] = mintime::to_string(slowest.status);
  slow["solver_status"] = mintime::to_string(slowest.solver_status);
  slow["iterations"] = slowest.iterations;
  o["slowest_step"] = slow;
  std::fprintf(stderr,
               "%-28s step ms: median %.4f, p99 %.4f, max %.2f (%s, %d it), %lld over 1 ms | feedback ms: "
               "median %.4f, p99 %.4f | iterations median %.0f max %.0f | first step %.1f ms | %d/%zu runs "
               "reached all targets\n",
               name, step_ms.median(), step_ms.quantile(0.99), step_ms.max(),
               mintime::to_string(slowest.status), slowest.iterations, over_1ms, feedback_ms.median(),
               feedback_ms.quantile(0.99), iterations.median(), iterations.max(), first_ms.median(), ok,
               runs.size());
  return o;
}

using mintime::SolverBackend;
using mintime::plants::Rocket;
using mintime::plants::Servo;

bench::Json servo_case(const char* name, SolverBackend solver, double rate_hz, double budget, int runs,
                       int multi_stage_every = 0, bool real_time_iteration = false, int substeps = 0) {
  int adopted = 0, fewest_nodes = 1 << 20, most_nodes = 0;
  std::vector<mintime::ClosedLoopLog<Servo>> logs;
  std::vector<bool> reached;
  const auto targets = mintime::plants::servo_set_points();
  const double period = 1.0 / rate_hz;
  const int per_target = static_cast<int>(std::lround(2.5 * rate_hz));
  for (int r = 0; r < runs; ++r) {
    mintime::ControllerOptions<Servo> options(solver);
    options.regulation.state_scale << 1.0, 5.0;
    options.sample_time = period;
    options.budgets.step_seconds = budget;
    options.multi_stage.every = multi_stage_every;  // in the background (the default)
    options.real_time.enabled = real_time_iteration;
    mintime::Problem<Servo> model = mintime::plants::servo_controller_problem();
    if (substeps > 0) model.substeps = substeps;
    mintime::Controller<Servo> controller(model, options);
    Servo truth;
    truth.J *= 1.15;
    truth.Fc *= 0.85;
    mintime::ClosedLoopOptions<Servo> sim;
    sim.sample_time = period;
    sim.duration = 10.0;
    sim.substeps = std::max(1, static_cast<int>(std::lround(period / 1e-3)));
    std::vector<mintime::TargetCommand<Servo>> commands;
    for (std::size_t i = 0; i < targets.size(); ++i)
      commands.push_back({2.5 * i, Eigen::Vector2d(targets[i], 0.0)});
    logs.push_back(mintime::simulate_closed_loop(truth, controller, Eigen::Vector2d(0, 0), commands, sim));
    bool all = true;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const auto& s = logs.back()[(i + 1) * static_cast<std::size_t>(per_target) - 1];
      all = all && std::abs(s.x(0) - targets[i]) < 0.01 && std::abs(s.x(1)) < 0.01;
    }
    reached.push_back(all);
    for (const auto& sample : logs.back()) {
      adopted += sample.step.adopted_search;
      if (sample.step.nodes > 0) {
        fewest_nodes = std::min(fewest_nodes, sample.step.nodes);
        most_nodes = std::max(most_nodes, sample.step.nodes);
      }
    }
  }
  bench::Json o = summarize(name, logs, reached);
  o["solver"] = mintime::to_string(solver);
  o["rate_hz"] = rate_hz;
  if (multi_stage_every > 0) {
    o["multi_stage_every"] = multi_stage_every;
    o["adopted_grids"] = adopted;
    o["nodes_min"] = fewest_nodes;
    o["nodes_max"] = most_nodes;
    std::fprintf(stderr, "  multi-stage every %d steps beside the loop: %d grids adopted, nodes %d to %d\n",
                 multi_stage_every, adopted, fewest_nodes, most_nodes);
  }
  o["step_budget_ms"] = budget * 1e3;
  o["real_time_iteration"] = real_time_iteration;
  o["model_substeps"] = substeps > 0 ? substeps : mintime::plants::servo_controller_problem().substeps;
  return o;
}

bench::Json rocket_case(const char* name, SolverBackend solver, double budget, int runs) {
  std::vector<mintime::ClosedLoopLog<Rocket>> logs;
  std::vector<bool> reached;
  for (int r = 0; r < runs; ++r) {
    const auto problem = mintime::plants::rocket_controller_problem();
    mintime::ControllerOptions<Rocket> options(solver);
    options.regulation.state_scale << 10.0, 1.7, 1.0;
    options.sample_time = 0.1;
    options.budgets.step_seconds = budget;
    mintime::Controller<Rocket> controller(problem, options);
    mintime::ClosedLoopOptions<Rocket> sim;
    sim.sample_time = 0.1;
    sim.duration = 9.0;
    sim.substeps = 20;
    logs.push_back(mintime::simulate_closed_loop(Rocket{}, controller, Eigen::Vector3d(0, 0, 1),
                                                 {{0.0, Eigen::Vector3d(10.0, 0.0, 0.0)}}, sim));
    const auto& last = logs.back().back();
    double vmax = 0;
    for (const auto& s : logs.back()) vmax = std::max(vmax, s.x(1));
    reached.push_back(std::abs(last.x(0) - 10.0) < 1e-2 && std::abs(last.x(1)) < 1e-2 && vmax <= 1.7 + 1e-3);
  }
  bench::Json o = summarize(name, logs, reached);
  o["solver"] = mintime::to_string(solver);
  o["step_budget_ms"] = budget * 1e3;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  double budget_ms = 3.0, probe_seconds = 10.0;
  std::string out;
  if (!bench::parse(argc, argv,
                    {{"--runs", &runs},
                     {"--servo-budget-ms", nullptr, &budget_ms},
                     {"--probe-seconds", nullptr, &probe_seconds}},
                    out))
    return 2;
  runs = std::max(1, runs);
  mintime::tune_allocator_for_solver();

  bench::Json root;
  root["benchmark"] = "closed_loop";
  root["runs"] = runs;
  root["servo_step_budget_ms"] = budget_ms;
  root["machine_probe"] = machine_probe(probe_seconds);
  root["servo_200hz_4_nodes"] =
      servo_case("servo, 200 Hz, ipopt", SolverBackend::Ipopt, 200.0, budget_ms * 1e-3, runs);
  root["servo_200hz_4_nodes_native"] =
      servo_case("servo, 200 Hz, native", SolverBackend::Native, 200.0, 0.8e-3, runs);
  root["servo_1khz_4_nodes_native"] =
      servo_case("servo, 1 kHz, native", SolverBackend::Native, 1000.0, 0.8e-3, runs);
  // The same loops with a multi-stage step every 0.2 s run beside them (its own time is not
  // the step's): the step times must stay within the same budgets.
  root["servo_200hz_multi_stage"] = servo_case("servo, 200 Hz, ipopt, multi-stage every 40 steps",
                                               SolverBackend::Ipopt, 200.0, budget_ms * 1e-3, runs, 40);
  root["servo_1khz_multi_stage_native"] = servo_case("servo, 1 kHz, native, multi-stage every 200 steps",
                                                     SolverBackend::Native, 1000.0, 0.8e-3, runs, 200);
  // 10 kHz: a full warm solve per sample against the real-time iteration (one Newton step
  // per sample, prepared after the previous one), both within 80 % of the 0.1 ms period.
  root["servo_10khz_4_nodes_native"] =
      servo_case("servo, 10 kHz, native", SolverBackend::Native, 1e4, 0.8e-4, runs);
  root["servo_10khz_real_time_iteration"] = servo_case("servo, 10 kHz, native, real-time iteration",
                                                       SolverBackend::Native, 1e4, 0.8e-4, runs, 0, true);
  // RK5 x 5 instead of x 10 in the model: half the cost; verified on the 0 -> 1 rad move, not on
  // this loop's longer ones, whose plans miss the target by up to 5e-3 rad (benchmarks/integrators;
  // the loop applies them within inaccurate_plan_tolerance).
  root["servo_10khz_real_time_iteration_rk5x5"] =
      servo_case("servo, 10 kHz, native, real-time iteration, RK5 x 5", SolverBackend::Native, 1e4, 0.8e-4,
                 runs, 0, true, 5);
  root["servo_1khz_real_time_iteration"] = servo_case("servo, 1 kHz, native, real-time iteration",
                                                      SolverBackend::Native, 1000.0, 0.8e-3, runs, 0, true);
  root["rocket_10hz_4_nodes"] = rocket_case("rocket, 10 Hz, ipopt", SolverBackend::Ipopt, 0.05, runs);
  root["rocket_10hz_4_nodes_native"] =
      rocket_case("rocket, 10 Hz, native", SolverBackend::Native, 0.8e-3, runs);
  bench::emit(root, out);
  return 0;
}
