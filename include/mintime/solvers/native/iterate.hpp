#pragma once
// mintime/solvers/native/iterate.hpp — the primal-dual iterate, the search direction, the
// trial point, and the bound blocks that the variables x and the slacks s both are.
//
//   ipm::Iterate it;   it.resize(n, m);          // x, s, λ, z_L, z_U, v_L, v_U
//   ipm::Direction d;  d.resize(n, m);           // their steps: d.x is Δx, d.z_L is Δz_L, ...
//   saved = it;                                   // same sizes: a copy, no allocation
//   x_bounds.centre_multipliers(it.x, it.z_L, it.z_U, mu);   // and (it.s, it.v_L, it.v_U) for s
//
// The slack formulation has two blocks of bounded variables: x with x_L <= x <= x_U and
// multipliers z_L, z_U, and s with g_L <= s <= g_U and multipliers v_L, v_U. Every formula
// on bounds (barrier terms, Σ, complementarity, multiplier steps, safeguards, centring) is
// written once, in BoundBlock, and called for each block; so is the fraction to the
// boundary (fraction_to_boundary.hpp), which takes a block.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "algorithm_parameters.hpp"

namespace mintime::ipm {

inline std::size_t idx(int i) { return static_cast<std::size_t>(i); }

/// A bound that is not ±infinity (Ipopt's ±1e19 convention).
inline bool finite_bound(double v) { return std::abs(v) < P::infinite_bound; }

/// Ipopt's bound push: at least min(push·max(1,|b|), push·(u - l)/2) inside each bound.
inline double push_inside(double v, double lo, double hi, double push) {
  const bool has_lo = finite_bound(lo), has_hi = finite_bound(hi);
  if (has_lo && has_hi) {
    const double width = hi - lo;
    if (!(width > 0.0)) return lo;
    const double pl = std::min(push * std::max(1.0, std::abs(lo)), P::bound_frac_over_push * push * width);
    const double pu = std::min(push * std::max(1.0, std::abs(hi)), P::bound_frac_over_push * push * width);
    return std::clamp(v, lo + pl, hi - pu);
  }
  if (has_lo) return std::max(v, lo + push * std::max(1.0, std::abs(lo)));
  if (has_hi) return std::min(v, hi - push * std::max(1.0, std::abs(hi)));
  return v;
}

/// x, s, λ, z_L, z_U, v_L, v_U, sized once; `Tag` keeps iterates and directions apart.
template <class Tag>
struct PrimalDualVectors {
  std::vector<double> x, s, lambda, z_L, z_U, v_L, v_U;

  void resize(int n, int m) {
    for (auto* v : {&x, &z_L, &z_U}) v->assign(idx(n), 0.0);
    for (auto* v : {&s, &lambda, &v_L, &v_U}) v->assign(idx(m), 0.0);
  }
  /// Exchanges the buffers (no copy, no allocation).
  friend void swap(PrimalDualVectors& a, PrimalDualVectors& b) noexcept {
    a.x.swap(b.x), a.s.swap(b.s), a.lambda.swap(b.lambda);
    a.z_L.swap(b.z_L), a.z_U.swap(b.z_U), a.v_L.swap(b.v_L), a.v_U.swap(b.v_U);
  }
};
using Iterate = PrimalDualVectors<struct IterateTag>;
using Direction = PrimalDualVectors<struct DirectionTag>;

/// A point on the search direction: x + α Δx, s + α Δs, and the NLP's values there.
struct TrialPoint {
  std::vector<double> x, s, g;
  double f = 0.0;  ///< scaled objective

  void resize(int n, int m) {
    x.assign(idx(n), 0.0);
    s.assign(idx(m), 0.0);
    g.assign(idx(m), 0.0);
  }
};

/// lo <= v <= hi for one block of variables with bound multipliers z_lo, z_up. Entries
/// outside the barrier (fixed variables, slacks of equality rows) have no multipliers.
struct BoundBlock {
  std::vector<double> lower, upper;
  std::vector<char> in_barrier;

  void resize(int size) {
    lower.assign(idx(size), 0.0);
    upper.assign(idx(size), 0.0);
    in_barrier.assign(idx(size), 0);
  }
  int size() const { return static_cast<int>(lower.size()); }
  bool has_lower(int i) const { return in_barrier[idx(i)] && finite_bound(lower[idx(i)]); }
  bool has_upper(int i) const { return in_barrier[idx(i)] && finite_bound(upper[idx(i)]); }

  /// -μ ln(v - l) - μ ln(u - v), plus κ_d μ·(distance) on a one-sided bound so that the
  /// barrier cannot push v to infinity.
  double barrier_terms(int i, double v, double mu) const {
    const double lo = lower[idx(i)], hi = upper[idx(i)];
    const bool has_lo = finite_bound(lo), has_hi = finite_bound(hi);
    double t = 0.0;
    if (has_lo) t -= mu * std::log(v - lo);
    if (has_hi) t -= mu * std::log(hi - v);
    if (has_lo && !has_hi) t += P::kappa_d * mu * (v - lo);
    if (has_hi && !has_lo) t += P::kappa_d * mu * (hi - v);
    return t;
  }
  /// d/dv of barrier_terms (whether or not entry i is in the barrier).
  double barrier_gradient(int i, double v, double mu) const {
    const double lo = lower[idx(i)], hi = upper[idx(i)];
    const bool has_lo = finite_bound(lo), has_hi = finite_bound(hi);
    double d = 0.0;
    if (has_lo) d -= mu / (v - lo);
    if (has_hi) d += mu / (hi - v);
    if (has_lo && !has_hi) d += P::kappa_d * mu;
    if (has_hi && !has_lo) d -= P::kappa_d * mu;
    return d;
  }
  /// phi plus the barrier terms of every entry in the barrier, in index order.
  double add_barrier(double phi, const double* v, double mu) const {
    for (int i = 0; i < size(); ++i)
      if (in_barrier[idx(i)]) phi += barrier_terms(i, v[i], mu);
    return phi;
  }

  /// Σ_i = z_L/(v - l) + z_U/(u - v) of an entry in the barrier (primal-dual Hessian of the barrier).
  double sigma(int i, const std::vector<double>& v, const std::vector<double>& zl,
               const std::vector<double>& zu) const {
    double sigma = 0.0;
    if (finite_bound(lower[idx(i)])) sigma += zl[idx(i)] / (v[idx(i)] - lower[idx(i)]);
    if (finite_bound(upper[idx(i)])) sigma += zu[idx(i)] / (upper[idx(i)] - v[idx(i)]);
    return sigma;
  }

  /// Entry i's part of the optimality error: max |z·slack - μ| into `worst`, z into `sum`
  /// (lower before upper) and its number of bounds into `count` (for the error's scaling).
  void complementarity(int i, const std::vector<double>& v, const std::vector<double>& zl,
                       const std::vector<double>& zu, double mu, double& worst, double& sum,
                       int& count) const {
    const std::size_t k = idx(i);
    if (finite_bound(lower[k])) {
      worst = std::max(worst, std::abs(zl[k] * (v[k] - lower[k]) - mu));
      sum += zl[k];
      ++count;
    }
    if (finite_bound(upper[k])) {
      worst = std::max(worst, std::abs(zu[k] * (upper[k] - v[k]) - mu));
      sum += zu[k];
      ++count;
    }
  }

  /// The multiplier steps of the primal-dual equations z·slack = μ linearised at v along dv.
  void multiplier_step(const std::vector<double>& v, const std::vector<double>& dv,
                       const std::vector<double>& zl, const std::vector<double>& zu, double mu,
                       std::vector<double>& dzl, std::vector<double>& dzu) const {
    for (int i = 0; i < size(); ++i) {
      const std::size_t k = idx(i);
      dzl[k] = has_lower(i) ? (mu - zl[k] * dv[k]) / (v[k] - lower[k]) - zl[k] : 0.0;
      dzu[k] = has_upper(i) ? (mu + zu[k] * dv[k]) / (upper[k] - v[k]) - zu[k] : 0.0;
    }
  }

  /// Keeps each multiplier within a factor κ_Σ of its primal-dual value μ / slack (W&B eq. 16):
  /// the primal-dual Σ may not drift arbitrarily far from the primal one.
  void clamp_multipliers(const std::vector<double>& v, std::vector<double>& zl, std::vector<double>& zu,
                         double mu) const {
    auto clamp = [&](double& z, double slack) {
      const double target = mu / std::max(slack, P::tiny_slack);
      z = std::clamp(z, target / P::kappa_sigma, target * P::kappa_sigma);
    };
    for (int i = 0; i < size(); ++i) {
      if (has_lower(i)) clamp(zl[idx(i)], v[idx(i)] - lower[idx(i)]);
      if (has_upper(i)) clamp(zu[idx(i)], upper[idx(i)] - v[idx(i)]);
    }
  }

  /// Primal-dual centred multipliers z = μ / slack.
  void centre_multipliers(const std::vector<double>& v, std::vector<double>& zl, std::vector<double>& zu,
                          double mu) const {
    for (int i = 0; i < size(); ++i) {
      if (has_lower(i)) zl[idx(i)] = mu / (v[idx(i)] - lower[idx(i)]);
      if (has_upper(i)) zu[idx(i)] = mu / (upper[idx(i)] - v[idx(i)]);
    }
  }
  /// Multipliers raised to at least μ / slack (kept where larger).
  void raise_multipliers(const std::vector<double>& v, std::vector<double>& zl, std::vector<double>& zu,
                         double mu) const {
    for (int i = 0; i < size(); ++i) {
      if (has_lower(i)) zl[idx(i)] = std::max(zl[idx(i)], mu / (v[idx(i)] - lower[idx(i)]));
      if (has_upper(i)) zu[idx(i)] = std::max(zu[idx(i)], mu / (upper[idx(i)] - v[idx(i)]));
    }
  }
};

}  // namespace mintime::ipm
