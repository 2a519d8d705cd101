#pragma once
// mintime/solvers/native/initialization.hpp — the starting point and the multiplier
// estimates: x pushed inside its bounds, slacks from g(x), bound multipliers, least-squares λ,
// slack multipliers consistent with λ; and the re-estimates after re-centring and restoration.
//
//   if (!ipm::initialize(nlp, data, direction.workspace(), start)) { /* NaN/Inf at x0 */ }
//   ipm::centre_multipliers(data, workspace);   // z = μ / slack, least-squares λ
//
// A cold start gets least-squares λ (one extra factorisation) and z = 1, or z = μ / slack
// when asked; a warm start keeps its multipliers, floored, and rebuilds the slack multipliers.

#include <algorithm>
#include <vector>

#include "interior_point_types.hpp"
#include "ipm_data.hpp"
#include "search_direction.hpp"

namespace mintime::ipm {

/// λ minimising |∇f - z_L + z_U + Jᵀλ|: one solve with W = 0, Σ = I. False if it fails or
/// the multipliers come out huge (Ipopt's constr_mult_init_max).
inline bool least_squares_multipliers(IpmData& data, KktWorkspace& w) {
  const int n = data.n(), m = data.m();
  std::fill(w.primal_diag.begin(), w.primal_diag.end(), 1.0);
  std::fill(w.dual_diag.begin(), w.dual_diag.end(), -P::least_squares_dual_reg);
  w.kkt.matrix().assemble(data.zero_hess.data(), data.jac.data(), w.primal_diag.data(), w.dual_diag.data());
  int negative = 0;
  if (!w.kkt.factorize(negative)) return false;
  for (int i = 0; i < n; ++i)
    w.rhs[idx(i)] = -(data.grad[idx(i)] - data.it.z_L[idx(i)] + data.it.z_U[idx(i)]);
  for (int r = 0; r < m; ++r) w.rhs[idx(n + r)] = 0.0;
  w.kkt.solve(w.rhs.data(), w.step.data());
  double largest = 0.0;
  for (int r = 0; r < m; ++r) largest = std::max(largest, std::abs(w.step[idx(n + r)]));
  if (!(largest <= P::lambda_max)) return false;
  for (int r = 0; r < m; ++r) data.it.lambda[idx(r)] = w.step[idx(n + r)];
  return true;
}

/// Least-squares λ, or λ = 0 where they fail.
inline void estimate_lambda(IpmData& data, KktWorkspace& w) {
  if (!least_squares_multipliers(data, w)) std::fill(data.it.lambda.begin(), data.it.lambda.end(), 0.0);
}

/// Slack multipliers consistent with λ (stationarity in s: -λ - v_L + v_U = 0): the side λ
/// presses on carries |λ| on top of the centred value μ / slack of the other.
inline void slack_multipliers_from_lambda(IpmData& data) {
  const BoundBlock& sb = data.problem.s_bounds;
  Iterate& it = data.it;
  for (int r = 0; r < data.m(); ++r) {
    const std::size_t k = idx(r);
    it.v_L[k] = it.v_U[k] = 0.0;
    if (!data.problem.inequality(r)) continue;
    const bool lo = finite_bound(sb.lower[k]), hi = finite_bound(sb.upper[k]);
    const double base_l = lo ? data.mu / std::max(it.s[k] - sb.lower[k], P::tiny_slack) : 0.0;
    const double base_u = hi ? data.mu / std::max(sb.upper[k] - it.s[k], P::tiny_slack) : 0.0;
    const double l = it.lambda[k];
    if (l <= 0.0 && lo) {
      it.v_U[k] = base_u;
      it.v_L[k] = base_u - l;
    } else if (l > 0.0 && hi) {
      it.v_L[k] = base_l;
      it.v_U[k] = base_l + l;
    } else {
      it.v_L[k] = base_l;
      it.v_U[k] = base_u;
    }
  }
}

/// Bound multipliers of x: the warm start's (scaled, floored), else 1 or centred μ / slack.
inline void bound_multipliers(IpmData& data, const IpmStart& start) {
  const BoundBlock& xb = data.problem.x_bounds;
  Iterate& it = data.it;
  for (int i = 0; i < data.n(); ++i) {
    const std::size_t k = idx(i);
    const double free_l =
        start.centred_bound_multipliers ? data.mu / std::max(it.x[k] - xb.lower[k], P::tiny_slack) : 1.0;
    const double free_u =
        start.centred_bound_multipliers ? data.mu / std::max(xb.upper[k] - it.x[k], P::tiny_slack) : 1.0;
    it.z_L[k] = xb.has_lower(i)
                    ? (start.z_lower ? std::max(start.z_lower[i] * data.scale, P::multiplier_floor) : free_l)
                    : 0.0;
    it.z_U[k] = xb.has_upper(i)
                    ? (start.z_upper ? std::max(start.z_upper[i] * data.scale, P::multiplier_floor) : free_u)
                    : 0.0;
  }
}

/// The starting iterate from `start`, evaluated with first derivatives (which serve the
/// slacks, the multipliers and the first convergence test). data.mu is start.mu. False on
/// NaN/Inf at the starting point.
template <class Nlp>
bool initialize(Nlp& nlp, IpmData& data, KktWorkspace& w, const IpmStart& start) {
  const BoundBlock& xb = data.problem.x_bounds;
  Iterate& it = data.it;
  for (int i = 0; i < data.n(); ++i)
    it.x[idx(i)] = data.problem.fixed(i)
                       ? xb.lower[idx(i)]
                       : push_inside(start.x[i], xb.lower[idx(i)], xb.upper[idx(i)], start.bound_push);
  if (!data.evaluate(nlp)) return false;
  data.problem.slacks_inside(data.g.data(), start.bound_push, it.s.data());
  data.mu = start.mu;
  bound_multipliers(data, start);
  if (start.lambda) {
    for (int r = 0; r < data.m(); ++r) it.lambda[idx(r)] = start.lambda[r] * data.scale;
  } else {
    estimate_lambda(data, w);
  }
  slack_multipliers_from_lambda(data);
  data.update_jtl();  // same point, new λ
  return true;
}

/// Primal-dual centred bound and slack multipliers (z = μ / slack) at the current μ, and
/// least-squares λ.
inline void centre_multipliers(IpmData& data, KktWorkspace& w) {
  Iterate& it = data.it;
  data.problem.x_bounds.centre_multipliers(it.x, it.z_L, it.z_U, data.mu);
  estimate_lambda(data, w);
  data.problem.s_bounds.centre_multipliers(it.s, it.v_L, it.v_U, data.mu);
}

/// After a restoration that moved x only: bound multipliers at least μ / slack, least-squares λ.
inline void reset_multipliers_after_restoration(IpmData& data, KktWorkspace& w) {
  data.problem.x_bounds.raise_multipliers(data.it.x, data.it.z_L, data.it.z_U, data.mu);
  estimate_lambda(data, w);
  data.update_jtl();
}

}  // namespace mintime::ipm
