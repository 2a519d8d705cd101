#pragma once
// mintime/multistage/multi_stage_options.hpp — how the multi-stage search looks for n*.
//
//   mintime::MultiStageOptions search;
//   search.method = mintime::MultiStageMethod::PaperWalk;  // one node per stage, as in the paper
//   search.value_tolerance = 1e-3;                         // an intervention must buy 0.1 % of T
//   if (std::string e = mintime::validate(search); !e.empty()) std::cerr << e << "\n";
//   mintime::MultiStageSolver<Rocket> solver(mintime::SolverOptions{}, search);
//
// The fields are read by MultiStageSolver (multi_stage.hpp) and, through
// ControllerOptions, by the controller's multi-stage steps.

#include <cmath>
#include <string>

#include "../solvers/solver_options.hpp"
#include "arc_structure.hpp"

namespace mintime {

/// How MultiStageSolver::solve() finds n* (see the header comment).
enum class MultiStageMethod {
  ArcDetection,  ///< read the arcs off one solve, solve one interval per arc, certify
  PaperWalk,     ///< the paper's MULTISTAGESTEP from the starting grid, one node per stage
};

inline const char* to_string(MultiStageMethod m) {
  return m == MultiStageMethod::ArcDetection ? "arc_detection" : "paper_walk";
}

struct MultiStageOptions {
  MultiStageMethod method = MultiStageMethod::ArcDetection;
  ArcDetectionOptions arc_detection{};  ///< used by MultiStageMethod::ArcDetection
  /// Iteration cap of the n-1 and n+1 solves under ArcDetection (0: the solver's own). They
  /// start from a plan that is already optimal or nearly so; one that has not converged by
  /// then counts as no better (proving n-1 infeasible can otherwise take thousands).
  int certificate_max_iterations = 200;
  /// Integration sub-steps per interval of the solve the arcs are read from (0: the
  /// problem's). That solve only has to show the structure, not meet the accuracy.
  int detection_substeps = 0;
  /// Starts of that solve (1 or 2, see detection_solve); two run side by side with `parallel`.
  int detection_starts = 2;
  bool parallel = true;            ///< solve n-1 and n+1 of a step on two threads (each with threads = 1)
  int max_stages = 40;             ///< cap on MULTISTAGESTEP calls in solve()
  double max_wall_seconds = 60.0;  ///< cap on the whole solve(); checked between stages
  int max_intervals = 128;         ///< growth cap when n is infeasible
  /// Relative value an intervention must buy to be kept: n-1 is accepted if
  /// V(n-1) <= V_best·(1 + value_tolerance), n+1 only if V(n+1) < V(n)·(1 - value_tolerance),
  /// with V = Solution::cost (T for a time-optimal problem, |V| if it is negative) and V_best is the smallest
  /// V seen so far (so accepted losses cannot add up). Needed because extra intervals can buy tiny gains (the
  /// rocket's concave fuel term rewards chattering by ~3e-5·T) that are not worth a control intervention.
  double value_tolerance = 1e-4;
  /// When starting from the paper's guess, solve the uniform grid of the same size first and
  /// start the dynamic grid from it: one well-conditioned time variable instead of K, which
  /// saves most of the first solve's iterations and steers Van der Pol clear of a poor minimum.
  bool uniform_initialization = true;
  /// reduce_at_once(): an interval is redundant if ΔT_k < length_tolerance · T, or if its
  /// control differs from the next one's by less than control_tolerance · range.
  double length_tolerance = 1e-4;
  double control_tolerance = 1e-3;
};

/// Empty if `o` is usable, otherwise one message naming the first bad field; solve() and
/// reduce_at_once() report it as Status::InvalidOptions.
inline std::string validate(const MultiStageOptions& o) {
  using detail::option_error;
  auto tolerance = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (o.method != MultiStageMethod::ArcDetection && o.method != MultiStageMethod::PaperWalk)
    return "method is not a MultiStageMethod value";
  const ArcDetectionOptions& a = o.arc_detection;
  if (!tolerance(a.bound_tolerance))
    return option_error("arc_detection.bound_tolerance", "must be finite and >= 0", a.bound_tolerance);
  if (!tolerance(a.control_tolerance))
    return option_error("arc_detection.control_tolerance", "must be finite and >= 0", a.control_tolerance);
  if (!tolerance(a.length_tolerance))
    return option_error("arc_detection.length_tolerance", "must be finite and >= 0", a.length_tolerance);
  if (o.certificate_max_iterations < 0)
    return option_error("certificate_max_iterations", "must be >= 0", o.certificate_max_iterations);
  if (o.detection_substeps < 0)
    return option_error("detection_substeps", "must be >= 0", o.detection_substeps);
  if (o.detection_starts != 1 && o.detection_starts != 2)
    return option_error("detection_starts", "must be 1 or 2", o.detection_starts);
  if (o.max_stages < 1) return option_error("max_stages", "must be >= 1", o.max_stages);
  if (!(o.max_wall_seconds > 0.0))
    return option_error("max_wall_seconds", "must be positive", o.max_wall_seconds);
  if (o.max_intervals < 1) return option_error("max_intervals", "must be >= 1", o.max_intervals);
  if (!tolerance(o.value_tolerance))
    return option_error("value_tolerance", "must be finite and >= 0", o.value_tolerance);
  if (!tolerance(o.length_tolerance))
    return option_error("length_tolerance", "must be finite and >= 0", o.length_tolerance);
  if (!tolerance(o.control_tolerance))
    return option_error("control_tolerance", "must be finite and >= 0", o.control_tolerance);
  return {};
}

}  // namespace mintime
