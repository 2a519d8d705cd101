// benchmarks/table1 — the paper's Table I on this machine, plus Van der Pol and scaling.
//
//   build/benchmarks/table1 [--repeats N] [--no-allocator-tuning] [--out FILE.json]
//
// For each case: cold solves from the paper's initial guess (each a full solve call: NLP
// set-up, Ipopt, result extraction), then warm re-solves from the cold solution, for every
// derivative mode. Reported: median/min/max/p99 wall ms, Ipopt iterations, T. The
// reference figures are the authors' implementation measured on this machine class
// (finite differences, Ipopt 3.11 + MUMPS), quoted in the core issue.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>

#include "bench_stats.hpp"

namespace {

using mintime::Derivatives;
using mintime::Grid;
using mintime::Integrator;

template <class Plant>
bench::Json run_case(const mintime::Problem<Plant>& problem, Derivatives mode, int repeats, bool with_warm,
                     double reference_cold_ms) {
  mintime::SolverOptions options(mintime::SolverBackend::Ipopt);
  options.derivatives = mode;
  mintime::IpoptSolver<Plant> solver(options);
  bench::Samples cold, warm;
  mintime::Solution<Plant> first, last;
  int warm_iterations = 0;
  bool all_solved = true;
  solver.solve(problem);  // creates Ipopt's application once, like a long-running controller
  for (int r = 0; r < repeats; ++r) {
    last = solver.solve(problem);
    all_solved = all_solved && mintime::is_success(last.status);
    cold.add(last.solve_ms);
    if (r == 0) first = last;
  }
  if (with_warm && mintime::is_success(first.status)) {
    for (int r = 0; r < repeats; ++r) {
      const auto again = solver.solve(problem, first);
      all_solved = all_solved && mintime::is_success(again.status);
      warm.add(again.solve_ms);
      warm_iterations = again.iterations;
    }
  }
  bench::Json o;
  o["status"] = mintime::to_string(first.status);
  o["all_solved"] = all_solved;
  o["grid"] = mintime::to_string(problem.grid);
  o["nodes"] = problem.nodes();
  o["integrator"] = mintime::to_string(problem.integrator);
  o["substeps"] = problem.substeps;
  o["interior_checks"] = problem.interior_checks;
  o["derivatives"] = mintime::to_string(mode);
  o["T"] = first.T;
  o["iterations"] = first.iterations;
  o["cold_ms"] = cold.json();
  if (!warm.empty()) {
    o["warm_iterations"] = warm_iterations;
    o["warm_ms"] = warm.json();
  }
  if (reference_cold_ms > 0) {
    o["reference_cold_ms"] = reference_cold_ms;
    o["speedup_vs_reference"] = reference_cold_ms / cold.median();
  }
  std::fprintf(stderr, "%-34s %-17s T=%.5f it=%3d cold median %7.2f ms (min %.2f, max %.2f)", "",
               mintime::to_string(mode), first.T, first.iterations, cold.median(), cold.min(), cold.max());
  if (!warm.empty()) std::fprintf(stderr, "  warm %5.2f ms (%d it)", warm.median(), warm_iterations);
  std::fprintf(stderr, "\n");
  return o;
}

template <class Plant>
bench::Json all_modes(const char* name, const mintime::Problem<Plant>& problem, int repeats,
                      double reference) {
  std::fprintf(stderr, "%s\n", name);
  bench::Json o;
  for (auto mode : {Derivatives::Exact, Derivatives::FiniteDifference, Derivatives::LimitedMemory})
    o[mintime::to_string(mode)] =
        run_case(problem, mode, repeats, true, mode == Derivatives::Exact ? reference : 0.0);
  return o;
}

template <class Plant>
mintime::Problem<Plant> euler(mintime::Problem<Plant> p) {
  p.integrator = Integrator::Euler;
  p.substeps = 1;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20;
  bool tune_allocator = true;
  std::string out;
  if (!bench::parse(
          argc, argv,
          {{"--repeats", &repeats}, {"--no-allocator-tuning", nullptr, nullptr, &tune_allocator, false}},
          out))
    return 2;
  if (repeats < 1) repeats = 1;
  const bool allocator_tuned = tune_allocator && mintime::tune_allocator_for_solver();

  bench::Json cases;
  cases["rocket_dynamic_4_nodes"] =
      all_modes("rocket, dynamic grid, 4 nodes (RK5 x4)", mintime::plants::rocket_problem(3, Grid::Dynamic),
                repeats, 46.0);
  cases["rocket_uniform_4_nodes"] =
      all_modes("rocket, uniform grid, 4 nodes (RK5 x4)", mintime::plants::rocket_problem(3, Grid::Uniform),
                repeats, 0.0);
  cases["rocket_uniform_76_nodes"] =
      all_modes("rocket, uniform grid, 76 nodes (Euler)",
                euler(mintime::plants::rocket_problem(75, Grid::Uniform)), repeats, 45.0);
  cases["van_der_pol_uniform_20_nodes"] =
      all_modes("Van der Pol, uniform grid, 20 nodes (Euler)",
                euler(mintime::plants::van_der_pol_problem(19, Grid::Uniform)), repeats, 0.0);
  auto vdp5 = mintime::plants::van_der_pol_problem(4, Grid::Dynamic);
  vdp5.interior_checks = 9;
  cases["van_der_pol_dynamic_5_nodes"] =
      all_modes("Van der Pol, dynamic grid, 5 nodes (RK4 x50, 9 checks)", vdp5, repeats, 32.0);

  std::fprintf(stderr, "scaling: rocket, uniform grid, Euler\n");
  bench::Json scaling;
  for (int nodes : {76, 200, 500, 1000}) {
    const int reps = nodes <= 200 ? repeats : std::max(3, repeats / 4);
    scaling["nodes_" + std::to_string(nodes)] =
        run_case(euler(mintime::plants::rocket_problem(nodes - 1, Grid::Uniform)), Derivatives::Exact, reps,
                 false, 0.0);
  }
  bench::Json root;
  root["benchmark"] = "table1";
  root["repeats"] = repeats;
  root["allocator_tuned"] = allocator_tuned;
  root["cases"] = cases;
  root["scaling_uniform"] = scaling;
  bench::emit(root, out);
  return 0;
}
