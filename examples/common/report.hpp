#pragma once
// examples/common/report.hpp — how the examples show an open-loop result: a summary with one
// row per shooting node, or with --json one JSON object; with --plot also the figure. Both
// include mintime::resimulate's check of the plan, independent of the solver.
//
//   const auto solution = mintime::Solver<Rocket>(flags.solver).solve(problem);
//   return examples::report(info, flags, problem, solution);  // the exit status

#include <mintime/mintime.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "flags.hpp"
#include "plot.hpp"

namespace examples {

/// Keys in the order written: nlohmann::json would sort them.
using Json = nlohmann::ordered_json;

template <class Derived>
std::vector<double> to_vector(const Eigen::MatrixBase<Derived>& v) {
  return std::vector<double>(v.derived().data(), v.derived().data() + v.size());
}

template <class Vector>
Json rows(const std::vector<Vector>& vectors) {
  Json out = Json::array();
  for (const auto& v : vectors) out.push_back(to_vector(v));
  return out;
}

/// "dynamic grid, 4 nodes / 3 intervals, rk5 x 4 substeps, 0 interior checks, exact derivatives, ipopt"
template <class Plant>
std::string describe_setup(const mintime::Problem<Plant>& problem, const mintime::SolverOptions& solver) {
  return format("%s grid, %d nodes / %d intervals, %s x %d substeps, %d interior checks, %s derivatives, %s",
                mintime::to_string(problem.grid), problem.nodes(), problem.intervals,
                mintime::to_string(problem.integrator), problem.substeps, problem.interior_checks,
                mintime::to_string(solver.derivatives), mintime::to_string(solver.backend));
}

namespace detail {

template <class Plant>
Json solution_json(const ExampleInfo& info, const mintime::Problem<Plant>& problem,
                   const mintime::SolverOptions& solver, const mintime::Solution<Plant>& solution,
                   const mintime::ResimulationReport& check) {
  return {{"example", info.program},
          {"status", mintime::to_string(solution.status)},
          {"success", mintime::is_success(solution.status)},
          {"message", solution.message},
          {"T", solution.T},
          {"grid", mintime::to_string(problem.grid)},
          {"nodes", problem.nodes()},
          {"intervals", problem.intervals},
          {"integrator", mintime::to_string(problem.integrator)},
          {"substeps", problem.substeps},
          {"interior_checks", problem.interior_checks},
          {"derivatives", mintime::to_string(solver.derivatives)},
          {"solver", mintime::to_string(solver.backend)},
          {"threads", mintime::effective_threads(solver.threads)},
          {"iterations", solution.iterations},
          {"solve_ms", solution.solve_ms},
          {"max_violation", solution.max_violation},
          {"t", node_times(solution)},
          {"dT", solution.dt},
          {"u", rows(solution.u)},
          {"s", rows(solution.s)},
          {"resimulation",
           {{"target_error", check.target_error},
            {"bound_violation", check.bound_violation},
            {"path_violation", check.path_violation},
            {"node_error", check.node_error},
            {"finite", check.finite}}}};
}

template <class Plant>
void print_solution(const ExampleInfo& info, const mintime::Problem<Plant>& problem,
                    const mintime::SolverOptions& solver, const mintime::Solution<Plant>& solution,
                    const mintime::ResimulationReport& check) {
  std::cout << describe_setup(problem, solver) << "\n\nstatus         " << mintime::to_string(solution.status)
            << (solution.message.empty() ? "" : " (" + solution.message + ")") << "\n"
            << format(
                   "T              %.6f s\niterations     %d\nsolve time     %.2f ms\nmax violation  %.3g\n",
                   solution.T, solution.iterations, solution.solve_ms, solution.max_violation);
  if (solution.nodes() == 0) return;  // rejected before solving: no trajectory to show
  // One row per node: t_k and s_k, plus dT_k and u_k of the interval that starts there.
  std::cout << "\n" << format("%4s %11s %11s", "k", "t_k [s]", "dT_k [s]");
  for (const Channel& c : info.controls) std::cout << format(" %11s", (c.name + "_k").c_str());
  for (const Channel& c : info.states) std::cout << format(" %11s", c.name.c_str());
  const std::vector<double> t = node_times(solution);
  for (std::size_t k = 0; k < solution.s.size(); ++k) {
    const bool interval = k < solution.u.size();  // the last node starts none
    std::cout << "\n"
              << format("%4d %11.5f", static_cast<int>(k), t[k])
              << (interval ? format(" %11.5f", solution.dt[k]) : format(" %11s", ""));
    for (int j = 0; j < Plant::nu; ++j)
      std::cout << (interval ? format(" %11.5f", solution.u[k][j]) : format(" %11s", ""));
    for (int i = 0; i < Plant::nx; ++i) std::cout << format(" %11.5f", solution.s[k][i]);
  }
  std::cout << format(
      "\n\nindependent re-simulation (RK4, >= 1000 steps per interval):\n"
      "  target error     %.3g\n  bound violation  %.3g\n  node error       %.3g\n",
      check.target_error, check.bound_violation, check.node_error);
  if (mintime::path_count<Plant> != 0) std::cout << format("  path violation   %.3g\n", check.path_violation);
}

}  // namespace detail

/// Shows a solve of `requested`, or with `reduction` (whose solution `solution` is) the grid
/// reduction from it (`extra`: more keys for the JSON object): the stages and every NLP solve, then the final
/// grid's solution. Prints the summary or the JSON object, draws --plot and returns the exit status: 0 solved
/// (and the reduction converged) with the figure written, 1 otherwise.
template <class Plant>
int report(const ExampleInfo& info, const Flags& flags, const mintime::Problem<Plant>& requested,
           const mintime::Solution<Plant>& solution,
           const mintime::MultiStageResult<Plant>* reduction = nullptr, const Json& extra = Json::object()) {
  using namespace detail;
  mintime::Problem<Plant> problem = requested;
  if (solution.intervals() > 0) problem.intervals = solution.intervals();  // the final grid of a reduction
  const mintime::ResimulationReport check = mintime::resimulate(problem, solution);
  const char* mode = flags.mode == Mode::SingleStage ? "single-stage" : "multi-stage";  // of a reduction
  if (flags.json) {
    Json json = solution_json(info, problem, flags.solver, solution, check);
    if (reduction) {
      Json solves = Json::array();
      for (const mintime::StageSolve& s : reduction->solves)
        solves.push_back({{"role", s.role},
                          {"nodes", s.nodes},
                          {"status", mintime::to_string(s.status)},
                          {"T", s.T},
                          {"iterations", s.iterations},
                          {"solve_ms", s.solve_ms}});
      json.update(Json{{"mode", mode},
                       {"start_nodes", requested.nodes()},
                       {"stages", reduction->nodes_per_stage},
                       {"solves", solves},
                       {"nlp_solves", reduction->nlp_solves()},
                       {"multi_stage_ms", reduction->wall_ms},
                       {"converged", reduction->converged},
                       {"reduction_message", reduction->message}});
    }
    json.update(extra);
    std::cout << json.dump(2) << "\n";
  } else if (reduction) {
    std::string path = std::to_string(requested.nodes());
    for (const int n : reduction->nodes_per_stage) path += " -> " + std::to_string(n);
    std::cout << info.title << "\nrequested grid: " << describe_setup(requested, flags.solver) << "\n\n"
              << mode
              << (flags.mode == Mode::SingleStage ? " reduction (reduce_at_once)"
                                                  : " reduction (MULTISTAGESTEP until n stops changing)")
              << " from " << requested.nodes() << " nodes\n  nodes per stage  " << path << "\n"
              << format("  NLP solves       %d in %.1f ms\n", reduction->nlp_solves(), reduction->wall_ms)
              << "  converged        " << (reduction->converged ? "yes" : "no")
              << (reduction->message.empty() ? "" : " (" + reduction->message + ")") << "\n\n"
              << format("  %3s  %-8s %5s  %-16s %12s %6s %10s\n", "#", "role", "nodes", "status", "T [s]",
                        "iter", "solve [ms]");
    for (std::size_t i = 0; i < reduction->solves.size(); ++i) {
      const mintime::StageSolve& s = reduction->solves[i];
      std::cout << format("  %3d  %-8s %5d  %-16s %12.6f %6d %10.1f\n", static_cast<int>(i + 1), s.role,
                          s.nodes, mintime::to_string(s.status), s.T, s.iterations, s.solve_ms);
    }
    std::cout << "\nfinal grid: ";
    print_solution(info, problem, flags.solver, solution, check);
  } else {
    std::cout << info.title << "\n";
    print_solution(info, problem, flags.solver, solution, check);
  }

  bool plotted = true;
  if (!flags.plot_file.empty()) {
    std::string title = info.title + format(": %s grid, %d nodes, T = %.4f s",
                                            mintime::to_string(problem.grid), problem.nodes(), solution.T);
    if (reduction) title += format(" (%s from %d)", mode, requested.nodes());
    plotted = plot_solution(flags.plot_file, info, title, problem, solution);
    if (plotted) (flags.json ? std::cerr : std::cout) << "plot written to " << flags.plot_file << "\n";
  }
  const bool solved = mintime::is_success(solution.status) && (!reduction || reduction->converged);
  return solved && plotted ? 0 : 1;
}

}  // namespace examples
