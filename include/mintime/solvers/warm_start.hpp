#pragma once
// mintime/solvers/warm_start.hpp — how a previous plan seeds a solve, the same for every backend.
//
//   mintime::Solution<Rocket> cold = solver.solve(problem);
//   problem.target[0] = 11.0;                       // same structure: primal-dual warm start
//   auto warm = solver.solve(problem, cold);
//   problem.intervals = 5;  resize(cold, 5);        // same intervals, other layout: primal only
//
// A warm start is used primal-dual when its layout matches the NLP (same grid, intervals,
// primal and multiplier sizes), as a primal guess (its trajectories) when only the number of
// intervals matches, and ignored otherwise, so a plan from one backend warm-starts the other.

#include <cstddef>

#include "../grids/shooting_nlp.hpp"
#include "../solution.hpp"

namespace mintime {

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

/// The primal starting point in `x`: the warm start's trajectories, or the paper's guess
/// (linear states, zero controls) without one. Returns how the warm start is used.
template <class Plant>
WarmStart starting_point(const ShootingNlp<Plant>& nlp, const Problem<Plant>& problem,
                         const Solution<Plant>* warm, bool use_multipliers, double* x) {
  const WarmStart kind = warm_start_kind(warm, problem, nlp, use_multipliers);
  if (kind != WarmStart::None && warm != nullptr) nlp.from_trajectory(warm->s, warm->u, warm->dt, x);
  else nlp.initial_guess(x);
  return kind;
}

}  // namespace mintime
