#pragma once
// mintime/solution.hpp — what a solve returns.
//
//   auto sol = solver.solve(problem);
//   if (mintime::is_success(sol.status)) {
//     std::cout << "T = " << sol.T << " s over " << sol.intervals() << " intervals\n";
//     apply(sol.u[0]);                       // first control, held for sol.dt[0] seconds
//   }
//   auto again = solver.solve(problem, sol);  // primal-dual warm start
//
// `s` has nodes() entries, `u` and `dt` have intervals() entries: u[k] is held on
// [t_k, t_k + dt[k]] and drives s[k] to s[k+1].

#include <limits>
#include <string>
#include <vector>

#include "grid_kind.hpp"
#include "model.hpp"
#include "status.hpp"
#include "verification_result.hpp"

namespace mintime {

template <class Plant>
struct Solution {
  using State = StateOf<Plant>;
  using Control = ControlOf<Plant>;

  Status status = Status::SolverError;
  std::string message;  ///< human-readable detail, always set for failures

  double T = std::numeric_limits<double>::quiet_NaN();  ///< total time Σ dt
  /// The value the problem minimises: T + Σ_i final_state_weight_i · x_i(T) (the hybrid
  /// objective's T + w·∫L dt); T itself for a time-optimal problem. The controller's control
  /// regularisation is not included.
  double cost = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> dt;  ///< interval lengths (uniform grid: all equal)
  std::vector<Control> u;  ///< piecewise-constant controls, one per interval
  std::vector<State> s;    ///< shooting nodes, one per node
  Grid grid = Grid::Dynamic;
  /// The interior check points and integrator sub-steps per interval the plan was solved and
  /// verified with: the problem's, or more where the solver refined the check points of a
  /// plan that crossed a bound between them (VerificationOptions::max_check_refinements). A
  /// caller that solves the same problem again (a control loop) passes them on.
  int interior_checks = 0;
  int substeps = 0;

  int iterations = 0;  ///< solver iterations
  /// The native interior point's barrier parameter μ at the returned point (0 from Ipopt).
  /// A primal-dual warm start from an interrupted solve (TimeLimit, MaxIterations) resumes at it.
  double barrier_parameter = 0.0;
  double solve_ms = 0.0;  ///< wall time of the solve call, set-up included
  /// Largest violation of any constraint or bound (continuity, target, state, control and
  /// interval-length bounds, interior checks) at the returned point, in the problem's units.
  double max_violation = std::numeric_limits<double>::quiet_NaN();
  /// The independent re-simulation run after a converged solve (see VerificationOptions).
  Verification verification;

  /// Decision vector and multipliers in the solver's layout, for primal-dual warm starts.
  /// Empty when the solve did not reach the solver.
  std::vector<double> primal, constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers;

  int intervals() const { return static_cast<int>(u.size()); }
  int nodes() const { return static_cast<int>(s.size()); }
};

/// Empties a solution but keeps the capacity of its vectors and message, so refilling it
/// with a solution of the same size allocates nothing.
template <class Plant>
void clear_keeping_capacity(Solution<Plant>& sol) {
  sol.status = Status::SolverError;
  if (sol.message.capacity() < 320) sol.message.reserve(320);  // every message the solvers write fits
  sol.message.clear();
  sol.T = std::numeric_limits<double>::quiet_NaN();
  sol.cost = sol.T;
  sol.dt.clear();
  sol.u.clear();
  sol.s.clear();
  sol.interior_checks = 0;
  sol.substeps = 0;
  sol.iterations = 0;
  sol.barrier_parameter = 0.0;
  sol.solve_ms = 0.0;
  sol.max_violation = std::numeric_limits<double>::quiet_NaN();
  sol.verification = Verification{};
  sol.primal.clear();
  sol.constraint_multipliers.clear();
  sol.lower_bound_multipliers.clear();
  sol.upper_bound_multipliers.clear();
}

}  // namespace mintime
