#pragma once
// mintime/control/plan_shift.hpp — moving a plan forward in time (FEEDBACKCONTROLSTEP, line 2).
//
//   mintime::shift_plan(plan, /*elapsed=*/0.005);   // drop expired intervals, shorten the first
//   mintime::anchor_plan(plan, measured_state, target, problem.target_free);  // s_0, fixed s_n
//   mintime::lengthen_first_interval(plan, problem, /*minimum=*/0.001);  // u_0 is held a sample
//   if (mintime::changed_target(problem.target, target, problem.target_free)) { /* a new move */ }
//
// Intervals that have fully expired are erased together with their node and control, as in
// the paper; the first remaining interval is shortened by the time already spent in it. At
// least one interval is always kept (its length may reach zero), so the plan stays usable.
//
// A target component marked free (Problem::target_free) is not the target's: the plan keeps
// its own final value there, a change of it is no new target, and it may even be NaN.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "../integrators/integrator.hpp"
#include "../problem.hpp"
#include "../solution.hpp"

namespace mintime {

/// Returns the number of intervals dropped.
template <class Plant>
int shift_plan(Solution<Plant>& plan, double elapsed) {
  int dropped = 0;
  while (elapsed > 0.0 && plan.u.size() > 1 && elapsed >= plan.dt.front()) {
    elapsed -= plan.dt.front();
    plan.dt.erase(plan.dt.begin());
    plan.u.erase(plan.u.begin());
    plan.s.erase(plan.s.begin());
    ++dropped;
  }
  if (!plan.dt.empty()) plan.dt.front() = std::max(0.0, plan.dt.front() - std::max(0.0, elapsed));
  const double final_state_cost = plan.cost - plan.T;  // the final node stays
  plan.T = 0.0;
  for (double d : plan.dt) plan.T += d;
  plan.cost = plan.T + final_state_cost;
  return dropped;
}

/// Re-anchors `plan` at `start` (its first node) and at the fixed components of `target` (its
/// last node); the free components of the last node keep the plan's values.
template <class Plant>
void anchor_plan(Solution<Plant>& plan, const StateOf<Plant>& start, const StateOf<Plant>& target,
                 const std::array<bool, Plant::nx>& target_free) {
  plan.s.front() = start;
  for (int i = 0; i < Plant::nx; ++i)
    if (!target_free[static_cast<std::size_t>(i)]) plan.s.back()[i] = target[i];
}

/// Whether `target` differs from `previous` in a fixed component (a free one may be anything).
template <class State, std::size_t n>
bool changed_target(const State& previous, const State& target, const std::array<bool, n>& target_free) {
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!target_free[i] && target[k] != previous[k]) return true;
  }
  return false;
}

/// Whether every fixed component of `target` is finite.
template <class State, std::size_t n>
bool fixed_components_finite(const State& target, const std::array<bool, n>& target_free) {
  for (std::size_t i = 0; i < n; ++i)
    if (!target_free[i] && !std::isfinite(target[static_cast<Eigen::Index>(i)])) return false;
  return true;
}

/// The next problem holds u_0 for at least `minimum` (its first_interval_min; the NLP's
/// floor is that or interval_min, whichever is larger, capped at interval_max). A shifted
/// plan's first interval is usually shorter: an interior-point plan keeps a pinned first
/// interval just above its floor, so the shift leaves a sliver of it. Raising the length
/// alone (what the bounds would do) leaves s_1 a sample behind: a defect of the state's
/// change in a sample, larger than a real-time iteration's tolerance at high rates.
/// Instead the time is taken from the intervals that follow (the first that can lend it,
/// passing over collapsed ones, as at a switching point), and the nodes up to there are
/// re-simulated from s_0 with the plan's controls. That moves the defect to the lending
/// interval, where it vanishes if the lender has the first interval's control (a pinned
/// interval on the arc that follows) and is of the controls' difference otherwise (a plan
/// settling at the target), so the borrowing is kept only where it leaves the smaller defect.
/// Dynamic grids only (a uniform grid has one length for all intervals). Returns false,
/// changing nothing, where the rest of the plan is too short, the grid is uniform, or raising
/// the length alone is as consistent.
template <class Plant>
bool lengthen_first_interval(Solution<Plant>& plan, const Problem<Plant>& problem, double minimum) {
  const double floor = std::min(std::max(problem.interval_min, minimum), problem.interval_max);
  if (problem.grid != Grid::Dynamic || plan.dt.size() < 2 || !(plan.dt.front() < floor)) return false;
  const double needed = floor - plan.dt.front();
  auto spare = [&](std::size_t k) { return std::max(0.0, plan.dt[k] - problem.interval_min); };
  // The intervals passed over lend all their spare time (down to interval_min), the lender the rest.
  double spare_before = 0.0;
  std::size_t lender = 1;
  for (; lender < plan.dt.size() && spare_before + spare(lender) < needed; ++lender)
    spare_before += spare(lender);
  if (lender == plan.dt.size()) return false;
  auto borrowed_length = [&](std::size_t k) {
    return k == 0       ? floor
           : k < lender ? std::min(plan.dt[k], problem.interval_min)
                        : plan.dt[k] - (needed - spare_before);
  };
  const int substeps = std::max(1, problem.substeps);
  auto flow = [&](const StateOf<Plant>& from, std::size_t k) {
    return integrate_interval(problem.plant, problem.integrator, from, plan.u[k], borrowed_length(k),
                              substeps);
  };
  // Both candidates share the new s_1; the nodes of the passed-over intervals (usually
  // collapsed, so one cheap step) are integrated again only if the borrowing is kept.
  const StateOf<Plant> s1 = flow(plan.s[0], 0);
  const double raised_defect = (s1 - plan.s[1]).template lpNorm<Eigen::Infinity>();
  StateOf<Plant> node = s1;
  for (std::size_t k = 1; k < lender; ++k) node = flow(node, k);
  const double borrowed_defect = (flow(node, lender) - plan.s[lender + 1]).template lpNorm<Eigen::Infinity>();
  if (!(borrowed_defect < raised_defect)) return false;
  plan.s[1] = s1;
  for (std::size_t k = 1; k < lender; ++k) plan.s[k + 1] = flow(plan.s[k], k);
  plan.dt[lender] = borrowed_length(lender);  // the lender first: the others' lengths do not depend on it
  for (std::size_t k = 0; k < lender; ++k) plan.dt[k] = borrowed_length(k);
  return true;
}

}  // namespace mintime
