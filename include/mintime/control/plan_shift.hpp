#pragma once
// mintime/control/plan_shift.hpp — moving a plan forward in time (FEEDBACKCONTROLSTEP, line 2).
//
//   mintime::shift_plan(plan, /*elapsed=*/0.005);   // drop expired intervals, shorten the first
//   plan.s[0] = measured_state;
//
// Intervals that have fully expired are erased together with their node and control, as in
// the paper; the first remaining interval is shortened by the time already spent in it. At
// least one interval is always kept (its length may reach zero), so the plan stays usable.

#include <algorithm>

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

}  // namespace mintime
