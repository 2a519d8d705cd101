#pragma once
// examples/common/report.hpp — how the examples present a Solution: a readable summary with
// a per-interval table, or one JSON object for scripts.
//
//   const auto check = mintime::resimulate(problem, solution);
//   if (settings.json) std::cout << examples::solution_json(info, settings, problem, solution, check).str() << "\n";
//   else examples::print_summary(std::cout, info, settings, problem, solution, check);

#include <mintime/mintime.hpp>

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "example_info.hpp"
#include "json.hpp"

namespace examples {

template <class Derived>
std::vector<double> to_vector(const Eigen::MatrixBase<Derived>& v) {
  return std::vector<double>(v.derived().data(), v.derived().data() + v.size());
}

template <class Vector>
std::vector<std::vector<double>> to_rows(const std::vector<Vector>& vectors) {
  std::vector<std::vector<double>> rows;
  rows.reserve(vectors.size());
  for (const auto& v : vectors) rows.push_back(to_vector(v));
  return rows;
}

/// Node times t_k = sum of the preceding interval lengths (nodes() entries).
template <class Plant>
std::vector<double> node_times(const mintime::Solution<Plant>& solution) {
  std::vector<double> t{0.0};
  for (const double dt : solution.dt) t.push_back(t.back() + dt);
  if (solution.dt.empty()) t.clear();
  return t;
}

/// "dynamic grid, 4 nodes / 3 intervals, rk4 x 50 substeps, 0 interior checks, exact derivatives, ipopt"
template <class Plant>
std::string describe_setup(const Settings& settings, const mintime::Problem<Plant>& problem) {
  return std::string(mintime::to_string(problem.grid)) + " grid, " + std::to_string(problem.nodes()) + " nodes / " +
         std::to_string(problem.intervals) + " intervals, " + mintime::to_string(problem.integrator) + " x " +
         std::to_string(problem.substeps) + " substeps, " + std::to_string(problem.interior_checks) +
         " interior checks, " + mintime::to_string(settings.derivatives) + " derivatives, " +
         mintime::to_string(settings.solver);
}

template <class Plant>
JsonObject solution_json(const ExampleInfo& info, const Settings& settings, const mintime::Problem<Plant>& problem,
                         const mintime::Solution<Plant>& solution, const mintime::ResimulationReport& check) {
  JsonObject resimulation;
  resimulation.number("target_error", check.target_error)
      .number("bound_violation", check.bound_violation)
      .number("node_error", check.node_error)
      .boolean("finite", check.finite);

  JsonObject json;
  json.string("example", info.program)
      .string("status", mintime::to_string(solution.status))
      .boolean("success", mintime::is_success(solution.status))
      .string("message", solution.message)
      .number("T", solution.T)
      .string("grid", mintime::to_string(problem.grid))
      .integer("nodes", problem.nodes())
      .integer("intervals", problem.intervals)
      .string("integrator", mintime::to_string(problem.integrator))
      .integer("substeps", problem.substeps)
      .integer("interior_checks", problem.interior_checks)
      .string("derivatives", mintime::to_string(settings.derivatives))
      .string("solver", mintime::to_string(settings.solver))
      .integer("threads", mintime::effective_threads(settings.threads))
      .integer("iterations", solution.iterations)
      .number("solve_ms", solution.solve_ms)
      .number("max_violation", solution.max_violation)
      .numbers("t", node_times(solution))
      .numbers("dT", solution.dt)
      .rows("u", to_rows(solution.u))
      .rows("s", to_rows(solution.s))
      .object("resimulation", resimulation);
  return json;
}

namespace detail {

/// printf into a std::string, so the table code stays one line per cell.
template <class... Args>
std::string format(const char* pattern, Args... args) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, args...);
  return buffer;
}

/// One row per node: t_k and s_k, plus dT_k and u_k for the interval that starts there.
template <class Plant>
void print_table(std::ostream& out, const ExampleInfo& info, const mintime::Solution<Plant>& solution) {
  const std::vector<double> t = node_times(solution);
  std::string header = format("%4s %11s %11s", "k", "t_k [s]", "dT_k [s]");
  for (const auto& c : info.controls) header += format(" %11s", (c.name + "_k").c_str());
  for (const auto& c : info.states) header += format(" %11s", c.name.c_str());
  out << header << "\n";
  for (int k = 0; k < solution.nodes(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    std::string row = format("%4d %11.5f", k, t[i]);
    const bool interval = k < solution.intervals();  // the last node starts no interval
    row += interval ? format(" %11.5f", solution.dt[i]) : format(" %11s", "");
    for (int j = 0; j < Plant::nu; ++j) row += interval ? format(" %11.5f", solution.u[i][j]) : format(" %11s", "");
    for (int j = 0; j < Plant::nx; ++j) row += format(" %11.5f", solution.s[i][j]);
    out << row << "\n";
  }
}

}  // namespace detail

/// `with_title = false` leaves out the example's title line (for a summary that follows
/// other output of the same run).
template <class Plant>
void print_summary(std::ostream& out, const ExampleInfo& info, const Settings& settings,
                   const mintime::Problem<Plant>& problem, const mintime::Solution<Plant>& solution,
                   const mintime::ResimulationReport& check, bool with_title = true) {
  using detail::format;
  if (with_title) out << info.title << "\n";
  out << describe_setup(settings, problem) << "\n\n";
  out << "status         " << mintime::to_string(solution.status);
  if (!solution.message.empty()) out << " (" << solution.message << ")";
  out << "\n";
  out << "T              " << format("%.6f", solution.T) << " s\n"
      << "iterations     " << solution.iterations << "\n"
      << "solve time     " << format("%.2f", solution.solve_ms) << " ms\n"
      << "max violation  " << format("%.3g", solution.max_violation) << "\n";
  if (solution.nodes() == 0) return;  // rejected before solving: no trajectory to show
  out << "\n";
  detail::print_table(out, info, solution);
  out << "\nindependent re-simulation (RK4, >= 1000 steps per interval):\n"
      << "  target error     " << format("%.3g", check.target_error) << "\n"
      << "  bound violation  " << format("%.3g", check.bound_violation) << "\n"
      << "  node error       " << format("%.3g", check.node_error) << "\n";
}

}  // namespace examples
