#pragma once
// mintime/solvers/cold_start.hpp — the starting points of a solve that has no warm start.
//
//   mintime::SolverOptions options;
//   options.cold_start = mintime::ColdStart::Cascade;      // the default
//   auto plan = mintime::Solver<Plant>(options).solve(problem);
//   // plan.message names the start that succeeded when it was not the first
//
// The paper's guess (nodes on the straight line from start to target, zero controls, T =
// time_guess) is good when the straight line is nearly a trajectory. It is poor for swings,
// turns and reversals, and a time_guess below the optimum asks for a trajectory the
// actuators cannot fly; from such a guess an interior point often ends at a local minimiser of
// the constraint violation (reported "infeasible") on a feasible problem. Since an
// over-estimate of T is harmless (the solver only has to shorten a flyable plan) and a
// forward simulation is consistent with the dynamics by construction, the cascade tries, in
// order, until one solve succeeds (T0 = time_guess):
//
//   1. the paper's guess over T0;            5. the uniform grid from the paper's guess over
//   2. the paper's guess over 2·T0;             2·T0 (one time variable), then the dynamic
//   3. a forward simulation of the             grid from its plan (dynamic grids only);
//      mid-range control over T0 (only the   6. the paper's guess over 3·T0;
//      final node jumps to the target);      7. the forward simulation over 3·T0;
//   4. the forward simulation over 2·T0;     8. the uniform grid over 3·T0, then dynamic.
//
// The order was chosen on the problem zoo (docs/zoo.md): shorter time guesses first, since a
// start far above T* can converge to a longer local minimum (an oscillator's extra periods).
// A success from start 1 costs exactly one solve, so well-posed problems pay nothing. Starts
// after the first run only while the first answers with a status another start can change
// (infeasible, max_iterations, numerical or evaluation failure); a converged plan that fails
// the re-simulation (solved_inaccurate) is a matter of integration, not of the start, and a
// time limit, an invalid problem or options end the cascade too. The wall-clock budget
// (max_wall_seconds) covers the whole cascade, the iteration cap (max_iterations) each start.
// When every start fails, the solve reports `Infeasible` only if every start ended at a point
// of local infeasibility (see status.hpp); otherwise the first other failure (a converged but
// inaccurate plan first), with the list of starts and their outcomes in the message.

#include <algorithm>
#include <cmath>

#include "../integrators/integrator.hpp"
#include "../problem.hpp"
#include "../solution.hpp"

namespace mintime {

enum class StartKind { PaperGuess, ForwardSimulation, UniformThenDynamic };

inline const char* to_string(StartKind k) {
  switch (k) {
    case StartKind::PaperGuess: return "paper's guess";
    case StartKind::ForwardSimulation: return "forward simulation";
    case StartKind::UniformThenDynamic: return "uniform grid, then dynamic";
  }
  return "unknown";
}

/// One starting point: how it is built and the multiple of time_guess it spans.
struct ColdStartAttempt {
  StartKind kind;
  double time_factor;
};

/// The cascade, in order (the first entry is the plain paper's guess).
inline constexpr ColdStartAttempt kColdStartCascade[] = {
    {StartKind::PaperGuess, 1.0},         {StartKind::PaperGuess, 2.0},
    {StartKind::ForwardSimulation, 1.0},  {StartKind::ForwardSimulation, 2.0},
    {StartKind::UniformThenDynamic, 2.0}, {StartKind::PaperGuess, 3.0},
    {StartKind::ForwardSimulation, 3.0},  {StartKind::UniformThenDynamic, 3.0},
};

/// Statuses another starting point may turn into a success.
inline bool worth_another_start(Status s) {
  return s == Status::Infeasible || s == Status::MaxIterations || s == Status::NumericalFailure ||
         s == Status::EvaluationError;
}

/// A control in the middle of the control bounds (on the finite bound when only one is
/// finite, zero when none is).
template <class Plant>
ControlOf<Plant> mid_range_control(const Problem<Plant>& p) {
  ControlOf<Plant> u;
  for (int i = 0; i < Plant::nu; ++i) {
    const double lo = p.control_lower[i], hi = p.control_upper[i];
    if (std::isfinite(lo) && std::isfinite(hi)) u[i] = 0.5 * (lo + hi);
    else u[i] = std::clamp(0.0, lo, hi);
  }
  return u;
}

/// Fills `guess` (s, u, dt) with a forward simulation of the mid-range control over
/// `total_time`, intervals of equal length; the final node is the target (free components:
/// the simulated value) and nodes are clipped into the state bounds. False if the
/// simulation leaves the finite numbers (then the start is skipped).
template <class Plant>
bool forward_simulation_guess(const Problem<Plant>& p, double total_time, Solution<Plant>& guess) {
  const int K = p.intervals;
  const double dt = std::clamp(total_time / K, p.interval_min, p.interval_max);
  const ControlOf<Plant> u = mid_range_control(p);
  guess.grid = p.grid;
  guess.primal.clear();
  guess.s.assign(1, p.start);
  guess.u.assign(static_cast<std::size_t>(K), u);
  guess.dt.assign(static_cast<std::size_t>(K), dt);
  StateOf<Plant> x = p.start;
  for (int k = 0; k < K; ++k) {
    x = integrate_interval(p.plant, p.integrator, x, u, dt, p.substeps);
    for (int i = 0; i < Plant::nx; ++i) {
      if (!std::isfinite(x[i])) return false;
      x[i] = std::clamp(x[i], p.state_lower[i], p.state_upper[i]);
    }
    guess.s.push_back(x);
  }
  for (int i = 0; i < Plant::nx; ++i)
    if (!p.target_free[static_cast<std::size_t>(i)]) guess.s.back()[i] = p.target[i];
  return true;
}

}  // namespace mintime
