#pragma once
// mintime/solvers/solve_common.hpp — what every solver adapter does around its algorithm.
//
//   switch (mintime::warm_start_kind(warm, problem, nlp, options.warm_start_multipliers)) { ... }
//   ...run the algorithm...
//   mintime::finish_solution(nlp, x_final, problem, options.verification, sol);
//
// The same rules for every solver, so a plan from one warm-starts the other and both report
// alike: a warm start is used primal-dual when its layout matches the NLP (same grid,
// intervals, primal and multiplier sizes), as a primal guess when only the number of
// intervals matches, and ignored otherwise. A converged solution is re-simulated
// independently; failing that check turns success into Status::SolvedInaccurate.

#include "../grids/shooting_nlp.hpp"
#include "../simulation/verification.hpp"
#include "../solution.hpp"

namespace mintime {

enum class WarmStart { None, Primal, PrimalDual };

template <class Plant>
WarmStart warm_start_kind(const Solution<Plant>* warm, const Problem<Plant>& problem, const ShootingNlp<Plant>& nlp,
                          bool use_multipliers) {
  if (!warm || warm->intervals() != problem.intervals || warm->nodes() != problem.nodes() ||
      static_cast<int>(warm->dt.size()) != problem.intervals)
    return WarmStart::None;
  const bool layout = warm->grid == problem.grid && warm->primal.size() == static_cast<std::size_t>(nlp.variables()) &&
                      warm->constraint_multipliers.size() == static_cast<std::size_t>(nlp.constraints()) &&
                      warm->lower_bound_multipliers.size() == static_cast<std::size_t>(nlp.variables()) &&
                      warm->upper_bound_multipliers.size() == static_cast<std::size_t>(nlp.variables());
  return use_multipliers && layout ? WarmStart::PrimalDual : WarmStart::Primal;
}

/// Trajectories, T and the largest violation from the final point `x`; then, for a
/// successful status, the independent verification.
template <class Plant>
void finish_solution(ShootingNlp<Plant>& nlp, const double* x, const Problem<Plant>& problem,
                     const VerificationOptions& verification, Solution<Plant>& sol) {
  nlp.to_trajectory(x, sol.s, sol.u, sol.dt);
  sol.T = 0.0;
  for (double d : sol.dt) sol.T += d;
  sol.max_violation = nlp.max_violation(x);
  if (is_success(sol.status) && verification.enabled) {
    sol.verification = verify(problem, sol, verification);
    if (!sol.verification.passed) {
      sol.status = Status::SolvedInaccurate;
      // A fixed text (no allocation on the control path); the errors are in sol.verification.
      sol.message = "converged, but the independent re-simulation exceeds the verification tolerances (see Solution::verification)";
    }
  }
}

}  // namespace mintime
