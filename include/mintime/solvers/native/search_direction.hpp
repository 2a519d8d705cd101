#pragma once
// mintime/solvers/native/search_direction.hpp — the Newton step of the primal-dual equations,
// with the bound multipliers and the slacks eliminated:
//     [ W + Σ_x + δ_w I      Jᵀ ] [Δx]   [ -(∇φ_μ + Jᵀλ) ]
//     [ J                   -D  ] [Δλ] = [ -ĉ            ]
// D = δ_c on equality rows and δ_c + 1/(Σ_s + δ_w) on inequality rows; Δs, Δz, Δv follow.
//
//   ipm::SearchDirection direction;  direction.setup(n, m, hessian_pattern, jacobian_pattern, backend);
//   if (!direction.compute(data, data.hess.data(), /*objective=*/true)) { /* no step */ }
//   direction.resolve(data, c_soc);   // same factorisation, another constraint residual
//
// The inertia decides whether the step is a descent step (inertia_correction.hpp), when the
// backend reports it. LU backends report none: the step must then pass the inertia-free
// curvature test dxᵀ(W + Σ + δ_w)dx >= curvature_min·|dx|² (Chiang & Zavala). So does a step
// whose only extra negative eigenvalue is the last pivot of a dense variable, the uniform
// grid's shared ΔT: that pivot is a Schur complement summing every interval's terms, its sign
// flips by rounding on long grids, and regularising the whole Hessian for it would cost such
// grids their fast local convergence. Every KKT solve is iteratively refined (KktSolver::solve).

#include <algorithm>
#include <cmath>
#include <vector>

#include "../../graph/sparsity.hpp"
#include "inertia_correction.hpp"
#include "ipm_data.hpp"
#include "linear/kkt_solver.hpp"

namespace mintime::ipm {

/// The KKT solver and the vectors every system it solves is assembled from.
struct KktWorkspace {
  KktSolver kkt;
  std::vector<double> primal_diag, dual_diag, rhs, step;
};

class SearchDirection {
 public:
  bool setup(int n, int m, const SparsityPattern& hessian, const SparsityPattern& jacobian,
             KktBackend backend) {
    w_.kkt = KktSolver(backend);
    if (!w_.kkt.build(n, m, hessian, jacobian)) return false;
    for (auto* v : {&sigma_x_, &r_x_, &w_.primal_diag}) v->assign(idx(n), 0.0);
    for (auto* v : {&sigma_s_, &r_s_, &w_.dual_diag}) v->assign(idx(m), 0.0);
    w_.rhs.assign(idx(n + m), 0.0);
    w_.step.assign(idx(n + m), 0.0);
    return true;
  }
  void begin_solve() { inertia_.reset(); }

  /// data.d from the current iterate, with inertia correction; false if no perturbation up to
  /// δ_w_max gives a usable step. `objective` false: the restoration step (W = 0, no objective
  /// or barrier gradient: a minimum-norm step towards c = 0 in the metric Σ + ζ, ζ keeping
  /// free variables bounded).
  bool compute(IpmData& data, const double* hessian, bool objective) {
    primal_dual_terms(data, objective);
    const double zeta = objective ? 0.0 : std::max(P::restoration_zeta_min, std::sqrt(data.mu));
    Perturbation p = inertia_.first_trial(objective, data.mu);
    const int m = data.m();
    for (int trial = 0; trial < P::max_perturbation_trials; ++trial) {
      for (int i = 0; i < data.n(); ++i) w_.primal_diag[idx(i)] = sigma_x_[idx(i)] + p.delta_w + zeta;
      for (int r = 0; r < m; ++r)
        w_.dual_diag[idx(r)] =
            -(p.delta_c + (data.problem.inequality(r)
                               ? 1.0 / std::max(sigma_s_[idx(r)] + p.delta_w + zeta, P::sigma_min)
                               : 0.0));
      w_.kkt.matrix().assemble(hessian, data.jac.data(), w_.primal_diag.data(), w_.dual_diag.data());
      int negative = 0;
      const bool factored = w_.kkt.factorize(negative);
      if (trial == 0) inertia_.first_factorisation(factored);
      const bool inertia_known = negative >= 0 && !(negative == m + 1 && w_.kkt.dense_pivot_negative());
      bool good = factored && (!inertia_known || negative == m);
      if (good) {
        solve_reduced(data, p.delta_w + zeta, objective, nullptr);
        if (!inertia_known) good = curvature_ok(data);
      }
      if (good) {
        inertia_.accept(p);
        primal_shift_ = p.delta_w + zeta;
        return true;
      }
      if (!inertia_.next_trial(p, factored)) return false;
    }
    return false;
  }

  /// data.d again from the last factorisation, with `constraint_residual` in place of c(x, s)
  /// in the right-hand side (the second-order correction).
  void resolve(IpmData& data, const double* constraint_residual) {
    solve_reduced(data, primal_shift_, /*objective=*/true, constraint_residual);
  }

  KktWorkspace& workspace() { return w_; }
  double last_delta_w() const { return inertia_.last_delta_w(); }

 private:
  /// Σ and the barrier gradient's residuals r_x = ∇φ_μ + Jᵀλ, r_s = -λ + ∇_s φ_μ.
  void primal_dual_terms(const IpmData& data, bool objective) {
    const Iterate& it = data.it;
    const BoundBlock& xb = data.problem.x_bounds;
    const BoundBlock& sb = data.problem.s_bounds;
    for (int i = 0; i < data.n(); ++i) {
      if (data.problem.fixed(i)) {  // Δx = 0: a large diagonal, no coupling left after zeroing r_x
        sigma_x_[idx(i)] = P::fixed_variable_diagonal;
        r_x_[idx(i)] = 0.0;
        continue;
      }
      sigma_x_[idx(i)] = xb.sigma(i, it.x, it.z_L, it.z_U);
      r_x_[idx(i)] =
          objective ? data.grad[idx(i)] + data.jtl[idx(i)] + xb.barrier_gradient(i, it.x[idx(i)], data.mu)
                    : 0.0;
    }
    for (int r = 0; r < data.m(); ++r) {
      if (!data.problem.inequality(r)) continue;
      sigma_s_[idx(r)] = sb.sigma(r, it.s, it.v_L, it.v_U);
      r_s_[idx(r)] = objective ? -it.lambda[idx(r)] + sb.barrier_gradient(r, it.s[idx(r)], data.mu) : 0.0;
    }
  }

  /// The step from the current factorisation; `constraint_residual` null: c(x, s).
  void solve_reduced(IpmData& data, double primal_shift, bool objective, const double* constraint_residual) {
    const int n = data.n(), m = data.m();
    Iterate& it = data.it;
    Direction& d = data.d;
    for (int i = 0; i < n; ++i) w_.rhs[idx(i)] = -r_x_[idx(i)];
    for (int r = 0; r < m; ++r) {
      const double c = constraint_residual != nullptr ? constraint_residual[r]
                                                      : data.problem.residual(r, data.g.data(), it.s.data());
      w_.rhs[idx(n + r)] = -(data.problem.inequality(r)
                                 ? c + r_s_[idx(r)] / std::max(sigma_s_[idx(r)] + primal_shift, P::sigma_min)
                                 : c);
    }
    w_.kkt.solve(w_.rhs.data(), w_.step.data());
    for (int i = 0; i < n; ++i) d.x[idx(i)] = w_.step[idx(i)];
    for (int r = 0; r < m; ++r) {
      d.lambda[idx(r)] = w_.step[idx(n + r)];
      d.s[idx(r)] = data.problem.inequality(r) ? (d.lambda[idx(r)] - r_s_[idx(r)]) /
                                                     std::max(sigma_s_[idx(r)] + primal_shift, P::sigma_min)
                                               : 0.0;
    }
    const double mu = objective ? data.mu : 0.0;
    data.problem.x_bounds.multiplier_step(it.x, d.x, it.z_L, it.z_U, mu, d.z_L, d.z_U);
    data.problem.s_bounds.multiplier_step(it.s, d.s, it.v_L, it.v_U, mu, d.v_L, d.v_U);
  }

  /// dxᵀ(W + Σ + δ)dx from the solved system (no matrix product needed):
  /// K_xx dx = rhs_x - Jᵀdλ and J dx = rhs_c + D dλ.
  bool curvature_ok(const IpmData& data) const {
    const Direction& d = data.d;
    const int n = data.n();
    double curvature = 0.0, norm = 0.0;
    for (int i = 0; i < n; ++i) {
      curvature += d.x[idx(i)] * w_.rhs[idx(i)];
      norm += d.x[idx(i)] * d.x[idx(i)];
    }
    for (int r = 0; r < data.m(); ++r)
      curvature -= d.lambda[idx(r)] * (w_.rhs[idx(n + r)] - w_.dual_diag[idx(r)] * d.lambda[idx(r)]);
    return std::isfinite(curvature) && curvature >= P::curvature_min * norm;
  }

  KktWorkspace w_;
  std::vector<double> sigma_x_, sigma_s_, r_x_, r_s_;
  InertiaCorrection inertia_;
  double primal_shift_ = 0.0;  ///< δ_w + ζ of the last factorisation (for the corrected solve)
};

}  // namespace mintime::ipm
