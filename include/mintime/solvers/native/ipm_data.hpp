#pragma once
// mintime/solvers/native/ipm_data.hpp — the state the parts of the interior point share (as
// Ipopt's IpoptData and its current-point quantities): the problem, the iterate, the search
// direction, the trial point, the NLP's values at the iterate, μ, the filter and the counters.
//
//   ipm::IpmData data;  data.setup(n, m, nlp.jacobian_pattern(), hessian_nonzeros);
//   if (!data.evaluate(nlp)) { /* NaN/Inf at it.x */ }      // f, ∇f, g, J, Jᵀλ
//   data.make_trial(alpha);  data.evaluate_trial(nlp);      // x + αΔx, s + αΔs and f, g there
//
// Sized in setup(); nothing here allocates afterwards.

#include <chrono>
#include <cmath>
#include <vector>

#include "../../graph/sparsity.hpp"
#include "barrier_problem.hpp"
#include "filter.hpp"
#include "iterate.hpp"

namespace mintime::ipm {

struct IpmData {
  BarrierProblem problem;
  Iterate it;        ///< the current iterate
  Direction d;       ///< the search direction from it
  TrialPoint trial;  ///< the point the line search tries
  Filter filter;

  // The NLP at it.x (objective scaled).
  double f = 0.0;
  std::vector<double> grad, g, jac, jtl;  ///< ∇f, g, J's values, Jᵀλ
  std::vector<double> hess, zero_hess;    ///< W's values; zeros (the restoration step's W)
  std::vector<int> jac_rows, jac_cols;

  double mu = 0.0;                          ///< barrier parameter
  double scale = 1.0;                       ///< objective scale: the method sees scale·f
  double theta_min = 0.0, theta_max = 0.0;  ///< the filter's θ_min and θ_max, from θ at the starting point
  double alpha_last = 0.0;                  ///< primal step of the last accepted line-search point
  int iterations = 0;
  int second_order_corrections = 0;  ///< accepted corrected steps in this solve
  int watched_steps = 0;             ///< full steps the watchdog took unchecked in this solve
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();

  void setup(int n, int m, const SparsityPattern& jacobian, int hessian_nonzeros) {
    problem.resize(n, m);
    it.resize(n, m);
    d.resize(n, m);
    trial.resize(n, m);
    grad.assign(idx(n), 0.0);
    jtl.assign(idx(n), 0.0);
    g.assign(idx(m), 0.0);
    jac.assign(idx(jacobian.nonzeros()), 0.0);
    jac_rows = jacobian.rows;
    jac_cols = jacobian.cols;
    hess.assign(idx(hessian_nonzeros), 0.0);
    zero_hess.assign(hess.size(), 0.0);
  }

  int n() const { return problem.n; }
  int m() const { return problem.m; }
  bool deadline_passed() const { return std::chrono::steady_clock::now() >= deadline; }

  /// θ and φ_μ at the current iterate.
  double theta() const { return problem.theta(g.data(), it.s.data()); }
  double max_violation() const { return problem.max_violation(g.data(), it.s.data()); }
  double barrier() const { return problem.barrier(f, it.x.data(), it.s.data(), mu); }

  /// f, g, ∇f, J and Jᵀλ at it.x; false on NaN/Inf. `hessian_expected`: integrate at second
  /// order right away, because a Newton step from this point will need the Hessian (a
  /// first-order pass first would be wasted).
  template <class Nlp>
  bool evaluate(Nlp& nlp, bool hessian_expected = true) {
    nlp.set_defer_hessians(!hessian_expected);
    nlp.set_point(it.x.data());
    // At a new point (a start, a restored or re-centred one) the derivative pass integrates
    // the intervals and yields their values too; asking for the values first would integrate
    // twice. After a line search the values are the accepted trial's and are kept.
    if (!nlp.has_values() && !nlp.jacobian(jac.data())) return false;
    f = scale * nlp.objective();
    if (!std::isfinite(f) || !nlp.constraints(g.data())) return false;
    nlp.objective_gradient(grad.data());
    for (double& v : grad) v *= scale;
    if (!nlp.jacobian(jac.data())) return false;
    update_jtl();
    return true;
  }

  /// Jᵀλ for the current λ.
  void update_jtl() {
    std::fill(jtl.begin(), jtl.end(), 0.0);
    for (std::size_t k = 0; k < jac.size(); ++k)
      jtl[idx(jac_cols[k])] += jac[k] * it.lambda[idx(jac_rows[k])];
  }

  /// trial = (x + αΔx, s + αΔs); fixed variables stay where they are.
  void make_trial(double alpha) {
    for (int i = 0; i < n(); ++i)
      trial.x[idx(i)] = problem.fixed(i) ? it.x[idx(i)] : it.x[idx(i)] + alpha * d.x[idx(i)];
    for (int r = 0; r < m(); ++r) trial.s[idx(r)] = it.s[idx(r)] + alpha * d.s[idx(r)];
  }

  /// Constraint values and objective at the trial point; false on NaN/Inf.
  template <class Nlp>
  bool evaluate_trial(Nlp& nlp) {
    nlp.set_point(trial.x.data());
    trial.f = scale * nlp.objective();
    return std::isfinite(trial.f) && nlp.constraints(trial.g.data());
  }
  double trial_theta() const { return problem.theta(trial.g.data(), trial.s.data()); }
  double trial_barrier() const { return problem.barrier(trial.f, trial.x.data(), trial.s.data(), mu); }
};

}  // namespace mintime::ipm
