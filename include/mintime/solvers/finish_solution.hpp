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

#include <cstdio>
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

/// Why a converged plan failed its verification, naming the bound it breaks, into `message`
/// (formatted on the stack: no allocation beyond the message's reserved capacity).
inline void describe_failed_verification(const Verification& v, const VerificationOptions& options,
                                         std::string& message) {
  char where[200], text[320];
  if (!(v.target_error <= options.target_tolerance)) {
    std::snprintf(text, sizeof text,
                  "converged, but the re-simulated plan misses the target by %.3g (tolerance %.3g; see "
                  "Solution::verification)",
                  v.target_error, options.target_tolerance);
  } else if (v.worst.kind != BoundKind::None) {
    v.worst.describe(where, sizeof where);
    std::snprintf(text, sizeof text,
                  "converged, but the re-simulated plan breaks a bound: %s (tolerance %.3g)", where,
                  options.bound_tolerance);
  } else {
    std::snprintf(text, sizeof text,
                  "converged, but the independent re-simulation is not finite (see Solution::verification)");
  }
  message.assign(text);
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
      describe_failed_verification(sol.verification, verification, sol.message);
    }
  }
}

}  // namespace mintime
