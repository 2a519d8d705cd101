// benchmarks/stress — every answer verified or refused, on random problems.
//
//   build/benchmarks/stress [--cases N] [--closed-loop-runs N] [--seed S] [--native] [--out FILE.json]
//
// --native runs everything on the native interior-point solver (controller: 0.8 ms step and
// cold budgets) instead of Ipopt.
//
// For the rocket, Van der Pol, the servo and a held-out double integrator with a velocity
// bound: N random start/target pairs from a seeded generator (inside the bounds, near them,
// and some made unreachable by a short ΔT_max), solved open loop on the dynamic grid, plus a
// multi-stage subset; closed-loop runs with model mismatch, noise and a target change mid-run,
// for the servo and the rocket and for two zoo plants (the pendulum swing-up, the stiff lag;
// one run for every five of the paper's).
//
// A "wrong success" is a success whose independent fine re-simulation (RK4, >= 1000 steps per
// interval) misses the target by more than 1e-3 or a bound by more than 1e-4: must be 0.
// Crashes (exceptions escaping, non-finite controls) must be 0. Every failure carries a status.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mintime/mintime.hpp>
#include <mintime/plants/held_out_plants.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <mintime/plants/zoo.hpp>
#include <random>
#include <string>

#include "bench_stats.hpp"
#include "stress_problems.hpp"

namespace {

struct Tally {
  int cases = 0, verified = 0, wrong = 0, crashes = 0, known_optimum_misses = 0;
  std::map<std::string, long long> status;
  bench::Samples solve_ms;
  bench::Json json() const {
    bench::Json o;
    o["cases"] = cases;
    o["verified_successes"] = verified;
    o["wrong_successes"] = wrong;
    o["crashes"] = crashes;
    o["status_counts"] = status;
    o["solve_ms_median"] = solve_ms.median();
    o["solve_ms_p99"] = solve_ms.quantile(0.99);
    o["solve_ms_max"] = solve_ms.max();
    o["known_optimum_misses"] = known_optimum_misses;
    return o;
  }
};

template <class Plant>
void record(Tally& t, const mintime::Problem<Plant>& p, const mintime::Solution<Plant>& s, double ms) {
  ++t.cases;
  ++t.status[mintime::to_string(s.status)];
  t.solve_ms.add(ms);
  if (!mintime::is_success(s.status)) return;
  const auto check = mintime::resimulate(p, s);
  const bool good = check.finite && check.target_error <= 1e-3 && check.bound_violation <= 1e-4;
  good ? ++t.verified : ++t.wrong;
}

using stress_problems::draw;
using stress_problems::uniform;

/// The solver under test (--native: the native interior point; default Ipopt).
mintime::SolverOptions solver_options;

template <class Plant, class Make>
std::pair<Tally, Tally> open_loop(Make make, int cases, int multi_stage_cases, std::mt19937& rng) {
  Tally single, multi;
  mintime::Solver<Plant> solver(solver_options);
  mintime::MultiStageOptions staged_options;
  staged_options.max_wall_seconds = 10.0;  // the cap a real application would set
  mintime::MultiStageSolver<Plant> staged(solver_options, staged_options);
  for (int i = 0; i < cases; ++i) {
    mintime::Problem<Plant> p = make(rng);
    if (i % 10 == 9) p.interval_max = 0.05;  // unreachable within 3 intervals of 0.05 s
    try {
      const auto s = solver.solve(p);
      record(single, p, s, s.solve_ms);
      if (i < multi_stage_cases) {
        const auto m = staged.solve(p);
        record(multi, p, m.solution, m.wall_ms);
      }
    } catch (...) {
      ++single.crashes;
    }
  }
  return {single, multi};
}

template <class Plant, class Make>
bench::Json closed_loop(const char* name, Make make, int runs, std::mt19937& rng) {
  bench::Samples latency;
  int reached = 0, crashes = 0, non_finite = 0;
  std::map<std::string, long long> counts;
  for (int r = 0; r < runs; ++r) {
    try {
      auto setup = make(rng);  // {problem, options, truth, sim, x0, commands, tolerance}
      setup.options.solver = mintime::ControllerOptions<Plant>::realtime_solver(solver_options.backend);
      if (solver_options.backend == mintime::SolverBackend::Native)  // the native real-time budgets
        setup.options.budgets.step_seconds = setup.options.budgets.cold_seconds = 0.8e-3;
      mintime::Controller<Plant> controller(setup.problem, setup.options);
      const auto log =
          mintime::simulate_closed_loop(setup.truth, controller, setup.x0, setup.commands, setup.sim);
      for (std::size_t i = 1; i < log.size(); ++i) {
        latency.add(log[i].step.step_ms);
        ++counts[mintime::to_string(log[i].step.status)];
        if (!log[i].u.allFinite()) ++non_finite;
      }
      const auto& last = log.back();
      bool ok = true;
      for (int k = 0; k < Plant::nx; ++k)
        if (!setup.problem.target_free[static_cast<std::size_t>(k)])
          ok = ok && std::abs(last.x[k] - setup.commands.back().target[k]) < setup.tolerance;
      reached += ok;
    } catch (...) {
      ++crashes;
    }
  }
  bench::Json o;
  o["runs"] = runs;
  o["final_target_reached"] = reached;
  o["crashes"] = crashes;
  o["non_finite_controls"] = non_finite;
  o["status_counts"] = counts;
  o["step_ms_median"] = latency.median();
  o["step_ms_p99"] = latency.quantile(0.99);
  o["step_ms_max"] = latency.max();
  std::fprintf(stderr,
               "%-18s closed loop: %d runs, final target reached in %d, crashes %d, non-finite controls %d, "
               "step ms median %.2f p99 %.2f max %.2f\n",
               name, runs, reached, crashes, non_finite, latency.median(), latency.quantile(0.99),
               latency.max());
  return o;
}

template <class Plant>
struct ClosedLoopSetup {
  mintime::Problem<Plant> problem;
  mintime::ControllerOptions<Plant> options;
  Plant truth;
  mintime::ClosedLoopOptions<Plant> sim;
  mintime::StateOf<Plant> x0;
  std::vector<mintime::TargetCommand<Plant>> commands;
  double tolerance;
};

void print(const char* name, const Tally& t) {
  std::fprintf(
      stderr,
      "%-28s %4d cases: %4d verified successes, %d wrong successes, %d crashes, solve ms p99 %.1f max %.1f |",
      name, t.cases, t.verified, t.wrong, t.crashes, t.solve_ms.quantile(0.99), t.solve_ms.max());
  for (const auto& [k, v] : t.status) std::fprintf(stderr, " %s %lld", k.c_str(), v);
  std::fprintf(stderr, "\n");
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 300, cl_runs = 50, ms_cases = 20, seed_option = 2026;
  bool native = false;
  std::string out;
  if (!bench::parse(argc, argv,
                    {{"--cases", &cases},
                     {"--multi-stage-cases", &ms_cases},
                     {"--closed-loop-runs", &cl_runs},
                     {"--seed", &seed_option},
                     {"--native", nullptr, nullptr, &native}},
                    out))
    return 2;
  if (native) solver_options.backend = mintime::SolverBackend::Native;
  cases = std::max(1, cases);
  const unsigned seed = static_cast<unsigned>(seed_option);
  mintime::tune_allocator_for_solver();
  std::mt19937 rng(seed);
  using namespace mintime::plants;

  auto rocket = stress_problems::random_rocket;
  auto vdp = stress_problems::random_van_der_pol;
  auto servo = stress_problems::random_servo;
  double_integrator_problem(1.0, 1.0);  // the held-out plant is checked against its closed form below

  bench::Json root, open;
  root["benchmark"] = "stress";
  root["seed"] = static_cast<long long>(seed);
  root["solver"] = mintime::to_string(solver_options.backend);
  auto [r1, r2] = open_loop<Rocket>(rocket, cases, ms_cases, rng);
  auto [v1, v2] = open_loop<VanDerPol>(vdp, cases, ms_cases, rng);
  auto [s1, s2] = open_loop<Servo>(servo, cases, ms_cases, rng);
  print("rocket, dynamic grid", r1);
  print("rocket, multi-stage", r2);
  print("Van der Pol, dynamic grid", v1);
  print("Van der Pol, multi-stage", v2);
  print("servo, dynamic grid", s1);
  print("servo, multi-stage", s2);

  // Held out: the double integrator with a velocity bound has a closed-form optimum.
  Tally di;
  mintime::Solver<DoubleIntegrator> di_solver(solver_options);
  for (int i = 0; i < cases; ++i) {
    const double d = uniform(rng, -6, 6), vmax = uniform(rng, 0.5, 2.0);
    if (std::abs(d) < 0.05) continue;
    const auto p = double_integrator_problem(d, vmax);
    const auto s = di_solver.solve(p);
    record(di, p, s, s.solve_ms);
    if (mintime::is_success(s.status) && std::abs(s.T - double_integrator_optimal_time(d, vmax)) > 1e-5)
      ++di.known_optimum_misses;
  }
  print("double integrator (held out)", di);
  std::fprintf(stderr, "double integrator: %d successes differ from the closed-form optimum by > 1e-5 s\n",
               di.known_optimum_misses);

  open["rocket_dynamic"] = r1.json();
  open["rocket_multi_stage"] = r2.json();
  open["van_der_pol_dynamic"] = v1.json();
  open["van_der_pol_multi_stage"] = v2.json();
  open["servo_dynamic"] = s1.json();
  open["servo_multi_stage"] = s2.json();
  open["double_integrator_dynamic"] = di.json();
  root["open_loop"] = open;

  bench::Json cl;
  cl["servo"] = closed_loop<Servo>(
      "servo",
      [](std::mt19937& g) {
        ClosedLoopSetup<Servo> s{servo_controller_problem(),      {}, Servo{}, {},
                                 mintime::StateOf<Servo>::Zero(), {}, 0.01};
        s.options.regulation.state_scale << 1.0, 5.0;
        s.options.sample_time = 0.005;
        s.truth.J *= uniform(g, 0.9, 1.2);
        s.truth.Fc *= uniform(g, 0.8, 1.1);
        s.sim.sample_time = 0.005;
        s.sim.duration = 4.5;
        s.sim.substeps = 5;
        s.sim.measurement_noise << 1e-4, 1e-3;
        s.sim.seed = static_cast<unsigned>(g());
        s.x0 << uniform(g, -1, 1), 0.0;
        s.commands = {{0.0, mintime::StateOf<Servo>(uniform(g, -3, 3), 0.0)},
                      {1.5, mintime::StateOf<Servo>(uniform(g, -3, 3), 0.0)}};
        return s;
      },
      cl_runs, rng);
  cl["rocket"] = closed_loop<Rocket>(
      "rocket",
      [](std::mt19937& g) {
        ClosedLoopSetup<Rocket> s{rocket_controller_problem(),       {}, Rocket{}, {},
                                  mintime::StateOf<Rocket>(0, 0, 1), {}, 0.02};
        s.options.regulation.state_scale << 10.0, 1.7, 1.0;
        s.options.sample_time = 0.1;
        s.options.budgets.step_seconds = 0.05;
        s.sim.sample_time = 0.1;
        s.sim.duration = 14.0;
        s.sim.substeps = 20;
        s.sim.measurement_noise << 1e-4, 1e-4, 0.0;
        s.sim.seed = static_cast<unsigned>(g());
        const double first = uniform(g, 3, 6);
        s.commands = {{0.0, mintime::StateOf<Rocket>(first, 0, 0)},
                      {2.0, mintime::StateOf<Rocket>(first + uniform(g, 1, 4), 0, 0)}};
        return s;
      },
      cl_runs, rng);
  // Zoo plants beyond the paper (plants/zoo.hpp): a swing-up with a pumping optimum and a
  // stiff actuator lag, with a mismatched model and noise.
  const int zoo_runs = std::max(1, cl_runs / 5);
  cl["pendulum_swing_up"] = closed_loop<Pendulum>(
      "pendulum swing-up",
      [](std::mt19937& g) {
        const auto z = zoo_pendulum_swing_up();
        ClosedLoopSetup<Pendulum> s{z.problem, {},  Pendulum{}, {}, mintime::StateOf<Pendulum>::Zero(),
                                    {},        0.02};
        s.problem.intervals = z.arcs + 1;
        s.problem.interval_max = 10.0;
        s.options.sample_time = 0.04;
        s.truth.gravity = uniform(g, 0.95, 1.05);
        s.sim.sample_time = 0.04;
        s.sim.duration = 25.0;
        s.sim.substeps = 8;
        s.sim.measurement_noise << 1e-4, 1e-4;
        s.sim.seed = static_cast<unsigned>(g());
        s.x0 << uniform(g, -0.1, 0.1), 0.0;
        s.commands = {{0.0, z.problem.target}};
        return s;
      },
      zoo_runs, rng);
  cl["stiff_lag"] = closed_loop<LaggedDoubleIntegrator>(
      "stiff lag",
      [](std::mt19937& g) {
        const auto z = zoo_stiff_lag();
        ClosedLoopSetup<LaggedDoubleIntegrator> s{
            z.problem, {},  LaggedDoubleIntegrator{}, {}, mintime::StateOf<LaggedDoubleIntegrator>::Zero(),
            {},        0.02};
        s.problem.intervals = z.arcs + 1;
        s.problem.substeps = 50;
        s.problem.interval_max = 2.0;
        s.options.sample_time = 0.01;
        z.regulation.apply_to(s.options);
        s.truth.lag *= uniform(g, 0.8, 1.5);
        s.sim.sample_time = 0.01;
        s.sim.duration = 8.0;
        s.sim.substeps = 4;
        s.sim.measurement_noise << 1e-4, 1e-4, 1e-4;
        s.sim.seed = static_cast<unsigned>(g());
        const double first = uniform(g, 0.5, 1.5);
        s.commands = {{0.0, mintime::StateOf<LaggedDoubleIntegrator>(first, 0, 0)},
                      {4.0, mintime::StateOf<LaggedDoubleIntegrator>(first + uniform(g, -1, 1), 0, 0)}};
        return s;
      },
      zoo_runs, rng);
  root["closed_loop"] = cl;

  bench::emit(root, out);
  return 0;
}
