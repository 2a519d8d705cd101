#pragma once
// examples/common/multi_stage_report.hpp — how the examples present a grid reduction
// (MultiStageSolver::solve or reduce_at_once): the nodes after each stage and every NLP
// solve, as a readable block or as members of the example's JSON object.
//
//   const auto r = mintime::MultiStageSolver<Plant>(ipopt, options).solve(problem);
//   examples::print_reduction(std::cout, Mode::MultiStage, problem.nodes(), r);
//   examples::add_reduction_json(json, Mode::MultiStage, problem.nodes(), r);

#include <mintime/mintime.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "json.hpp"
#include "report.hpp"

namespace examples {

/// "20 -> 19 -> 10 -> 5": the starting grid, then the nodes after each stage.
inline std::string stage_path(int start_nodes, const std::vector<int>& nodes_per_stage) {
  std::string out = std::to_string(start_nodes);
  for (const int n : nodes_per_stage) out += " -> " + std::to_string(n);
  return out;
}

template <class Plant>
void print_reduction(std::ostream& out, Mode mode, int start_nodes, const mintime::MultiStageResult<Plant>& r) {
  using detail::format;
  out << (mode == Mode::SingleStage ? "single-stage reduction (reduce_at_once)" : "multi-stage reduction (MULTISTAGESTEP until n stops changing)")
      << " from " << start_nodes << " nodes\n"
      << "  nodes per stage  " << stage_path(start_nodes, r.nodes_per_stage) << "\n"
      << "  NLP solves       " << r.nlp_solves() << " in " << format("%.1f", r.wall_ms) << " ms\n"
      << "  converged        " << (r.converged ? "yes" : "no");
  if (!r.message.empty()) out << " (" << r.message << ")";
  out << "\n\n" << format("  %3s  %-8s %5s  %-16s", "#", "role", "nodes", "status") << format(" %12s %6s %10s", "T [s]", "iter", "solve [ms]") << "\n";
  for (std::size_t i = 0; i < r.solves.size(); ++i) {
    const mintime::StageSolve& s = r.solves[i];
    out << format("  %3d  %-8s %5d  %-16s", static_cast<int>(i + 1), s.role, s.nodes, mintime::to_string(s.status))
        << format(" %12.6f", s.T) << format(" %6d", s.iterations) << format(" %10.1f", s.solve_ms) << "\n";
  }
}

/// mode, start_nodes, stages (nodes per stage), solves (role/nodes/status/T/iterations/
/// solve_ms), nlp_solves, multi_stage_ms (the whole reduction), converged, reduction_message.
template <class Plant>
void add_reduction_json(JsonObject& json, Mode mode, int start_nodes, const mintime::MultiStageResult<Plant>& r) {
  std::vector<double> stages(r.nodes_per_stage.begin(), r.nodes_per_stage.end());
  std::vector<JsonObject> solves;
  for (const mintime::StageSolve& s : r.solves) {
    JsonObject o;
    o.string("role", s.role)
        .integer("nodes", s.nodes)
        .string("status", mintime::to_string(s.status))
        .number("T", s.T)
        .integer("iterations", s.iterations)
        .number("solve_ms", s.solve_ms);
    solves.push_back(o);
  }
  json.string("mode", to_string(mode))
      .integer("start_nodes", start_nodes)
      .numbers("stages", stages)
      .objects("solves", solves)
      .integer("nlp_solves", r.nlp_solves())
      .number("multi_stage_ms", r.wall_ms)
      .boolean("converged", r.converged)
      .string("reduction_message", r.message);
}

}  // namespace examples
