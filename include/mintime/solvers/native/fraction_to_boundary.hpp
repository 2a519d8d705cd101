#pragma once
// mintime/solvers/native/fraction_to_boundary.hpp — the longest steps that keep the iterate
// strictly inside its bounds (Wächter & Biegler 2006, eq. 15):
//   α_max = max{α ∈ (0, 1] : v + α Δv >= (1 - τ)·v  (distances to the bounds, multipliers)}.
//
//   const double tau = ipm::fraction_to_boundary_tau(mu);     // τ = max(τ_min, 1 - μ)
//   const double alpha = ipm::primal_step_max(problem, it, d, tau);
//   const double alpha_z = ipm::dual_step_max(it, d, tau);
//
// τ -> 1 as μ -> 0, so the iterate may approach an active bound ever more closely.

#include <algorithm>
#include <vector>

#include "barrier_problem.hpp"
#include "iterate.hpp"

namespace mintime::ipm {

inline double fraction_to_boundary_tau(double mu) { return std::max(AlgorithmParameters::tau_min, 1.0 - mu); }

/// min(alpha, the longest step along dv keeping each entry in the barrier a fraction τ of its
/// distance away from its bounds).
inline double step_to_bounds(const BoundBlock& b, const std::vector<double>& v, const std::vector<double>& dv,
                             double tau, double alpha) {
  for (int i = 0; i < b.size(); ++i) {
    const double d = dv[idx(i)];
    if (!b.in_barrier[idx(i)]) continue;
    if (d < 0.0 && finite_bound(b.lower[idx(i)]))
      alpha = std::min(alpha, -tau * (v[idx(i)] - b.lower[idx(i)]) / d);
    if (d > 0.0 && finite_bound(b.upper[idx(i)]))
      alpha = std::min(alpha, tau * (b.upper[idx(i)] - v[idx(i)]) / d);
  }
  return alpha;
}

/// min(alpha, the longest step keeping each positive multiplier a fraction τ of itself above 0).
inline double step_to_zero(const std::vector<double>& zl, const std::vector<double>& dzl,
                           const std::vector<double>& zu, const std::vector<double>& dzu, double tau,
                           double alpha) {
  auto limit = [&](double v, double d) {
    if (d < 0.0 && v > 0.0) alpha = std::min(alpha, -tau * v / d);
  };
  for (std::size_t i = 0; i < zl.size(); ++i) {
    limit(zl[i], dzl[i]);
    limit(zu[i], dzu[i]);
  }
  return alpha;
}

/// α_max for (x, s).
inline double primal_step_max(const BarrierProblem& problem, const Iterate& it, const Direction& d,
                              double tau) {
  return step_to_bounds(problem.s_bounds, it.s, d.s, tau,
                        step_to_bounds(problem.x_bounds, it.x, d.x, tau, 1.0));
}

/// α_max^z for (z_L, z_U, v_L, v_U).
inline double dual_step_max(const Iterate& it, const Direction& d, double tau) {
  return step_to_zero(it.v_L, d.v_L, it.v_U, d.v_U, tau,
                      step_to_zero(it.z_L, d.z_L, it.z_U, d.z_U, tau, 1.0));
}

}  // namespace mintime::ipm
