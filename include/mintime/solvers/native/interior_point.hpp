#pragma once
// mintime/solvers/native/interior_point.hpp — a primal-dual interior-point method on the sparse KKT system.
//
//   mintime::InteriorPoint<mintime::ShootingNlp<Rocket>> ipm;
//   ipm.setup(nlp, mintime::KktBackend::EigenLdlt);          // once per NLP structure
//   mintime::IpmStart start{x0.data()};                       // optionally multipliers, mu, push
//   mintime::IpmOutcome outcome = ipm.solve(nlp, start, options, objective_scale, deadline);
//   // ipm.x(), ipm.lambda(), ipm.z_lower(), ipm.z_upper(), ipm.iterations()
//
// The method follows Wächter & Biegler's (Ipopt's) design, reduced to what these NLPs need:
//   min f(x)  s.t.  g_L <= g(x) <= g_U,  x_L <= x <= x_U.
// Inequality rows get slacks s (g(x) - s = 0, g_L <= s <= g_U); all bounds go into a
// logarithmic barrier with parameter mu, decreased monotonically (Fiacco–McCormick:
// mu <- max(tol/10, min(0.2 mu, mu^1.5)) once the barrier problem is solved to 10 mu).
// Each iteration solves one Newton system, the bound multipliers and the slacks eliminated:
//     [ W + Σ_x + δ_w I      Jᵀ ] [dx]   [ -(∇φ_mu + Jᵀλ) ]
//     [ J                   -D  ] [dλ] = [ -ĉ            ]
// with D = δ_c on equality rows and δ_c + 1/(Σ_s + δ_w) on inequality rows.
//   - Inertia correction: with an LDLᵀ backend the factorisation must show exactly m negative
//     eigenvalues, otherwise δ_w grows (1e-4, then x100 / x8; later iterations start from a
//     third of the last δ_w; a zero pivot adds δ_c). After three iterations in a row whose
//     unperturbed system was singular, the rest of the solve starts perturbed. LU backends
//     give no inertia: the step must then pass the
//     curvature test dxᵀ(W + Σ + δ_w)dx >= 1e-10 |dx|² (inertia-free, Chiang & Zavala). So
//     does a step whose only extra negative eigenvalue is the last pivot of a dense variable
//     (the uniform grid's shared ΔT), whose sign rounding flips on long grids.
//   - Step: fraction-to-the-boundary rule (τ = max(0.99, 1 - mu)) for primal and dual
//     variables, then a backtracking filter line search on (θ = |c|₁, barrier objective φ)
//     with Ipopt's switching condition and Armijo rule. Near feasibility (θ <= θ_min), a
//     rejected full step that raised θ first gets up to four second-order corrections
//     (Ipopt's: the same factorisation, the trial point's constraint values folded into the
//     right-hand side) before backtracking. Not farther out: on 300 random problems per
//     plant, corrections everywhere verified fewer Van der Pol solves than corrections near
//     feasibility (211 vs 215) in 18% more iterations, and moved Table I's Van der Pol solve
//     to another local optimum; near feasibility only, rocket iterations fell 14%.
//   - When the line search fails: first re-centring (mu raised, z = mu / slack, least-squares
//     λ; up to 4 times per solve), which rescues warm starts stuck at bounds whose active set
//     changed; then restoration, first minimum-norm Gauss–Newton steps on the constraints
//     (the same KKT matrix with W = 0 and no objective) until the filter accepts the point,
//     and if they cannot reduce θ, Ipopt's elastic restoration problem (restoration_nlp.hpp)
//     solved by a nested interior point. Only when that converges to a point the filter does
//     not accept is the problem reported locally infeasible. A primal-dual warm start skips
//     the elastic stage (the controller retries such a failure cold). Four accepted steps
//     shorter than 0.05 far from feasibility (crawling) also go to restoration; if it fails,
//     the saved iterate is restored and the crawl goes on.
//   - Deadline: no iteration is started that would probably end past it (the longest
//     iteration so far is the estimate), and a line search stops between trial points
//     once it has passed.
//   - Starting multipliers: least squares (one extra factorisation) for a cold start, or the
//     warm start's (slack multipliers rebuilt consistently with λ). A primal-dual warm start
//     lowers mu one step per iteration.
//   - Derivatives: a point that will take a Newton step is integrated at second order once
//     (values, Jacobian, Hessian blocks); a point predicted to converge (error below
//     sqrt(tol), mu at most tol) at first order only (ShootingNlp::set_defer_hessians).
//   - Every KKT solve is iteratively refined (KktSolver::solve).
// Everything is allocated in setup(); solve() allocates nothing (the KKT backend permitting,
// see linear/kkt_solver.hpp).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <vector>

#include "linear/kkt_solver.hpp"
#include "../solver_options.hpp"
#include "restoration_nlp.hpp"

namespace mintime {

/// How a native solve ended; mapped to mintime::Status by the NativeSolver.
enum class IpmOutcome {
  Converged,         ///< error below tolerance and constraints below constraint_tolerance
  Acceptable,        ///< acceptable_tolerance met for acceptable_iterations iterations
  MaxIterations,     ///< iteration cap reached
  TimeLimit,         ///< wall-clock budget exhausted
  Infeasible,        ///< restoration could not reduce the constraint violation
  EvaluationError,   ///< NaN/Inf from the model at the starting point or in every trial
  NumericalFailure,  ///< singular KKT system beyond regularisation, or diverging iterates
};

/// Starting point of a solve. Null multiplier pointers: least-squares λ and z = 1.
struct IpmStart {
  const double* x = nullptr;
  const double* lambda = nullptr;
  const double* z_lower = nullptr;
  const double* z_upper = nullptr;
  double mu = 0.1;
  double bound_push = 1e-2;
  /// Without z_lower/z_upper: z = mu / slack (centred) instead of 1.
  bool centred_bound_multipliers = false;
};

/// `kNested`: this instance solves the elastic restoration problem of another one (no
/// restoration of its own; it stops as soon as the outer method accepts its point).
template <class Nlp, bool kNested = false>
class InteriorPoint {
 public:
  /// Sizes every buffer and analyses the KKT pattern. False if the backend refuses it. (The
  /// elastic restoration problem is set up at its first use: it is needed rarely, never in a
  /// primal-dual warm start, and costs a second symbolic analysis of a larger system.)
  bool setup(Nlp& nlp, KktBackend backend) {
    nlp.set_defer_hessians(true);
    n_ = nlp.variables();
    m_ = nlp.constraints();
    kkt_ = KktSolver(backend);
    if (!kkt_.build(n_, m_, nlp.hessian_pattern(), nlp.jacobian_pattern())) return false;
    jac_rows_ = nlp.jacobian_pattern().rows;
    jac_cols_ = nlp.jacobian_pattern().cols;
    for (auto* v : {&xl_, &xu_, &x_, &zl_, &zu_, &grad_, &jtl_, &sigma_x_, &primal_diag_, &dx_, &dzl_, &dzu_, &x_trial_,
                    &r_x_, &saved_x_, &saved_zl_, &saved_zu_, &kept_dx_, &kept_dzl_, &kept_dzu_})
      v->assign(idx(n_), 0.0);
    for (auto* v : {&gl_, &gu_, &s_, &lambda_, &vl_, &vu_, &g_, &sigma_s_, &dual_diag_, &dlambda_, &ds_, &dvl_, &dvu_,
                    &s_trial_, &g_trial_, &r_s_, &saved_s_, &saved_lambda_, &saved_vl_, &saved_vu_, &c_soc_, &kept_ds_,
                    &kept_dlambda_, &kept_dvl_, &kept_dvu_})
      v->assign(idx(m_), 0.0);
    rhs_.assign(idx(n_ + m_), 0.0);
    step_.assign(idx(n_ + m_), 0.0);
    jac_.assign(idx(nlp.jacobian_pattern().nonzeros()), 0.0);
    hess_.assign(idx(nlp.hessian_pattern().nonzeros()), 0.0);
    zero_hess_.assign(hess_.size(), 0.0);
    inequality_.assign(idx(m_), 0);
    fixed_.assign(idx(n_), 0);
    if constexpr (!kNested) {
      elastic_.backend = backend;
      elastic_.built = elastic_.ready = false;
    }
    return true;
  }

  IpmOutcome solve(Nlp& nlp, const IpmStart& start, const SolverOptions& o, double objective_scale,
                   std::chrono::steady_clock::time_point deadline) {
    options_ = &o;
    elastic_allowed_ = start.lambda == nullptr;
    scale_ = objective_scale;
    deadline_ = deadline;
    iterations_ = 0;
    second_order_corrections_ = 0;
    delta_w_last_ = 0.0;
    singular_iterations_ = 0;
    filter_size_ = 0;
    nlp.variable_bounds(xl_.data(), xu_.data());
    nlp.constraint_bounds(gl_.data(), gu_.data());
    for (int r = 0; r < m_; ++r) inequality_[idx(r)] = gl_[idx(r)] != gu_[idx(r)];
    // A variable whose bounds coincide is a parameter: it stays at its bound, outside the
    // barrier (as Ipopt's fixed_variable_treatment = make_parameter).
    for (int i = 0; i < n_; ++i) {
      fixed_[idx(i)] = finite(xl_[idx(i)]) && finite(xu_[idx(i)]) &&
                       xu_[idx(i)] - xl_[idx(i)] <= 1e-12 * std::max(1.0, std::abs(xl_[idx(i)]));
      if (fixed_[idx(i)]) xl_[idx(i)] = xu_[idx(i)] = 0.5 * (xl_[idx(i)] + xu_[idx(i)]);
    }

    // Starting point strictly inside the bounds.
    for (int i = 0; i < n_; ++i)
      x_[idx(i)] = fixed_[idx(i)] ? xl_[idx(i)] : push_inside(start.x[i], xl_[idx(i)], xu_[idx(i)], start.bound_push);
    // One evaluation with first derivatives serves the slacks, the multipliers and the first test.
    if (!evaluate(nlp, x_.data(), /*derivatives=*/true)) return IpmOutcome::EvaluationError;
    for (int r = 0; r < m_; ++r)
      s_[idx(r)] = inequality_[idx(r)] ? push_inside(g_[idx(r)], gl_[idx(r)], gu_[idx(r)], start.bound_push) : 0.0;
    mu_ = start.mu;
    // A primal-dual warm start lowers the barrier one step per iteration: its pushed-off
    // active bounds sit at z·slack ~ bound push, and jumping straight to tol/10 asks the first
    // Newton step to move them by orders of magnitude (Van der Pol: 17 iterations instead of 1).
    max_mu_updates_ = start.lambda ? 1 : std::numeric_limits<int>::max();
    for (int i = 0; i < n_; ++i) {
      const double free_l = start.centred_bound_multipliers ? mu_ / std::max(x_[idx(i)] - xl_[idx(i)], kTiny) : 1.0;
      const double free_u = start.centred_bound_multipliers ? mu_ / std::max(xu_[idx(i)] - x_[idx(i)], kTiny) : 1.0;
      zl_[idx(i)] = has_lower(i) ? (start.z_lower ? std::max(start.z_lower[i] * scale_, kMultiplierFloor) : free_l) : 0.0;
      zu_[idx(i)] = has_upper(i) ? (start.z_upper ? std::max(start.z_upper[i] * scale_, kMultiplierFloor) : free_u) : 0.0;
    }
    if (start.lambda) {
      for (int r = 0; r < m_; ++r) lambda_[idx(r)] = start.lambda[r] * scale_;
    } else if (!least_squares_multipliers()) {
      std::fill(lambda_.begin(), lambda_.end(), 0.0);
    }
    for (int r = 0; r < m_; ++r) {
      // Slack multipliers consistent with λ (stationarity in s: -λ - v_L + v_U = 0): the
      // side λ presses on carries |λ| on top of the centred value mu / slack of the other.
      vl_[idx(r)] = vu_[idx(r)] = 0.0;
      if (!inequality_[idx(r)]) continue;
      const bool lo = finite(gl_[idx(r)]), hi = finite(gu_[idx(r)]);
      const double base_l = lo ? mu_ / std::max(s_[idx(r)] - gl_[idx(r)], kTiny) : 0.0;
      const double base_u = hi ? mu_ / std::max(gu_[idx(r)] - s_[idx(r)], kTiny) : 0.0;
      const double l = lambda_[idx(r)];
      if (l <= 0.0 && lo) {
        vu_[idx(r)] = base_u;
        vl_[idx(r)] = base_u - l;
      } else if (l > 0.0 && hi) {
        vl_[idx(r)] = base_l;
        vu_[idx(r)] = base_l + l;
      } else {
        vl_[idx(r)] = base_l;
        vu_[idx(r)] = base_u;
      }
    }
    update_jtl();  // same point, new λ

    const double theta0 = theta(g_.data(), s_.data());
    theta_max_ = 1e4 * std::max(1.0, theta0);
    theta_min_ = 1e-4 * std::max(1.0, theta0);
    int acceptable_count = 0, recenterings = 0, tiny_steps = 0;
    bool escape_crawl = true;
    std::chrono::steady_clock::duration longest_iteration{0};
    auto iteration_start = std::chrono::steady_clock::now();

    for (;;) {
      // Convergence, then the barrier update.
      const double error = optimality_error(0.0);
      const double violation = max_violation();
      if (error <= o.tolerance && violation <= o.constraint_tolerance) return IpmOutcome::Converged;
      acceptable_count = (error <= o.acceptable_tolerance && violation <= std::max(o.constraint_tolerance, 1e-6))
                             ? acceptable_count + 1 : 0;
      if (acceptable_count >= o.acceptable_iterations) return IpmOutcome::Acceptable;
      if (iterations_ >= o.max_iterations) return IpmOutcome::MaxIterations;
      // Stop when the next iteration would probably end past the deadline (the longest one
      // so far as the estimate), not when it has passed: a real-time step must not overrun.
      const auto now = std::chrono::steady_clock::now();
      if (now + longest_iteration >= deadline_) return IpmOutcome::TimeLimit;
      if (iterations_ > 0) longest_iteration = std::max(longest_iteration, now - iteration_start);
      iteration_start = now;
      const double mu_floor = o.tolerance / 10.0;
      for (int updates = 0; updates < max_mu_updates_ && mu_ > mu_floor && optimality_error(mu_) <= 10.0 * mu_; ++updates) {
        const double next = std::max(mu_floor, std::min(0.2 * mu_, std::pow(mu_, 1.5)));
        if (next >= mu_) break;
        mu_ = next;
        filter_size_ = 0;
      }
      ++iterations_;

      // The Hessian only now: the convergence test above needed first derivatives only.
      if (!nlp.hessian(scale_, lambda_.data(), hess_.data())) return IpmOutcome::EvaluationError;
      if (!newton_step(hess_.data(), /*objective=*/true)) return IpmOutcome::NumericalFailure;
      if (o.native.print_level > 1) std::fprintf(stderr, "native step: dx %.2e dlambda %.2e alpha_max %.2e\n", norm_inf(dx_), norm_inf(dlambda_), fraction_to_boundary_primal(std::max(0.99, 1.0 - mu_)));
      if (line_search(nlp)) {
        // Newton's quadratic convergence: from an error e with the barrier at or below the
        // tolerance the next error is about max(e², mu), so below sqrt(tol) the next point
        // probably converges and needs first derivatives only. (The barrier's floor, tol/10,
        // is seldom reached: Fiacco–McCormick's last update lands between it and tol, and
        // the 4-node rocket converged there with a second-order pass it never used.) A wrong
        // guess costs time, never accuracy.
        const bool converging = mu_ <= o.tolerance && error <= std::sqrt(o.tolerance);
        if (!evaluate(nlp, x_.data(), true, !converging)) return IpmOutcome::EvaluationError;
        if constexpr (kNested) {
          if (nlp.accepted_by_outer()) return IpmOutcome::Converged;
        }
        tiny_steps = alpha_last_ < kTinyStep ? tiny_steps + 1 : 0;
        if (!kNested && escape_crawl && tiny_steps >= kTinyStepsBeforeRestoration &&
            theta(g_.data(), s_.data()) > o.constraint_tolerance) {
          // Crawling: the filter accepts only tiny steps along a poor direction, far from
          // feasibility (Van der Pol, dynamic grid: 20 iterations of alpha ~ 1e-3). A few
          // restoration steps move to a better-conditioned point, as Ipopt's watchdog and
          // restoration do. If restoration fails from here, the crawl resumes where it was
          // (it still may get through), and this shortcut is not tried again in this solve.
          tiny_steps = 0;
          if (o.native.print_level > 0) std::fprintf(stderr, "native it %3d  tiny steps: restoration (theta %.3e)\n", iterations_, theta(g_.data(), s_.data()));
          save_iterate();
          const IpmOutcome restoration = restore_or_fail(nlp);
          if (restoration == IpmOutcome::TimeLimit || restoration == IpmOutcome::MaxIterations) return restoration;
          if (restoration != IpmOutcome::Converged) {
            escape_crawl = false;
            restore_iterate();
            if (!evaluate(nlp, x_.data(), true)) return IpmOutcome::EvaluationError;
          }
          alpha_last_ = 1.0;
        }
      } else {
        if (line_search_timed_out_) return IpmOutcome::TimeLimit;
        if (recenterings < kMaxRecenterings) {
          // Stuck at the bounds (typically a warm start whose active set changed: tiny mu,
          // huge multipliers, fraction-to-boundary steps of 1e-2): raise the barrier and
          // re-centre the multipliers instead of taking the slow restoration path.
          ++recenterings;
          if (o.native.print_level > 0) std::fprintf(stderr, "native it %3d  line search failed: re-centring\n", iterations_);
          recenter(std::max(10.0 * mu_, std::min(0.1, max_violation())));
          // The NLP still holds the last rejected trial point: back to x_, so that the next
          // Hessian is taken where the step starts.
          if (!evaluate(nlp, x_.data(), true)) return IpmOutcome::EvaluationError;
          continue;
        }
        if (o.native.print_level > 0) std::fprintf(stderr, "native it %3d  line search failed: restoration (theta %.3e)\n", iterations_, theta(g_.data(), s_.data()));
        const IpmOutcome restoration = restore_or_fail(nlp);  // leaves the point evaluated
        if (restoration != IpmOutcome::Converged) return restoration;
      }
      for (int i = 0; i < n_; ++i)
        if (!(std::abs(x_[idx(i)]) < 1e20)) return IpmOutcome::NumericalFailure;  // diverging
      if (o.native.print_level > 0)
        std::fprintf(stderr, "native it %3d  mu %.1e  theta %.3e  f %.8e  err %.2e  dw %.1e  alpha %.2e\n", iterations_, mu_,
                     theta(g_.data(), s_.data()), f_ / scale_, optimality_error(0.0), delta_w_last_, alpha_last_);
    }
  }

  const std::vector<double>& x() const { return x_; }
  /// Multipliers in the problem's objective units (the objective scale divided out).
  double lambda(int r) const { return lambda_[idx(r)] / scale_; }
  double z_lower(int i) const { return zl_[idx(i)] / scale_; }
  double z_upper(int i) const { return zu_[idx(i)] / scale_; }
  int iterations() const { return iterations_; }
  /// Steps of this solve taken through a second-order correction.
  int second_order_corrections() const { return second_order_corrections_; }
  double mu() const { return mu_; }

 private:
  static constexpr double kTiny = 1e-300;
  static constexpr double kMultiplierFloor = 1e-8;
  static constexpr double kDamping = 1e-5;  // Ipopt's kappa_d: linear damping of one-sided bounds
  static constexpr int kFilterCapacity = 64;
  static constexpr int kMaxRecenterings = 4;  // per solve, before restoration
  static constexpr int kSingularIterations = 3;  // Ipopt's degen_iters_max
  static constexpr double kTinyStep = 0.05;          // accepted primal step counted as crawling
  static constexpr int kTinyStepsBeforeRestoration = 4;
  static constexpr double kFixedDiagonal = 1e12;  // KKT diagonal of a fixed variable
  static constexpr double kElasticPenalty = 1000.0;   // ρ of the elastic restoration (Ipopt's)
  static constexpr double kRestoredSlackPush = 1e-8;  // slacks after restoration, inside their bounds
  static constexpr int kMaxSecondOrderCorrections = 4;   // Ipopt's max_soc
  static constexpr double kSecondOrderDecrease = 0.99;   // Ipopt's kappa_soc

  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  static double norm_inf(const std::vector<double>& v) {
    double m = 0.0;
    for (double e : v) m = std::max(m, std::abs(e));
    return m;
  }
  static bool finite(double v) { return std::abs(v) < 1e19; }
  /// Bounds of free variables that enter the barrier (fixed variables have none).
  bool has_lower(int i) const { return !fixed_[idx(i)] && finite(xl_[idx(i)]); }
  bool has_upper(int i) const { return !fixed_[idx(i)] && finite(xu_[idx(i)]); }

  /// Ipopt's bound push: at least min(push·max(1,|b|), push·(u - l)/2) inside each bound.
  static double push_inside(double v, double lo, double hi, double push) {
    const bool has_lo = finite(lo), has_hi = finite(hi);
    if (has_lo && has_hi) {
      const double width = hi - lo;
      if (!(width > 0.0)) return lo;
      const double pl = std::min(push * std::max(1.0, std::abs(lo)), 0.5 * push * width);
      const double pu = std::min(push * std::max(1.0, std::abs(hi)), 0.5 * push * width);
      return std::clamp(v, lo + pl, hi - pu);
    }
    if (has_lo) return std::max(v, lo + push * std::max(1.0, std::abs(lo)));
    if (has_hi) return std::min(v, hi - push * std::max(1.0, std::abs(hi)));
    return v;
  }

  /// `hessian_expected`: integrate at second order right away, because a Newton step from
  /// this point will need the Hessian (a first-order pass first would be wasted).
  bool evaluate(Nlp& nlp, const double* x, bool derivatives, bool hessian_expected = true) {
    nlp.set_defer_hessians(!hessian_expected);
    nlp.set_point(x);
    f_ = scale_ * nlp.objective();
    if (!std::isfinite(f_) || !nlp.constraints(g_.data())) return false;
    if (!derivatives) return true;
    nlp.objective_gradient(grad_.data());
    for (double& v : grad_) v *= scale_;
    if (!nlp.jacobian(jac_.data())) return false;
    update_jtl();
    return true;
  }

  /// Jᵀλ for the current λ.
  void update_jtl() {
    std::fill(jtl_.begin(), jtl_.end(), 0.0);
    for (std::size_t k = 0; k < jac_.size(); ++k) jtl_[idx(jac_cols_[k])] += jac_[k] * lambda_[idx(jac_rows_[k])];
  }

  /// Row r of c(x, s): g_r - s_r on inequality rows, g_r - g_L,r on equality rows.
  double residual(int r, const double* g, const double* s) const {
    return g[r] - (inequality_[idx(r)] ? s[r] : gl_[idx(r)]);
  }
  double theta(const double* g, const double* s) const {
    double t = 0.0;
    for (int r = 0; r < m_; ++r) t += std::abs(residual(r, g, s));
    return t;
  }
  double max_violation() const {
    double v = 0.0;
    for (int r = 0; r < m_; ++r) v = std::max(v, std::abs(residual(r, g_.data(), s_.data())));
    return v;
  }

  /// Barrier objective φ_mu at (f, x, s).
  double barrier(double f, const double* x, const double* s) const {
    double phi = f;
    for (int i = 0; i < n_; ++i)
      if (!fixed_[idx(i)]) phi += bound_terms(x[i], xl_[idx(i)], xu_[idx(i)]);
    for (int r = 0; r < m_; ++r)
      if (inequality_[idx(r)]) phi += bound_terms(s[r], gl_[idx(r)], gu_[idx(r)]);
    return phi;
  }
  double bound_terms(double v, double lo, double hi) const {
    const bool has_lo = finite(lo), has_hi = finite(hi);
    double t = 0.0;
    if (has_lo) t -= mu_ * std::log(v - lo);
    if (has_hi) t -= mu_ * std::log(hi - v);
    if (has_lo && !has_hi) t += kDamping * mu_ * (v - lo);
    if (has_hi && !has_lo) t += kDamping * mu_ * (hi - v);
    return t;
  }
  /// d/dv of bound_terms.
  double bound_gradient(double v, double lo, double hi) const {
    const bool has_lo = finite(lo), has_hi = finite(hi);
    double d = 0.0;
    if (has_lo) d -= mu_ / (v - lo);
    if (has_hi) d += mu_ / (hi - v);
    if (has_lo && !has_hi) d += kDamping * mu_;
    if (has_hi && !has_lo) d -= kDamping * mu_;
    return d;
  }

  /// Ipopt's scaled optimality error of the barrier problem with parameter mu (0: the NLP).
  double optimality_error(double mu) const {
    double dual = 0.0, compl_ = 0.0, multiplier_sum = 0.0, bound_sum = 0.0;
    int bounds = 0;
    for (int i = 0; i < n_; ++i) {
      if (fixed_[idx(i)]) continue;
      dual = std::max(dual, std::abs(grad_[idx(i)] + jtl_[idx(i)] - zl_[idx(i)] + zu_[idx(i)]));
      if (finite(xl_[idx(i)])) {
        compl_ = std::max(compl_, std::abs(zl_[idx(i)] * (x_[idx(i)] - xl_[idx(i)]) - mu));
        bound_sum += zl_[idx(i)];
        ++bounds;
      }
      if (finite(xu_[idx(i)])) {
        compl_ = std::max(compl_, std::abs(zu_[idx(i)] * (xu_[idx(i)] - x_[idx(i)]) - mu));
        bound_sum += zu_[idx(i)];
        ++bounds;
      }
    }
    for (int r = 0; r < m_; ++r) {
      multiplier_sum += std::abs(lambda_[idx(r)]);
      if (!inequality_[idx(r)]) continue;
      dual = std::max(dual, std::abs(-lambda_[idx(r)] - vl_[idx(r)] + vu_[idx(r)]));
      if (finite(gl_[idx(r)])) {
        compl_ = std::max(compl_, std::abs(vl_[idx(r)] * (s_[idx(r)] - gl_[idx(r)]) - mu));
        bound_sum += vl_[idx(r)];
        ++bounds;
      }
      if (finite(gu_[idx(r)])) {
        compl_ = std::max(compl_, std::abs(vu_[idx(r)] * (gu_[idx(r)] - s_[idx(r)]) - mu));
        bound_sum += vu_[idx(r)];
        ++bounds;
      }
    }
    constexpr double s_max = 100.0;
    const double s_d = std::max(s_max, (multiplier_sum + bound_sum) / std::max(1, m_ + bounds)) / s_max;
    const double s_c = std::max(s_max, bound_sum / std::max(1, bounds)) / s_max;
    if (options_ && options_->native.print_level > 2)
      std::fprintf(stderr, "  error parts: dual %.2e (s_d %.2e) primal %.2e compl %.2e (s_c %.2e)\n", dual, s_d, max_violation(), compl_, s_c);
    return std::max({dual / s_d, max_violation(), compl_ / s_c});
  }

  /// λ minimising |∇f - z_L + z_U + Jᵀλ|: one solve with W = 0, Σ = I. False if it fails or
  /// the multipliers come out huge (Ipopt's constr_mult_init_max = 1e3).
  bool least_squares_multipliers() {
    std::fill(primal_diag_.begin(), primal_diag_.end(), 1.0);
    std::fill(dual_diag_.begin(), dual_diag_.end(), -1e-12);
    kkt_.matrix().assemble(zero_hess_.data(), jac_.data(), primal_diag_.data(), dual_diag_.data());
    int negative = 0;
    if (!kkt_.factorize(negative)) return false;
    for (int i = 0; i < n_; ++i) rhs_[idx(i)] = -(grad_[idx(i)] - zl_[idx(i)] + zu_[idx(i)]);
    for (int r = 0; r < m_; ++r) rhs_[idx(n_ + r)] = 0.0;
    kkt_.solve(rhs_.data(), step_.data());
    double largest = 0.0;
    for (int r = 0; r < m_; ++r) largest = std::max(largest, std::abs(step_[idx(n_ + r)]));
    if (!(largest <= 1e3)) return false;
    for (int r = 0; r < m_; ++r) lambda_[idx(r)] = step_[idx(n_ + r)];
    return true;
  }

  /// Search direction (dx, ds, dλ, dz, dv) with inertia correction. `objective` false: the
  /// restoration step (W = 0, no objective or barrier gradient, only the constraints).
  bool newton_step(const double* hessian, bool objective) {
    for (int i = 0; i < n_; ++i) {
      if (fixed_[idx(i)]) {  // dx = 0: a unit diagonal, no coupling left after zeroing r_x
        sigma_x_[idx(i)] = kFixedDiagonal;
        r_x_[idx(i)] = 0.0;
        continue;
      }
      double sigma = 0.0;
      if (finite(xl_[idx(i)])) sigma += zl_[idx(i)] / (x_[idx(i)] - xl_[idx(i)]);
      if (finite(xu_[idx(i)])) sigma += zu_[idx(i)] / (xu_[idx(i)] - x_[idx(i)]);
      sigma_x_[idx(i)] = sigma;
      r_x_[idx(i)] = objective ? grad_[idx(i)] + jtl_[idx(i)] + bound_gradient(x_[idx(i)], xl_[idx(i)], xu_[idx(i)]) : 0.0;
    }
    for (int r = 0; r < m_; ++r) {
      if (!inequality_[idx(r)]) continue;
      double sigma = 0.0;
      if (finite(gl_[idx(r)])) sigma += vl_[idx(r)] / (s_[idx(r)] - gl_[idx(r)]);
      if (finite(gu_[idx(r)])) sigma += vu_[idx(r)] / (gu_[idx(r)] - s_[idx(r)]);
      sigma_s_[idx(r)] = sigma;
      r_s_[idx(r)] = objective ? -lambda_[idx(r)] + bound_gradient(s_[idx(r)], gl_[idx(r)], gu_[idx(r)]) : 0.0;
    }
    // Restoration: a minimum-norm step in the metric Σ + ζ (ζ keeps free variables bounded).
    const double zeta = objective ? 0.0 : std::max(1e-8, std::sqrt(mu_));
    // The unperturbed system of the uniform grid is singular at every iteration: the first
    // interval's position rows meet only later columns and the shared ΔT (ordered last), and
    // nothing regularises the nodes they couple. After kSingularIterations such iterations in
    // a row, the systems of the rest of the solve start perturbed, at δ_c and a third of the
    // last δ_w, as Ipopt's perturbation handler does once it has judged the system
    // degenerate: the same steps, one factorisation fewer per iteration.
    const double delta_c_singular = 1e-8 * std::pow(std::max(mu_, 1e-20), 0.25);
    const bool start_perturbed = objective && singular_iterations_ >= kSingularIterations && delta_w_last_ > 0.0;
    double delta_w = start_perturbed ? std::max(1e-20, delta_w_last_ / 3.0) : 0.0;
    double delta_c = start_perturbed ? delta_c_singular : 0.0;
    for (int attempt = 0; attempt < 60; ++attempt) {
      for (int i = 0; i < n_; ++i) primal_diag_[idx(i)] = sigma_x_[idx(i)] + delta_w + zeta;
      for (int r = 0; r < m_; ++r)
        dual_diag_[idx(r)] = -(delta_c + (inequality_[idx(r)] ? 1.0 / std::max(sigma_s_[idx(r)] + delta_w + zeta, 1e-14) : 0.0));
      kkt_.matrix().assemble(hessian, jac_.data(), primal_diag_.data(), dual_diag_.data());
      int negative = 0;
      const bool factored = kkt_.factorize(negative);
      if (attempt == 0 && objective && !start_perturbed) singular_iterations_ = factored ? 0 : singular_iterations_ + 1;
      // The inertia decides when the backend reports it, with one exception: one negative
      // eigenvalue too many, sitting in the last pivot, the uniform grid's shared ΔT. That
      // pivot is a Schur complement summing every interval's terms, and on long grids
      // rounding flips its sign; the inertia-free curvature test (as on the LU backends)
      // decides then. Regularising the whole Hessian for it cost the 5000-node grid its
      // fast local convergence (1440 iterations instead of 56).
      const bool inertia_known = negative >= 0 && !(negative == m_ + 1 && kkt_.dense_pivot_negative());
      bool good = factored && (!inertia_known || negative == m_);
      if (good) {
        solve_reduced(delta_w + zeta, objective);
        if (!inertia_known) good = curvature_ok();
      }
      if (good) {
        if (objective) delta_w_last_ = delta_w;
        primal_shift_ = delta_w + zeta;
        return true;
      }
      if (!factored && delta_c == 0.0) delta_c = delta_c_singular;
      if (delta_w == 0.0) delta_w = delta_w_last_ == 0.0 ? 1e-4 : std::max(1e-20, delta_w_last_ / 3.0);
      else delta_w *= delta_w_last_ == 0.0 ? 100.0 : 8.0;
      if (delta_w > 1e40) return false;
    }
    return false;
  }

  /// The step from the current factorisation. `constraint_residual`: the constraint part of
  /// the right-hand side instead of c(x) (the line search's second-order correction).
  void solve_reduced(double primal_shift, bool objective, const double* constraint_residual = nullptr) {
    for (int i = 0; i < n_; ++i) rhs_[idx(i)] = -r_x_[idx(i)];
    for (int r = 0; r < m_; ++r) {
      const double c = constraint_residual != nullptr ? constraint_residual[r] : residual(r, g_.data(), s_.data());
      rhs_[idx(n_ + r)] = -(inequality_[idx(r)] ? c + r_s_[idx(r)] / std::max(sigma_s_[idx(r)] + primal_shift, 1e-14) : c);
    }
    kkt_.solve(rhs_.data(), step_.data());
    for (int i = 0; i < n_; ++i) dx_[idx(i)] = step_[idx(i)];
    for (int r = 0; r < m_; ++r) {
      dlambda_[idx(r)] = step_[idx(n_ + r)];
      ds_[idx(r)] = inequality_[idx(r)]
                        ? (dlambda_[idx(r)] - r_s_[idx(r)]) / std::max(sigma_s_[idx(r)] + primal_shift, 1e-14) : 0.0;
    }
    const double mu = objective ? mu_ : 0.0;
    for (int i = 0; i < n_; ++i) {
      dzl_[idx(i)] = has_lower(i) ? (mu - zl_[idx(i)] * dx_[idx(i)]) / (x_[idx(i)] - xl_[idx(i)]) - zl_[idx(i)] : 0.0;
      dzu_[idx(i)] = has_upper(i) ? (mu + zu_[idx(i)] * dx_[idx(i)]) / (xu_[idx(i)] - x_[idx(i)]) - zu_[idx(i)] : 0.0;
    }
    for (int r = 0; r < m_; ++r) {
      const bool ineq = inequality_[idx(r)];
      dvl_[idx(r)] = ineq && finite(gl_[idx(r)]) ? (mu - vl_[idx(r)] * ds_[idx(r)]) / (s_[idx(r)] - gl_[idx(r)]) - vl_[idx(r)] : 0.0;
      dvu_[idx(r)] = ineq && finite(gu_[idx(r)]) ? (mu + vu_[idx(r)] * ds_[idx(r)]) / (gu_[idx(r)] - s_[idx(r)]) - vu_[idx(r)] : 0.0;
    }
  }

  /// dxᵀ(W + Σ + δ)dx from the solved system (no matrix product needed):
  /// K_xx dx = rhs_x - Jᵀdλ and J dx = rhs_c + D dλ.
  bool curvature_ok() const {
    double curvature = 0.0, norm = 0.0;
    for (int i = 0; i < n_; ++i) {
      curvature += dx_[idx(i)] * rhs_[idx(i)];
      norm += dx_[idx(i)] * dx_[idx(i)];
    }
    for (int r = 0; r < m_; ++r) curvature -= dlambda_[idx(r)] * (rhs_[idx(n_ + r)] - dual_diag_[idx(r)] * dlambda_[idx(r)]);
    return std::isfinite(curvature) && curvature >= 1e-10 * norm;
  }

  double fraction_to_boundary_primal(double tau) const {
    double alpha = 1.0;
    for (int i = 0; i < n_; ++i) {
      const double d = dx_[idx(i)];
      if (fixed_[idx(i)]) continue;
      if (d < 0.0 && finite(xl_[idx(i)])) alpha = std::min(alpha, -tau * (x_[idx(i)] - xl_[idx(i)]) / d);
      if (d > 0.0 && finite(xu_[idx(i)])) alpha = std::min(alpha, tau * (xu_[idx(i)] - x_[idx(i)]) / d);
    }
    for (int r = 0; r < m_; ++r) {
      if (!inequality_[idx(r)]) continue;
      const double d = ds_[idx(r)];
      if (d < 0.0 && finite(gl_[idx(r)])) alpha = std::min(alpha, -tau * (s_[idx(r)] - gl_[idx(r)]) / d);
      if (d > 0.0 && finite(gu_[idx(r)])) alpha = std::min(alpha, tau * (gu_[idx(r)] - s_[idx(r)]) / d);
    }
    return alpha;
  }
  double fraction_to_boundary_dual(double tau) const {
    double alpha = 1.0;
    auto limit = [&](double v, double d) {
      if (d < 0.0 && v > 0.0) alpha = std::min(alpha, -tau * v / d);
    };
    for (int i = 0; i < n_; ++i) {
      limit(zl_[idx(i)], dzl_[idx(i)]);
      limit(zu_[idx(i)], dzu_[idx(i)]);
    }
    for (int r = 0; r < m_; ++r) {
      limit(vl_[idx(r)], dvl_[idx(r)]);
      limit(vu_[idx(r)], dvu_[idx(r)]);
    }
    return alpha;
  }

  bool filter_acceptable(double theta, double phi) const {
    for (int k = 0; k < filter_size_; ++k)
      if (theta >= filter_[idx(k)][0] && phi >= filter_[idx(k)][1]) return false;
    return true;
  }
  void filter_add(double theta, double phi) {
    // Drop entries the new one dominates, then append (the oldest go first when full).
    int kept = 0;
    for (int k = 0; k < filter_size_; ++k)
      if (!(filter_[idx(k)][0] >= theta && filter_[idx(k)][1] >= phi)) filter_[idx(kept++)] = filter_[idx(k)];
    filter_size_ = kept;
    if (filter_size_ == kFilterCapacity) {
      std::rotate(filter_.begin(), filter_.begin() + 1, filter_.end());
      --filter_size_;
    }
    filter_[idx(filter_size_++)] = {theta, phi};
  }

  void take_step(double alpha, double alpha_dual) {
    alpha_last_ = alpha;
    for (int i = 0; i < n_; ++i) {
      x_[idx(i)] = x_trial_[idx(i)];
      zl_[idx(i)] += alpha_dual * dzl_[idx(i)];
      zu_[idx(i)] += alpha_dual * dzu_[idx(i)];
    }
    for (int r = 0; r < m_; ++r) {
      s_[idx(r)] = s_trial_[idx(r)];
      lambda_[idx(r)] += alpha * dlambda_[idx(r)];
      vl_[idx(r)] += alpha_dual * dvl_[idx(r)];
      vu_[idx(r)] += alpha_dual * dvu_[idx(r)];
    }
    // Keep each bound multiplier within a factor 1e10 of its primal-dual value mu / slack.
    constexpr double kappa = 1e10;
    auto clamp = [&](double& z, double slack) {
      const double target = mu_ / std::max(slack, kTiny);
      z = std::clamp(z, target / kappa, target * kappa);
    };
    for (int i = 0; i < n_; ++i) {
      if (has_lower(i)) clamp(zl_[idx(i)], x_[idx(i)] - xl_[idx(i)]);
      if (has_upper(i)) clamp(zu_[idx(i)], xu_[idx(i)] - x_[idx(i)]);
    }
    for (int r = 0; r < m_; ++r) {
      if (!inequality_[idx(r)]) continue;
      if (finite(gl_[idx(r)])) clamp(vl_[idx(r)], s_[idx(r)] - gl_[idx(r)]);
      if (finite(gu_[idx(r)])) clamp(vu_[idx(r)], gu_[idx(r)] - s_[idx(r)]);
    }
  }

  void make_trial(double alpha) {
    for (int i = 0; i < n_; ++i) x_trial_[idx(i)] = fixed_[idx(i)] ? x_[idx(i)] : x_[idx(i)] + alpha * dx_[idx(i)];
    for (int r = 0; r < m_; ++r) s_trial_[idx(r)] = s_[idx(r)] + alpha * ds_[idx(r)];
  }

  /// Constraint values and objective at the trial point; false on NaN/Inf.
  bool evaluate_trial(Nlp& nlp, double& f) {
    nlp.set_point(x_trial_.data());
    f = scale_ * nlp.objective();
    return std::isfinite(f) && nlp.constraints(g_trial_.data());
  }

  /// True if a step was taken; false sends the method to restoration.
  bool line_search(Nlp& nlp) {
    constexpr double gamma_theta = 1e-5, gamma_phi = 1e-8, delta = 1.0, s_theta = 1.1, s_phi = 2.3, eta = 1e-4;
    const double tau = std::max(0.99, 1.0 - mu_);
    double alpha = fraction_to_boundary_primal(tau);
    const double alpha_dual = fraction_to_boundary_dual(tau);
    const double th = theta(g_.data(), s_.data());
    const double phi = barrier(f_, x_.data(), s_.data());
    double slope = 0.0;  // ∇φᵀd
    for (int i = 0; i < n_; ++i) slope += (grad_[idx(i)] + bound_gradient(x_[idx(i)], xl_[idx(i)], xu_[idx(i)])) * dx_[idx(i)];
    for (int r = 0; r < m_; ++r)
      if (inequality_[idx(r)]) slope += bound_gradient(s_[idx(r)], gl_[idx(r)], gu_[idx(r)]) * ds_[idx(r)];
    double alpha_min = gamma_theta;
    if (slope < 0.0)
      alpha_min = std::min({gamma_theta, gamma_phi * th / -slope, th <= theta_min_ ? delta * std::pow(th, s_theta) / std::pow(-slope, s_phi) : 1.0});
    alpha_min *= 0.05;
    line_search_timed_out_ = false;
    // Filter acceptance of a trial point with (θ, φ), measured against the current iterate
    // with the first trial's step `a` in the switching condition and the Armijo rule.
    // `f_type`: accepted on the objective alone (the filter is then not augmented).
    auto accepts = [&](double a, double th_t, double phi_t, bool& f_type) {
      f_type = false;
      if (!std::isfinite(phi_t) || th_t > theta_max_ || !filter_acceptable(th_t, phi_t)) return false;
      const bool switching = slope < 0.0 && a * std::pow(-slope, s_phi) > delta * std::pow(th, s_theta);
      if (switching && th <= theta_min_) {
        f_type = true;
        return phi_t <= phi + eta * a * slope;
      }
      return th_t <= (1.0 - gamma_theta) * th || phi_t <= phi - gamma_phi * th;
    };
    auto accept = [&](double a, double a_dual, bool f_type) {
      if (!f_type) filter_add((1.0 - gamma_theta) * th, phi - gamma_phi * th);
      take_step(a, a_dual);
    };
    for (bool first = true; alpha >= alpha_min; alpha *= 0.5, first = false) {
      // A long backtracking (20 halvings, each integrating every interval) can outlast a
      // real-time budget on its own: the deadline is checked between trial points too.
      if (!first && std::chrono::steady_clock::now() >= deadline_) {
        line_search_timed_out_ = true;
        return false;
      }
      make_trial(alpha);
      double f_trial = 0.0;
      if (!evaluate_trial(nlp, f_trial)) continue;  // NaN/Inf at the trial point: a shorter step
      const double th_t = theta(g_trial_.data(), s_trial_.data());
      const double phi_t = barrier(f_trial, x_trial_.data(), s_trial_.data());
      bool f_type = false;
      if (accepts(alpha, th_t, phi_t, f_type)) {
        accept(alpha, alpha_dual, f_type);
        return true;
      }
      if (first && th_t >= th && th <= theta_min_) {
        // Ipopt's second-order correction: the full step was rejected because the
        // constraints' curvature raised θ (the Maratos effect). Re-solving with the trial
        // point's constraint values folded into the right-hand side (same factorisation)
        // bends the step back onto the constraints; without it the search halves the step
        // instead, and near a flat optimum it alternates long and short steps for dozens of
        // iterations.
        const int outcome = second_order_correction(nlp, alpha, th, tau, accepts, accept);
        if (outcome > 0) return true;
        if (outcome < 0) {
          line_search_timed_out_ = true;
          return false;
        }
      }
    }
    return false;
  }

  /// Up to kMaxSecondOrderCorrections corrected steps after the rejected first trial of step
  /// `alpha0` (Wächter & Biegler 2006, A-5.5 to ): c_soc = alpha0·c(x) + c(x_trial),
  /// then c_soc <- α_soc·c_soc + c(x_soc) while θ keeps falling by kSecondOrderDecrease.
  /// 1: a corrected point was accepted (the step is taken); 0: none was (the search direction
  /// is as before, so backtracking goes on); -1: the deadline passed.
  template <class Accepts, class Accept>
  int second_order_correction(Nlp& nlp, double alpha0, double th, double tau, Accepts& accepts, Accept& accept) {
    swap_direction();  // keep the search direction for the backtracking that follows a failure
    for (int r = 0; r < m_; ++r)
      c_soc_[idx(r)] = alpha0 * residual(r, g_.data(), s_.data()) + residual(r, g_trial_.data(), s_trial_.data());
    double theta_old = th;
    int outcome = 0;
    for (int p = 0; p < kMaxSecondOrderCorrections; ++p) {
      if (std::chrono::steady_clock::now() >= deadline_) {
        outcome = -1;
        break;
      }
      solve_reduced(primal_shift_, /*objective=*/true, c_soc_.data());
      const double alpha_soc = fraction_to_boundary_primal(tau);
      make_trial(alpha_soc);
      double f_soc = 0.0;
      if (!evaluate_trial(nlp, f_soc)) break;
      const double th_soc = theta(g_trial_.data(), s_trial_.data());
      if (options_->native.print_level > 1) std::fprintf(stderr, "native soc %d: theta %.3e -> %.3e, alpha %.2e, |dx| %.2e\n", p, th, th_soc, alpha_soc, norm_inf(dx_));
      bool f_type = false;
      if (accepts(alpha0, th_soc, barrier(f_soc, x_trial_.data(), s_trial_.data()), f_type)) {
        accept(alpha_soc, fraction_to_boundary_dual(tau), f_type);
        ++second_order_corrections_;
        return 1;
      }
      if (th_soc > kSecondOrderDecrease * theta_old) break;
      theta_old = th_soc;
      for (int r = 0; r < m_; ++r)
        c_soc_[idx(r)] = alpha_soc * c_soc_[idx(r)] + residual(r, g_trial_.data(), s_trial_.data());
    }
    swap_direction();
    return outcome;
  }

  /// Exchanges the step buffers with their kept copies (buffer swaps: no copy, no allocation).
  /// solve_reduced() writes every entry of the step, so what the swap leaves there is never read.
  void swap_direction() {
    dx_.swap(kept_dx_);
    dzl_.swap(kept_dzl_);
    dzu_.swap(kept_dzu_);
    ds_.swap(kept_ds_);
    dlambda_.swap(kept_dlambda_);
    dvl_.swap(kept_dvl_);
    dvu_.swap(kept_dvu_);
  }

  /// The restoration phase: Gauss–Newton steps, then the elastic problem if they fail. A
  /// primal-dual warm start (the controller's steps) stops after the first: a warm start
  /// that cannot be restored cheaply sits in the basin of a plan that no longer fits, and a
  /// cold start (the controller retries one within the step) is the faster way out. A
  /// nested solve (restoring a restoration) reports infeasibility.
  IpmOutcome restore_or_fail(Nlp& nlp) {
    if constexpr (kNested) {
      (void)nlp;
      return IpmOutcome::Infeasible;
    } else {
      const double theta_entry = theta(g_.data(), s_.data());
      filter_add(theta_entry, barrier(f_, x_.data(), s_.data()));
      const IpmOutcome quick = restore_gauss_newton(nlp, theta_entry);
      if (!elastic_allowed_ || (quick != IpmOutcome::Infeasible && quick != IpmOutcome::NumericalFailure)) return quick;
      return restore_elastic(nlp, theta_entry);
    }
  }

  /// Feasibility restoration, first try: Gauss–Newton steps on the constraints until the
  /// filter accepts the point (cheap: one factorisation per step, no multipliers). Converged:
  /// back to normal iterations; Infeasible: these steps cannot reduce θ.
  IpmOutcome restore_gauss_newton(Nlp& nlp, double theta_entry) {
    for (int k = 0; k < 100; ++k) {
      if (iterations_ >= options_->max_iterations) return IpmOutcome::MaxIterations;
      if (std::chrono::steady_clock::now() >= deadline_) return IpmOutcome::TimeLimit;
      ++iterations_;
      if (!newton_step(zero_hess_.data(), /*objective=*/false)) return IpmOutcome::NumericalFailure;
      const double tau = std::max(0.99, 1.0 - mu_);
      double alpha = fraction_to_boundary_primal(tau);
      const double th = theta(g_.data(), s_.data());
      bool moved = false;
      for (bool first = true; alpha > 1e-10; alpha *= 0.5, first = false) {
        // As in line_search: up to 33 halvings; an exhausted budget is not infeasibility.
        if (!first && std::chrono::steady_clock::now() >= deadline_) return IpmOutcome::TimeLimit;
        make_trial(alpha);
        double f_trial = 0.0;
        if (!evaluate_trial(nlp, f_trial)) continue;
        const double th_t = theta(g_trial_.data(), s_trial_.data());
        if (th_t <= (1.0 - 1e-4) * th) {
          // Primal step only; the multipliers are re-estimated below.
          for (int i = 0; i < n_; ++i) x_[idx(i)] = x_trial_[idx(i)];
          for (int r = 0; r < m_; ++r) s_[idx(r)] = s_trial_[idx(r)];
          f_ = f_trial;
          for (int r = 0; r < m_; ++r) g_[idx(r)] = g_trial_[idx(r)];
          moved = true;
          break;
        }
      }
      if (!moved) return theta(g_.data(), s_.data()) > options_->constraint_tolerance ? IpmOutcome::Infeasible
                                                                                      : IpmOutcome::NumericalFailure;
      const double th_now = theta(g_.data(), s_.data());
      if (th_now <= 0.9 * theta_entry && filter_acceptable(th_now, barrier(f_, x_.data(), s_.data()))) {
        if (!evaluate(nlp, x_.data(), true)) return IpmOutcome::EvaluationError;
        reset_bound_multipliers();
        if (!least_squares_multipliers()) std::fill(lambda_.begin(), lambda_.end(), 0.0);
        update_jtl();
        return IpmOutcome::Converged;
      }
      if (!evaluate(nlp, x_.data(), true)) return IpmOutcome::EvaluationError;
    }
    return IpmOutcome::Infeasible;
  }

  /// Feasibility restoration, second try: the elastic problem of restoration_nlp.hpp,
  /// solved by a nested interior point (barrier parameter max(mu, max violation), as Ipopt)
  /// until the point reduces θ to 0.9 θ_entry and the filter accepts it. Infeasible: the
  /// elastic problem converged to a point that does not (a local minimiser of infeasibility).
  IpmOutcome restore_elastic(Nlp& nlp, double theta_entry) {
    if (!elastic_.built) {  // allocates, once per NLP structure (see setup)
      elastic_.built = true;
      elastic_.nlp.setup(nlp);
      elastic_.start.assign(idx(elastic_.nlp.variables()), 0.0);
      elastic_.ready = elastic_.ipm.setup(elastic_.nlp, elastic_.backend);
      nlp.set_defer_hessians(true);
    }
    if (!elastic_.ready) return IpmOutcome::Infeasible;
    const double mu_r = std::max(mu_, max_violation());
    elastic_.nlp.begin(x_.data(), g_.data(), mu_r, mu_, kElasticPenalty, elastic_.start.data());
    elastic_.theta_target = 0.9 * theta_entry;
    elastic_.nlp.set_acceptance(&InteriorPoint::accepts_restored, this);
    elastic_.options = *options_;
    elastic_.options.max_iterations = std::max(0, options_->max_iterations - iterations_);
    elastic_.accepted = false;
    IpmStart start;
    start.x = elastic_.start.data();
    start.mu = mu_r;
    start.bound_push = 1e-8;
    start.centred_bound_multipliers = true;
    if (options_->native.print_level > 0) std::fprintf(stderr, "native it %3d  elastic restoration (theta %.3e, mu %.1e)\n", iterations_, theta_entry, mu_r);
    const IpmOutcome inner = elastic_.ipm.solve(elastic_.nlp, start, elastic_.options, 1.0, deadline_);
    iterations_ += elastic_.ipm.iterations();
    const bool interrupted = inner == IpmOutcome::TimeLimit || inner == IpmOutcome::MaxIterations;
    if (!elastic_.accepted && !interrupted) return inner == IpmOutcome::EvaluationError ? inner : IpmOutcome::Infeasible;
    // Back to the NLP at the accepted point, with slacks inside their bounds, centred bound
    // multipliers and least-squares λ (the old ones belong to the blocked iterate). An
    // interrupted restoration hands over its point too: a solve continued from the returned
    // iterate (the controller's next step) goes on from there, not from the blocked point.
    const std::vector<double>& x = elastic_.ipm.x();
    for (int i = 0; i < n_; ++i) x_[idx(i)] = x[idx(i)];
    if (!evaluate(nlp, x_.data(), true)) return IpmOutcome::EvaluationError;
    for (int r = 0; r < m_; ++r)
      s_[idx(r)] = inequality_[idx(r)] ? push_inside(g_[idx(r)], gl_[idx(r)], gu_[idx(r)], kRestoredSlackPush) : 0.0;
    centre_multipliers();
    update_jtl();
    alpha_last_ = 1.0;
    return interrupted ? inner : IpmOutcome::Converged;
  }

  /// The nested solve's stopping test: θ at most the target and acceptable to this filter
  /// (slacks pushed inside their bounds as they will be on return).
  static bool accepts_restored(void* context, const double* x, const double* g, double f) {
    auto& self = *static_cast<InteriorPoint*>(context);
    for (int r = 0; r < self.m_; ++r)
      self.s_trial_[idx(r)] = self.inequality_[idx(r)]
                                  ? push_inside(g[r], self.gl_[idx(r)], self.gu_[idx(r)], kRestoredSlackPush) : 0.0;
    const double th = self.theta(g, self.s_trial_.data());
    if (!(th <= self.elastic_.theta_target)) return false;
    const double phi = self.barrier(self.scale_ * f, x, self.s_trial_.data());
    self.elastic_.accepted = std::isfinite(phi) && self.filter_acceptable(th, phi);
    return self.elastic_.accepted;
  }

  /// Keeps the primal-dual iterate, the barrier parameter and the filter (preallocated),
  /// and puts them back.
  void save_iterate() {
    for_each_saved([](auto& live, auto& saved) { saved = live; });
  }
  void restore_iterate() {
    for_each_saved([](auto& live, auto& saved) { live = saved; });
  }
  template <class Copy>
  void for_each_saved(Copy copy) {
    copy(x_, saved_x_), copy(s_, saved_s_), copy(lambda_, saved_lambda_);
    copy(zl_, saved_zl_), copy(zu_, saved_zu_), copy(vl_, saved_vl_), copy(vu_, saved_vu_);
    copy(mu_, saved_mu_), copy(filter_, saved_filter_), copy(filter_size_, saved_filter_size_);
  }

  /// A larger barrier parameter with primal-dual centred bound multipliers (z = mu / slack),
  /// least-squares λ and an empty filter.
  void recenter(double mu) {
    mu_ = mu;
    filter_size_ = 0;
    centre_multipliers();
  }

  /// Primal-dual centred bound and slack multipliers (z = mu / slack) at the current mu, and
  /// least-squares λ.
  void centre_multipliers() {
    for (int i = 0; i < n_; ++i) {
      if (has_lower(i)) zl_[idx(i)] = mu_ / (x_[idx(i)] - xl_[idx(i)]);
      if (has_upper(i)) zu_[idx(i)] = mu_ / (xu_[idx(i)] - x_[idx(i)]);
    }
    if (!least_squares_multipliers()) std::fill(lambda_.begin(), lambda_.end(), 0.0);
    for (int r = 0; r < m_; ++r) {
      if (!inequality_[idx(r)]) continue;
      if (finite(gl_[idx(r)])) vl_[idx(r)] = mu_ / (s_[idx(r)] - gl_[idx(r)]);
      if (finite(gu_[idx(r)])) vu_[idx(r)] = mu_ / (gu_[idx(r)] - s_[idx(r)]);
    }
  }

  void reset_bound_multipliers() {
    for (int i = 0; i < n_; ++i) {
      if (has_lower(i)) zl_[idx(i)] = std::max(zl_[idx(i)], mu_ / (x_[idx(i)] - xl_[idx(i)]));
      if (has_upper(i)) zu_[idx(i)] = std::max(zu_[idx(i)], mu_ / (xu_[idx(i)] - x_[idx(i)]));
    }
  }

  int n_ = 0, m_ = 0;
  KktSolver kkt_;
  const SolverOptions* options_ = nullptr;
  double alpha_last_ = 0.0;  ///< primal step of the last accepted line-search point (for the log)
  double scale_ = 1.0, mu_ = 0.1, f_ = 0.0, delta_w_last_ = 0.0, theta_max_ = 0.0, theta_min_ = 0.0;
  double primal_shift_ = 0.0;          ///< δ_w + ζ of the last factorisation (for the corrected solve)
  int second_order_corrections_ = 0;   ///< accepted corrected steps in this solve
  int iterations_ = 0;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  bool line_search_timed_out_ = false;  ///< the last line search stopped at the deadline
  bool elastic_allowed_ = true;         ///< not in a primal-dual warm start (see restore_or_fail)
  int singular_iterations_ = 0;  ///< consecutive iterations whose unperturbed system was singular
  int max_mu_updates_ = 1;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<char> inequality_, fixed_;
  std::vector<double> xl_, xu_, gl_, gu_;
  std::vector<double> x_, s_, lambda_, zl_, zu_, vl_, vu_;
  std::vector<double> grad_, g_, jac_, hess_, zero_hess_, jtl_;
  std::vector<double> sigma_x_, sigma_s_, primal_diag_, dual_diag_, r_x_, r_s_, rhs_, step_;
  std::vector<double> dx_, ds_, dlambda_, dzl_, dzu_, dvl_, dvu_;
  std::vector<double> x_trial_, s_trial_, g_trial_;
  std::array<std::array<double, 2>, kFilterCapacity> filter_{}, saved_filter_{};
  int filter_size_ = 0, saved_filter_size_ = 0;
  std::vector<double> saved_x_, saved_s_, saved_lambda_, saved_zl_, saved_zu_, saved_vl_, saved_vu_;
  std::vector<double> c_soc_;  ///< the second-order correction's constraint residual
  std::vector<double> kept_dx_, kept_dzl_, kept_dzu_, kept_ds_, kept_dlambda_, kept_dvl_, kept_dvu_;  ///< the direction during it
  double saved_mu_ = 0.0;

  /// The elastic restoration: its problem, its solver and their buffers (set up at first use).
  struct Elastic {
    RestorationNlp<Nlp> nlp;
    InteriorPoint<RestorationNlp<Nlp>, true> ipm;
    std::vector<double> start;
    SolverOptions options;
    double theta_target = 0.0;
    KktBackend backend = KktBackend::EigenLdlt;
    bool built = false, ready = false, accepted = false;
  };
  struct NoElastic {};
  std::conditional_t<kNested, NoElastic, Elastic> elastic_;
};

}  // namespace mintime
