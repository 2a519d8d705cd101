#pragma once
// mintime/control/plan_shift.hpp — moving a plan forward in time (FEEDBACKCONTROLSTEP, line 2).
//
//   mintime::shift_plan(plan, /*elapsed=*/0.005);   // drop expired intervals, shorten the first
//   plan.s[0] = measured_state;
//   mintime::lengthen_first_interval(plan, problem, /*minimum=*/0.001);  // u_0 is held a sample
//
// Intervals that have fully expired are erased together with their node and control, as in
// the paper; the first remaining interval is shortened by the time already spent in it. At
// least one interval is always kept (its length may reach zero), so the plan stays usable.

#include <algorithm>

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

/// The next problem holds u_0 for at least `minimum` (its first_interval_min; the NLP's
/// floor is that or interval_min, whichever is larger, capped at interval_max). A shifted
/// plan's first interval is usually shorter: an interior-point plan keeps a pinned first
/// interval just above its floor, so the shift leaves a sliver of it. Raising the length
/// alone (what the bounds would do) leaves s_1 a sample behind: a defect of the state's
/// change in a sample, larger than a real-time iteration's tolerance at high rates.
/// Instead the time is taken from the intervals that follow (the first that can lend it,
/// passing over collapsed ones, as at a switching point), and the nodes up to there are
/// re-simulated from s_0 with the plan's controls: the plan stays consistent wherever the
/// lending interval has the first one's control (a pinned interval on the arc that
/// follows). Dynamic grids only (a uniform grid has one length for all intervals). Returns
/// false, changing nothing, where the rest of the plan is too short or the grid is uniform.
template <class Plant>
bool lengthen_first_interval(Solution<Plant>& plan, const Problem<Plant>& problem, double minimum) {
  const double floor = std::min(std::max(problem.interval_min, minimum), problem.interval_max);
  if (problem.grid != Grid::Dynamic || plan.dt.size() < 2 || !(plan.dt.front() < floor)) return false;
  double spare = 0.0;
  std::size_t lender = 1;
  for (; lender < plan.dt.size(); ++lender) {
    spare += std::max(0.0, plan.dt[lender] - problem.interval_min);
    if (spare >= floor - plan.dt.front()) break;
  }
  if (lender == plan.dt.size()) return false;
  double needed = floor - plan.dt.front();
  for (std::size_t k = 1; k <= lender; ++k) {
    const double lent = std::min(needed, std::max(0.0, plan.dt[k] - problem.interval_min));
    plan.dt[k] -= lent;
    needed -= lent;
  }
  plan.dt.front() = floor;
  const int substeps = std::max(1, problem.substeps);
  for (std::size_t k = 0; k < lender; ++k)
    plan.s[k + 1] = integrate_interval(problem.plant, problem.integrator, plan.s[k], plan.u[k], plan.dt[k], substeps);
  return true;
}

}  // namespace mintime
