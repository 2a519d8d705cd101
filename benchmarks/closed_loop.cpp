// benchmarks/closed_loop — controller step latency in closed loop.
//
//   build/benchmarks/closed_loop [--runs N] [--servo-budget-ms MS] [--out FILE.json]
//
// The servo of Section III-C at 200 Hz (4 nodes, model mismatch, four targets) and the rocket
// with 0.1 s sampling (4 nodes), each with the controller's real-time settings (wall-clock
// step budget). Per step: median, p99 and max wall time of the whole step (shift, solve,
// bookkeeping), Ipopt iterations, status counts; the first step (the cold initialisation,
// budgeted separately) is reported on its own and excluded from the per-step figures.
#include <algorithm>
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

template <class Plant>
examples::JsonObject summarize(const char* name, const std::vector<mintime::ClosedLoopLog<Plant>>& runs,
                               const std::vector<bool>& reached) {
  bench::Samples step_ms, iterations, first_ms;
  std::map<std::string, long long> counts;
  for (const auto& log : runs)
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (i == 0) {
        first_ms.add(log[i].step.step_ms);
        continue;
      }
      step_ms.add(log[i].step.step_ms);
      iterations.add(log[i].step.iterations);
      ++counts[mintime::to_string(log[i].step.status)];
    }
  int ok = 0;
  for (bool r : reached) ok += r;
  examples::JsonObject status;
  for (const auto& [k, v] : counts) status.integer(k, v);
  examples::JsonObject o;
  o.integer("runs", static_cast<long long>(runs.size())).integer("runs_reaching_all_targets", ok);
  o.object("step_ms", step_ms.json()).object("iterations_per_step", iterations.json());
  o.object("first_step_ms", first_ms.json()).object("status_counts", status);
  std::fprintf(stderr, "%-28s step ms: median %.2f, p99 %.2f, max %.2f | iterations median %.0f max %.0f | first step %.1f ms | %d/%zu runs reached all targets\n",
               name, step_ms.median(), step_ms.quantile(0.99), step_ms.max(), iterations.median(), iterations.max(),
               first_ms.median(), ok, runs.size());
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  double budget_ms = 3.0;
  std::string out;
  if (!bench::parse(argc, argv, {{"--runs", &runs}, {"--servo-budget-ms", nullptr, &budget_ms}}, out)) return 2;
  runs = std::max(1, runs);
  const double budget = budget_ms * 1e-3;
  mintime::tune_allocator_for_solver();
  using mintime::plants::Rocket;
  using mintime::plants::Servo;

  // Servo, 200 Hz, 4 nodes, the plant with 15% more inertia and 15% less friction.
  std::vector<mintime::ClosedLoopLog<Servo>> servo_runs;
  std::vector<bool> servo_reached;
  const auto targets = mintime::plants::servo_set_points();
  for (int r = 0; r < runs; ++r) {
    const auto problem = mintime::plants::servo_controller_problem();
    mintime::ControllerOptions<Servo> options;
    options.state_scale << 1.0, 5.0;
    options.sample_time = 0.005;
    options.step_budget_seconds = budget;
    mintime::Controller<Servo> controller(problem, options);
    Servo truth;
    truth.J *= 1.15;
    truth.Fc *= 0.85;
    mintime::ClosedLoopOptions<Servo> sim;
    sim.sample_time = 0.005;
    sim.duration = 10.0;
    sim.substeps = 5;
    std::vector<mintime::TargetCommand<Servo>> commands;
    for (std::size_t i = 0; i < targets.size(); ++i) commands.push_back({2.5 * i, Eigen::Vector2d(targets[i], 0.0)});
    servo_runs.push_back(mintime::simulate_closed_loop(truth, controller, Eigen::Vector2d(0, 0), commands, sim));
    bool all = true;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const auto& s = servo_runs.back()[(i + 1) * 500 - 1];
      all = all && std::abs(s.x(0) - targets[i]) < 0.01 && std::abs(s.x(1)) < 0.01;
    }
    servo_reached.push_back(all);
  }

  // Rocket, 0.1 s sampling, 4 nodes.
  std::vector<mintime::ClosedLoopLog<Rocket>> rocket_runs;
  std::vector<bool> rocket_reached;
  for (int r = 0; r < runs; ++r) {
    auto problem = mintime::plants::rocket_problem(3);
    problem.substeps = 20;
    problem.interval_max = 20.0;
    mintime::ControllerOptions<Rocket> options;
    options.state_scale << 10.0, 1.7, 1.0;
    options.sample_time = 0.1;
    options.step_budget_seconds = 0.05;
    mintime::Controller<Rocket> controller(problem, options);
    mintime::ClosedLoopOptions<Rocket> sim;
    sim.sample_time = 0.1;
    sim.duration = 9.0;
    sim.substeps = 20;
    rocket_runs.push_back(mintime::simulate_closed_loop(Rocket{}, controller, Eigen::Vector3d(0, 0, 1),
                                                        {{0.0, Eigen::Vector3d(10.0, 0.0, 0.0)}}, sim));
    const auto& last = rocket_runs.back().back();
    double vmax = 0;
    for (const auto& s : rocket_runs.back()) vmax = std::max(vmax, s.x(1));
    rocket_reached.push_back(std::abs(last.x(0) - 10.0) < 1e-2 && std::abs(last.x(1)) < 1e-2 && vmax <= 1.7 + 1e-3);
  }

  examples::JsonObject root;
  root.string("benchmark", "closed_loop").integer("runs", runs).number("servo_step_budget_ms", budget * 1e3);
  root.object("servo_200hz_4_nodes", summarize("servo, 200 Hz, 4 nodes", servo_runs, servo_reached));
  root.object("rocket_10hz_4_nodes", summarize("rocket, 10 Hz, 4 nodes", rocket_runs, rocket_reached));
  bench::emit(root, out);
  return 0;
}
