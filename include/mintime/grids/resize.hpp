#pragma once
// mintime/grids/resize.hpp — changing the number of intervals of a plan (RESIZE in the paper).
//
//   mintime::Solution<Rocket> finer   = mintime::grow(plan);          // n+1 nodes
//   mintime::Solution<Rocket> coarser = mintime::shrink(plan, range);  // n-1 nodes
//   auto resized = solver.solve(problem_with(plan.intervals() + 1), finer);  // primal warm start
//
// grow() splits the longest interval in two halves: the new node and both lengths by
// first-order hold (linear interpolation), the control copied (zero-order hold), as in the
// paper. shrink() merges the neighbouring pair whose merge changes the control signal least
// in L2: replacing u_k, u_{k+1} held for ΔT_k, ΔT_{k+1} by their time-weighted mean costs
//     ΔT_k ΔT_{k+1} / (ΔT_k + ΔT_{k+1}) · |(u_k - u_{k+1}) / range|²,
// which is zero exactly for the two kinds of redundancy Bellman's principle produces on an
// oversized dynamic grid: equal neighbouring controls, and intervals shrunk to zero length.
// Merging such a pair leaves the trajectory unchanged, so the smaller grid starts feasible.
//
// Multipliers are not carried over (their layout changes): the resized plan has empty
// primal/multiplier vectors, and the solver starts from its trajectories.

#include <algorithm>
#include <limits>

#include "../solution.hpp"

namespace mintime {

namespace detail {
template <class Plant>
Solution<Plant> trajectory_only(const Solution<Plant>& plan) {
  Solution<Plant> out;
  out.grid = plan.grid;
  out.s = plan.s;
  out.u = plan.u;
  out.dt = plan.dt;
  out.T = plan.T;
  out.cost = plan.cost;
  out.status = plan.status;
  return out;
}
}  // namespace detail

/// One more interval, in place: the longest one is split in two. The multipliers are
/// dropped (their layout changes). Allocates nothing when the vectors have spare capacity.
template <class Plant>
void grow_in_place(Solution<Plant>& plan) {
  plan.primal.clear();
  plan.constraint_multipliers.clear();
  plan.lower_bound_multipliers.clear();
  plan.upper_bound_multipliers.clear();
  if (plan.u.empty()) return;
  const auto k = static_cast<std::size_t>(std::max_element(plan.dt.begin(), plan.dt.end()) - plan.dt.begin());
  const auto at = static_cast<std::ptrdiff_t>(k) + 1;
  const StateOf<Plant> mid = (plan.s[k] + plan.s[k + 1]) * 0.5;
  const ControlOf<Plant> held = plan.u[k];
  plan.s.insert(plan.s.begin() + at, mid);
  plan.u.insert(plan.u.begin() + at, held);
  const double half = 0.5 * plan.dt[k];
  plan.dt[k] = half;
  plan.dt.insert(plan.dt.begin() + at, half);
}

/// One more interval: the longest one is split in two.
template <class Plant>
Solution<Plant> grow(const Solution<Plant>& plan) {
  Solution<Plant> out = detail::trajectory_only(plan);
  grow_in_place(out);
  return out;
}

/// Cost of merging intervals k and k+1 (see the header comment); `range` scales each control.
template <class Plant>
double merge_cost(const Solution<Plant>& plan, std::size_t k, const ControlOf<Plant>& range) {
  const double a = plan.dt[k], b = plan.dt[k + 1];
  if (a + b <= 0.0) return 0.0;
  const double d = ((plan.u[k] - plan.u[k + 1]).array() / range.array()).matrix().squaredNorm();
  return a * b / (a + b) * d;
}

/// Merges intervals k and k+1 into one of length ΔT_k + ΔT_{k+1} with the time-weighted
/// mean control; the node between them is removed.
template <class Plant>
void merge_intervals(Solution<Plant>& plan, std::size_t k) {
  const double a = plan.dt[k], b = plan.dt[k + 1];
  if (a + b > 0.0) plan.u[k] = (a * plan.u[k] + b * plan.u[k + 1]) / (a + b);
  plan.dt[k] = a + b;
  plan.u.erase(plan.u.begin() + static_cast<std::ptrdiff_t>(k) + 1);
  plan.dt.erase(plan.dt.begin() + static_cast<std::ptrdiff_t>(k) + 1);
  plan.s.erase(plan.s.begin() + static_cast<std::ptrdiff_t>(k) + 1);
}

/// One interval fewer: the cheapest neighbouring pair is merged. A plan with one interval
/// is returned unchanged.
template <class Plant>
Solution<Plant> shrink(const Solution<Plant>& plan, const ControlOf<Plant>& range) {
  Solution<Plant> out = detail::trajectory_only(plan);
  if (out.u.size() < 2) return out;
  std::size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < out.u.size(); ++k) {
    const double c = merge_cost(out, k, range);
    if (c < best_cost) {
      best_cost = c;
      best = k;
    }
  }
  merge_intervals(out, best);
  return out;
}

/// Control ranges used to compare controls: upper - lower where both are finite, else 1.
template <class Control>
Control control_range(const Control& lower, const Control& upper) {
  Control r;
  for (int i = 0; i < r.size(); ++i) {
    const double w = upper[i] - lower[i];
    r[i] = (std::isfinite(w) && w > 0.0) ? w : 1.0;
  }
  return r;
}

}  // namespace mintime
