#pragma once
// mintime/solvers/native/restoration_nlp.hpp — the elastic feasibility problem that the
// interior point solves when its own steps cannot reduce the constraint violation.
//
//   mintime::RestorationNlp<mintime::ShootingNlp<Rocket>> resto;
//   resto.setup(nlp);                                   // once, with the NLP's structure
//   resto.begin(x_r, g_r, mu_r, mu, /*rho=*/1000.0, start);  // start = [x_r; p; n], sized variables()
//   // ... an InteriorPoint<RestorationNlp<...>, true> solves it from `start` ...
//
// The problem (Ipopt's restoration phase, Wächter & Biegler 2006, §3.3):
//   min  ρ Σ_r (p_r + n_r) + ζ/2 Σ_i D_i² (x_i - x_r,i)²
//   s.t. g_L <= g(x) - p + n <= g_U,   x_L <= x <= x_U,   p, n >= 0,
// with ζ = sqrt(mu) and D_i = min(1, 1/|x_r,i|). The elastic variables p and n make every
// linearisation consistent, so its Newton steps exist where the plain constraint steps
// (Gauss–Newton on g alone) are blocked by the bounds: the Van der Pol grid whose intervals
// have all shrunk to ~1e-3 s far from the target, where only growing ΔT can reach it.
// It has the NLP's Jacobian and Hessian blocks plus a diagonal; every buffer is sized in
// setup(), so evaluations allocate nothing.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../../graph/sparsity.hpp"

namespace mintime {

template <class Nlp>
class RestorationNlp {
 public:
  /// Sizes the buffers and builds the patterns: the NLP's Jacobian with -I and +I appended
  /// for p and n, and its Hessian with every x diagonal (the proximity term) appended.
  void setup(Nlp& nlp) {
    nlp_ = &nlp;
    n_ = nlp.variables();
    m_ = nlp.constraints();
    const SparsityPattern& jp = nlp.jacobian_pattern();
    jacobian_ = jp;
    nlp_jacobian_nonzeros_ = jp.nonzeros();
    for (int r = 0; r < m_; ++r) {
      jacobian_.rows.push_back(r), jacobian_.cols.push_back(n_ + r);
      jacobian_.rows.push_back(r), jacobian_.cols.push_back(n_ + m_ + r);
    }
    SparsityBuilder hessian;
    const SparsityPattern& hp = nlp.hessian_pattern();
    for (int k = 0; k < hp.nonzeros(); ++k) hessian.add(hp.rows[idx(k)], hp.cols[idx(k)]);
    nlp_hessian_nonzeros_ = hp.nonzeros();
    diagonal_slot_.assign(idx(n_), 0);
    for (int i = 0; i < n_; ++i) diagonal_slot_[idx(i)] = hessian.add(i, i);
    hessian_ = hessian.pattern();
    for (auto* v : {&x_r_, &weight_, &x_}) v->assign(idx(n_), 0.0);
    for (auto* v : {&p_, &n_elastic_, &g_original_, &g_lower_, &g_upper_}) v->assign(idx(m_), 0.0);
  }

  /// Starts a restoration from x_r, whose constraint values are g_r: writes [x_r; p; n] into
  /// `start` with p - n = the violation of each row and p, n > 0 centred for the barrier
  /// parameter mu (Ipopt's closed form). ζ = sqrt(mu_outer) weighs the proximity to x_r.
  /// Reads the constraint bounds afresh: a problem updated in place may have moved them.
  void begin(const double* x_r, const double* g_r, double mu, double mu_outer, double rho, double* start) {
    rho_ = rho;
    zeta_ = std::sqrt(std::max(mu_outer, 0.0));
    nlp_->constraint_bounds(g_lower_.data(), g_upper_.data());
    for (int i = 0; i < n_; ++i) {
      x_r_[idx(i)] = x_r[i];
      const double d = std::min(1.0, 1.0 / std::abs(x_r[i]));  // 1/0 = inf: d = 1
      weight_[idx(i)] = zeta_ * d * d;
      start[i] = x_r[i];
    }
    for (int r = 0; r < m_; ++r) {
      const double c = violation(r, g_r[r]);
      const double a = (mu - rho * c) / (2.0 * rho);
      const double n = a + std::sqrt(a * a + mu * c / (2.0 * rho));
      start[n_ + r] = c + n;
      start[n_ + m_ + r] = n;
    }
  }

  /// Signed violation of row r at value g: g - (its nearest point in [g_L, g_U]).
  double violation(int r, double g) const { return g - std::clamp(g, g_lower_[idx(r)], g_upper_[idx(r)]); }

  int variables() const { return n_ + 2 * m_; }
  int constraints() const { return m_; }
  const SparsityPattern& jacobian_pattern() const { return jacobian_; }
  const SparsityPattern& hessian_pattern() const { return hessian_; }
  void set_defer_hessians(bool defer) { nlp_->set_defer_hessians(defer); }
  bool has_values() const { return nlp_->has_values(); }

  void variable_bounds(double* lo, double* hi) const {
    nlp_->variable_bounds(lo, hi);
    for (int k = n_; k < n_ + 2 * m_; ++k) lo[k] = 0.0, hi[k] = std::numeric_limits<double>::infinity();
  }
  void constraint_bounds(double* lo, double* hi) const { nlp_->constraint_bounds(lo, hi); }

  void set_point(const double* x) {
    nlp_->set_point(x);
    std::copy(x, x + n_, x_.begin());
    std::copy(x + n_, x + n_ + m_, p_.begin());
    std::copy(x + n_ + m_, x + n_ + 2 * m_, n_elastic_.begin());
  }

  double objective() const {
    double f = 0.0;
    for (int r = 0; r < m_; ++r) f += rho_ * (p_[idx(r)] + n_elastic_[idx(r)]);
    for (int i = 0; i < n_; ++i) {
      const double d = x_[idx(i)] - x_r_[idx(i)];
      f += 0.5 * weight_[idx(i)] * d * d;
    }
    return f;
  }
  void objective_gradient(double* grad) const {
    for (int i = 0; i < n_; ++i) grad[i] = weight_[idx(i)] * (x_[idx(i)] - x_r_[idx(i)]);
    for (int k = n_; k < n_ + 2 * m_; ++k) grad[k] = rho_;
  }
  /// g(x) - p + n; the NLP's own g(x) is kept for accepted_by_outer().
  bool constraints(double* g) {
    if (!nlp_->constraints(g_original_.data())) return false;
    for (int r = 0; r < m_; ++r) g[r] = g_original_[idx(r)] - p_[idx(r)] + n_elastic_[idx(r)];
    return true;
  }
  /// Asks the method that started the restoration whether the current point (x, its NLP
  /// constraint values and objective) ends it; called after every accepted step.
  using Acceptance = bool (*)(void* context, const double* x, const double* g, double f);
  void set_acceptance(Acceptance accept, void* context) { accept_ = accept, context_ = context; }
  bool accepted_by_outer() const {
    return accept_ != nullptr && accept_(context_, x_.data(), g_original_.data(), nlp_->objective());
  }

  bool jacobian(double* values) {
    if (!nlp_->jacobian(values)) return false;
    for (int r = 0, k = nlp_jacobian_nonzeros_; r < m_; ++r) {
      values[k++] = -1.0;
      values[k++] = 1.0;
    }
    return true;
  }
  /// σ ζ D² on the x diagonal plus Σ λ_r ∇²g_r (the NLP's objective has no part in it).
  bool hessian(double objective_factor, const double* lambda, double* values) {
    std::fill(values + nlp_hessian_nonzeros_, values + hessian_.nonzeros(), 0.0);
    if (!nlp_->hessian(0.0, lambda, values)) return false;
    for (int i = 0; i < n_; ++i) values[diagonal_slot_[idx(i)]] += objective_factor * weight_[idx(i)];
    return true;
  }

 private:
  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }

  Nlp* nlp_ = nullptr;
  int n_ = 0, m_ = 0, nlp_jacobian_nonzeros_ = 0, nlp_hessian_nonzeros_ = 0;
  double rho_ = 1000.0, zeta_ = 0.0;
  Acceptance accept_ = nullptr;
  void* context_ = nullptr;
  SparsityPattern jacobian_, hessian_;
  std::vector<int> diagonal_slot_;
  std::vector<double> x_r_, weight_, x_, p_, n_elastic_, g_original_, g_lower_, g_upper_;
};

}  // namespace mintime
