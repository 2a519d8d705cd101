#pragma once
// mintime/solvers/solve_common.hpp — what every solver adapter does around its algorithm.
//
//   class MySolver : public mintime::SolveByValue<MySolver, Plant> {   // solve() by value
//     void solve_into(const Problem<Plant>& p, const Solution<Plant>* warm, Solution<Plant>& sol) {
//       if (!mintime::begin_solve(p, options, sol)) return;            // Invalid{Options,Problem}
//       switch (mintime::warm_start_kind(warm, p, nlp, use_multipliers)) { ... }
//       ...run the algorithm until mintime::deadline_after(t0, max_wall_seconds)...
//       mintime::finish_solution(nlp, x_final, p, verification, sol);
//     }
//   };
//
// The same rules for every solver, so a plan from one warm-starts the other and both report
// alike: a warm start is used primal-dual when its layout matches the NLP (same grid,
// intervals, primal and multiplier sizes), as a primal guess when only the number of
// intervals matches, and ignored otherwise. A converged solution is re-simulated
// independently; failing that check turns success into Status::SolvedInaccurate.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "../grids/shooting_nlp.hpp"
#include "../solution.hpp"
#include "../verification/verification.hpp"
#include "solver_options.hpp"

namespace mintime {

/// solve(problem) and solve(problem, warm_start) by value, for a solver with solve_into().
template <class Derived, class Plant>
struct SolveByValue {
  Solution<Plant> solve(const Problem<Plant>& problem) {
    Solution<Plant> sol;
    static_cast<Derived&>(*this).solve_into(problem, nullptr, sol);
    return sol;
  }
  Solution<Plant> solve(const Problem<Plant>& problem, const Solution<Plant>& warm_start) {
    Solution<Plant> sol;
    static_cast<Derived&>(*this).solve_into(problem, &warm_start, sol);
    return sol;
  }
};

/// The start of every solve_into(): empties `sol` (keeping its buffers), sets its grid and
/// validates the options and the problem. False, with `sol` reporting Status::InvalidOptions
/// or Status::InvalidProblem, if either is invalid.
template <class Plant>
bool begin_solve(const Problem<Plant>& problem, const SolverOptions& options, Solution<Plant>& sol) {
  clear_keeping_capacity(sol);
  sol.grid = problem.grid;
  if (std::string error = validate(options); !error.empty()) {
    sol.status = Status::InvalidOptions;
    sol.message = "invalid options: " + error;
    return false;
  }
  if (std::string error = validate(problem); !error.empty()) {
    sol.status = Status::InvalidProblem;
    sol.message = "invalid problem: " + error;
    return false;
  }
  return true;
}

/// The steady-clock time `seconds` after `start`; never for an infinite budget.
inline std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start,
                                                            double seconds) {
  if (!std::isfinite(seconds)) return std::chrono::steady_clock::time_point::max();
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(std::max(0.0, seconds)));
}

/// The solver's pool for `threads` evaluation threads, (re)built when the count changes (at
/// set-up, never inside a solve that keeps its options); null for a single thread.
/// More threads than the process may use are clamped (effective_threads). A single thread
/// asks the system nothing: reading the affinity mask is a system call, and this runs at
/// every solve and every real-time preparation.
inline ParallelFor* parallel_for(std::unique_ptr<ParallelFor>& pool, int threads, int spin_microseconds) {
  if (threads > 1) threads = effective_threads(threads);
  if (threads <= 1) {
    pool.reset();
    return nullptr;
  }
  if (!pool || pool->threads() != threads || pool->spin_microseconds() != spin_microseconds)
    pool = std::make_unique<ParallelFor>(threads, spin_microseconds);
  return pool.get();
}

/// The factor that makes the objective 1 at the starting point `x` (SolverOptions::
/// normalize_objective), or 1 when normalisation is off or the start's objective is not positive.
template <class Plant>
double objective_scale(ShootingNlp<Plant>& nlp, const double* x, bool normalize) {
  if (!normalize) return 1.0;
  nlp.set_point(x);
  const double f0 = nlp.objective();
  return std::isfinite(f0) && f0 > 0.0 ? 1.0 / f0 : 1.0;
}

enum class WarmStart { None, Primal, PrimalDual };

template <class Plant>
WarmStart warm_start_kind(const Solution<Plant>* warm, const Problem<Plant>& problem,
                          const ShootingNlp<Plant>& nlp, bool use_multipliers) {
  if (!warm || warm->intervals() != problem.intervals || warm->nodes() != problem.nodes() ||
      static_cast<int>(warm->dt.size()) != problem.intervals)
    return WarmStart::None;
  const bool layout = warm->grid == problem.grid &&
                      warm->primal.size() == static_cast<std::size_t>(nlp.variables()) &&
                      warm->constraint_multipliers.size() == static_cast<std::size_t>(nlp.constraints()) &&
                      warm->lower_bound_multipliers.size() == static_cast<std::size_t>(nlp.variables()) &&
                      warm->upper_bound_multipliers.size() == static_cast<std::size_t>(nlp.variables());
  return use_multipliers && layout ? WarmStart::PrimalDual : WarmStart::Primal;
}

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
