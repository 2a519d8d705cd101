#pragma once
// mintime/solvers/finish_solution.hpp — the Solution from a backend's final point, then its check.
//
//   // after a backend's run, with its final point x:
//   mintime::finish_solution(nlp, x, problem, options.verification, sol);
//   // sol.s, sol.u, sol.dt, sol.T, sol.cost, sol.max_violation set; a success that fails the
//   // independent re-simulation is now Status::SolvedInaccurate
//
// Every backend reports alike: the trajectories and T come from the NLP's layout, and a
// converged plan is re-simulated independently (verification/verification.hpp) before it
// may count as a success.

#include <string>

#include "../grids/shooting_nlp.hpp"
#include "../solution.hpp"
#include "../verification/verification.hpp"

namespace mintime {

/// sol.T = Σ dt and sol.cost = T + the final-state cost, from sol's trajectories.
template <class Plant>
void set_time_and_cost(const Problem<Plant>& problem, Solution<Plant>& sol) {
  sol.T = 0.0;
  for (double d : sol.dt) sol.T += d;
  sol.cost = sol.T;
  if ((problem.final_state_weight.array() != 0.0).any())
    sol.cost += problem.final_state_weight.dot(sol.s.back());
}

/// Trajectories, T and the largest violation from the final point `x`; then, for a
/// successful status, the independent verification.
template <class Plant>
void finish_solution(ShootingNlp<Plant>& nlp, const double* x, const Problem<Plant>& problem,
                     const VerificationOptions& verification, Solution<Plant>& sol) {
  nlp.to_trajectory(x, sol.s, sol.u, sol.dt);
  set_time_and_cost(problem, sol);
  sol.max_violation = nlp.max_violation(x);
  if (is_success(sol.status) && verification.enabled) {
    sol.verification = verify(problem, sol, verification);
    if (!sol.verification.passed) {
      sol.status = Status::SolvedInaccurate;
      // A fixed text (no allocation on the control path); the errors are in sol.verification.
      sol.message =
          "converged, but the independent re-simulation exceeds the verification tolerances (see "
          "Solution::verification)";
    }
  }
}

}  // namespace mintime
