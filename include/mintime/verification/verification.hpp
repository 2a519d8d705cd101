#pragma once
// mintime/verification/verification.hpp — the independent check every solve passes before success.
//
//   mintime::VerificationOptions check;           // defaults: RK4, 4x the NLP's sub-steps
//   mintime::Verification v = mintime::verify(problem, solution, check);
//   if (!v.passed) std::cerr << v.describe() << "\n";
//
// The controls are re-simulated from the start state with a finer integrator than the NLP's
// (independent of the returned nodes), and the plan is checked for finiteness, the target
// error, the state bounds and path constraints after every step of that fine integration (not
// only at the nodes and check points where the NLP imposes them), and the bounds of the
// controls and interval lengths. The solvers run this after a converged solve and report
// Status::SolvedInaccurate instead of success when it fails: a plan integrated too coarsely
// (forward Euler with one step per interval, say), or one that crosses a state bound inside a
// long interval, then cannot pass as a solution. Solver refines the check points of the
// second kind of plan and solves again (max_check_refinements).

#include <algorithm>
#include <chrono>

#include "../support/deadline.hpp"
#include "../verification_result.hpp"
#include "resimulate.hpp"

namespace mintime {

struct VerificationOptions {
  bool enabled = true;
  Integrator integrator = Integrator::RK4;
  int substeps_factor = 4;  ///< verification sub-steps = max(min_substeps, factor · problem.substeps)
  int min_substeps = 40;
  double target_tolerance = 1e-3;  ///< max |x_i(T) - target_i| over fixed components, problem units
  double bound_tolerance =
      1e-4;  ///< max bound excess (states, controls, ΔT, path constraints), problem units
  /// A converged plan that breaks a state or path bound only between its check points (the
  /// NLP imposes bounds at the nodes and Problem::interior_checks points per interval) is
  /// solved again with 2·(checks + 1) - 1 check points (0, 1, 3, 7, 15, ...), until it holds or
  /// this many rounds have run (adaptive constraint transcription, Solver::refine_check_points;
  /// 0: never). Plans that hold cost nothing but the check.
  int max_check_refinements = 4;
  /// No refinement goes beyond this many interior check points per interval.
  int max_interior_checks = 63;
};

template <class Plant>
Verification verify(const Problem<Plant>& problem, const Solution<Plant>& sol,
                    const VerificationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Verification v;
  v.performed = true;
  const ResimulationReport r =
      resimulate(problem, sol, options.integrator,
                 std::max(options.min_substeps, options.substeps_factor * problem.substeps));
  v.target_error = r.target_error;
  v.bound_violation = r.bound_violation;
  v.node_error = r.node_error;
  v.path_violation = r.path_violation;
  v.worst = r.worst;
  v.check_point_violation = r.check_point_violation;
  v.passed = r.finite && r.target_error <= options.target_tolerance &&
             r.bound_violation <= options.bound_tolerance && r.path_violation <= options.bound_tolerance;
  v.ms = milliseconds_since(t0);
  return v;
}

}  // namespace mintime
