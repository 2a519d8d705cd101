// benchmarks/zoo — every problem of the zoo (plants/zoo.hpp) on both solvers, against optima
// computed without this library.
//
//   build/benchmarks/zoo [--only NAME_PART] [--no-closed-loop] [--no-multi-stage] [--out FILE.json]
//
// Per problem and solver: cold solves from the default start on the minimal grid (one
// interval per arc) and on 10 and 20 intervals; the multi-stage search from 20 nodes; and,
// where the target is an equilibrium, a closed loop with a 5 % weaker actuator than the model
// and measurement noise. Each cold solve gets a verdict:
//   optimum          success and |T - T*| <= tolerance·T*
//   local_minimum    success, T above the optimum (a worse local solution)
//   wrong_success    success but the fine re-simulation misses the target or a bound, or
//                    T below T* (impossible for a correct plan)
//   <status>         no success: the solver's status (infeasible, max_iterations, ...)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mintime/mintime.hpp>
#include <mintime/plants/zoo.hpp>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace {

using mintime::SolverBackend;

/// The simulated "true" plant of a closed loop: the model with a weaker actuator.
template <class Plant>
struct WeakerActuator {
  static constexpr int nx = Plant::nx;
  static constexpr int nu = Plant::nu;
  Plant plant;
  double gain = 0.95;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    const Eigen::Matrix<T, nu, 1> weaker = u * gain;
    plant(x, weaker, dx);
  }
};

struct Tally {
  int cases = 0;
  std::map<std::string, int> verdicts;
  bench::Samples ms;
  bench::Json json() const { return {{"cases", cases}, {"verdicts", verdicts}, {"solve_ms", ms.json()}}; }
};
std::map<std::string, Tally> tallies;  // per solver

template <class Plant>
std::string verdict(const mintime::plants::ZooProblem<Plant>& z, const mintime::Problem<Plant>& p,
                    const mintime::Solution<Plant>& s) {
  if (!mintime::is_success(s.status)) return mintime::to_string(s.status);
  const auto check = mintime::resimulate(p, s);
  if (!check.finite || check.target_error > 1e-3 || check.bound_violation > 1e-4) return "wrong_success";
  const double rel = (s.T - z.optimal_time) / z.optimal_time;
  if (std::abs(rel) <= z.tolerance) return "optimum";
  return rel > 0 ? "local_minimum" : "wrong_success";
}

template <class Plant>
bench::Json cold_solves(const mintime::plants::ZooProblem<Plant>& z, SolverBackend backend) {
  bench::Json grids = bench::Json::array();
  mintime::Solver<Plant> solver{mintime::SolverOptions(backend)};
  std::vector<int> sizes{z.arcs, 10, 20};
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  for (int intervals : sizes) {
    auto p = z.problem;
    p.intervals = intervals;
    const auto s = solver.solve(p);
    const std::string v = verdict(z, p, s);
    auto& t = tallies[mintime::to_string(backend)];
    ++t.cases;
    ++t.verdicts[v];
    t.ms.add(s.solve_ms);
    std::fprintf(stderr, "  %-7s %2d intervals: %-16s T = %-12.8g (T* %.8g) %3d it %8.2f ms\n",
                 mintime::to_string(backend), intervals, v.c_str(), s.T, z.optimal_time, s.iterations,
                 s.solve_ms);
    grids.push_back(
        {{"intervals", intervals},
         {"verdict", v},
         {"status", mintime::to_string(s.status)},
         {"T", std::isfinite(s.T) ? s.T : -1.0},
         {"relative_error", std::isfinite(s.T) ? std::abs(s.T - z.optimal_time) / z.optimal_time : -1.0},
         {"iterations", s.iterations},
         {"solve_ms", s.solve_ms}});
  }
  return grids;
}

template <class Plant>
bench::Json multi_stage(const mintime::plants::ZooProblem<Plant>& z, SolverBackend backend) {
  mintime::MultiStageSolver<Plant> search{mintime::SolverOptions(backend)};
  auto p = z.problem;
  p.intervals = 19;
  const auto r = search.solve(p);
  const bool ok = mintime::is_success(r.solution.status);
  const double rel = ok ? std::abs(r.solution.T - z.optimal_time) / z.optimal_time : -1.0;
  std::fprintf(stderr,
               "  %-7s multi-stage from 20 nodes: %s, %d nodes (n* = %d), T = %.8g, %d solves, %.0f ms\n",
               mintime::to_string(backend), mintime::to_string(r.solution.status), r.solution.nodes(),
               z.arcs + 1, r.solution.T, r.nlp_solves(), r.wall_ms);
  return {{"status", mintime::to_string(r.solution.status)},
          {"nodes", r.solution.nodes()},
          {"minimal_nodes", z.arcs + 1},
          {"T", ok ? r.solution.T : -1.0},
          {"relative_error", rel},
          {"solves", r.nlp_solves()},
          {"wall_ms", r.wall_ms}};
}

template <class Plant>
bench::Json closed_loop(const mintime::plants::ZooProblem<Plant>& z, SolverBackend backend) {
  auto p = z.problem;
  p.intervals = z.arcs + 1;
  mintime::ControllerOptions<Plant> options(backend);
  const double period = z.optimal_time / 200.0;
  options.sample_time = period;
  options.budgets.step_seconds = std::min(0.8 * period, 5e-3);
  z.regulation.apply_to(options);
  mintime::Controller<Plant> controller(p, options);
  mintime::ClosedLoopOptions<Plant> sim;
  sim.sample_time = period;
  sim.duration = 4.0 * z.optimal_time + 1.0;
  sim.measurement_noise = mintime::StateOf<Plant>::Constant(1e-4);
  WeakerActuator<Plant> truth{p.plant, 0.95};
  const auto log = mintime::simulate_closed_loop(truth, controller, p.start, {{0.0, p.target}}, sim);
  std::map<std::string, int> counts;
  double settle_time = -1.0;
  for (const auto& sample : log) {
    ++counts[mintime::to_string(sample.step.status)];
    const double error = (sample.x - p.target).template lpNorm<Eigen::Infinity>();
    if (error > 0.02) settle_time = -1.0;
    else if (settle_time < 0) settle_time = sample.t;
  }
  const double final_error = (log.back().x - p.target).template lpNorm<Eigen::Infinity>();
  const bool settled = final_error <= 0.02;
  const int no_plan = counts.count("no_plan") ? counts["no_plan"] : 0;
  std::fprintf(stderr,
               "  %-7s closed loop: %s (final error %.2e, within 0.02 from t = %.3g, T* %.4g), no_plan %d of "
               "%zu steps\n",
               mintime::to_string(backend), settled ? "settled" : "NOT settled", final_error, settle_time,
               z.optimal_time, no_plan, log.size());
  return {{"settled", settled},  {"final_error", final_error}, {"settle_time", settle_time},
          {"steps", log.size()}, {"no_plan_steps", no_plan},   {"step_status_counts", counts}};
}

}  // namespace

int main(int argc, char** argv) {
  bool no_closed_loop = false, no_multi_stage = false;
  std::string out, only;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--only" && i + 1 < argc) only = argv[++i];
    else rest.push_back(argv[i]);
  }
  if (!bench::parse(static_cast<int>(rest.size()), rest.data(),
                    {{"--no-closed-loop", nullptr, nullptr, &no_closed_loop},
                     {"--no-multi-stage", nullptr, nullptr, &no_multi_stage}},
                    out))
    return 2;
  mintime::tune_allocator_for_solver();
  bench::Json problems = bench::Json::array();
  mintime::plants::for_each_zoo_problem([&](const auto& z) {
    if (!only.empty() && z.name.find(only) == std::string::npos) return;
    std::fprintf(stderr, "%s (T* = %.10g, %d arcs; %s)\n", z.name.c_str(), z.optimal_time, z.arcs,
                 z.features.c_str());
    bench::Json o{
        {"name", z.name}, {"optimal_time", z.optimal_time}, {"arcs", z.arcs}, {"features", z.features}};
    for (SolverBackend b : {SolverBackend::Ipopt, SolverBackend::Native}) {
      bench::Json per;
      per["cold"] = cold_solves(z, b);
      if (!no_multi_stage) per["multi_stage_from_20_nodes"] = multi_stage(z, b);
      if (!no_closed_loop && z.settles) per["closed_loop"] = closed_loop(z, b);
      o[mintime::to_string(b)] = per;
    }
    problems.push_back(o);
  });
  bench::Json summary;
  for (const auto& [name, t] : tallies) {
    summary[name] = t.json();
    std::fprintf(stderr, "%s: %d cold solves:", name.c_str(), t.cases);
    for (const auto& [v, c] : t.verdicts) std::fprintf(stderr, " %s %d", v.c_str(), c);
    std::fprintf(stderr, "\n");
  }
  bench::emit({{"benchmark", "zoo"}, {"summary", summary}, {"problems", problems}}, out);
  return 0;
}
