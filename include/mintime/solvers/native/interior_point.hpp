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
//   min f(x)  s.t.  g_L <= g(x) <= g_U,  x_L <= x <= x_U,
// with slacks for the inequality rows and every bound in a logarithmic barrier. The parts,
// each in its header under solvers/native/:
//   barrier_problem.hpp       the slack formulation, θ and the barrier function φ_μ
//   iterate.hpp               the iterate (x, s, λ, z_L, z_U, v_L, v_U), its direction, bound blocks
//   initialization.hpp        starting point, least-squares λ, slack multipliers
//   convergence_check.hpp     the optimality error E_μ and the termination tests
//   barrier_update.hpp        the monotone μ update
//   search_direction.hpp      the Newton step on the reduced KKT system
//   inertia_correction.hpp    δ_w, δ_c and the degenerate-system logic
//   fraction_to_boundary.hpp  the longest steps inside the bounds
//   line_search.hpp           the backtracking filter line search with second-order corrections
//   watchdog.hpp              full steps taken unchecked after a run of shortened ones
//   filter.hpp                the filter
//   filter_acceptor.hpp       the acceptance test of a trial point, Ipopt's filter reset
//   restoration_phase.hpp     Gauss–Newton, then elastic feasibility restoration
//   algorithm_parameters.hpp  every constant, by its W&B / Ipopt name
//   iteration_summary.hpp     the per-iteration report (callback or stderr)
// This file keeps the main loop and what happens between its parts: after a failed line
// search, first re-centring (μ raised, z = μ / slack, least-squares λ; max_recentrings per
// solve), which rescues warm starts stuck at bounds whose active set changed; then
// restoration. Crawling (tiny_steps_before_restoration accepted steps shorter than tiny_step
// far from feasibility) also goes to restoration; if it fails, the saved iterate is put back
// and the crawl goes on. No iteration is started that would probably end past the deadline.
// Everything is allocated in setup(); solve() allocates nothing (the KKT backend permitting,
// see linear/kkt_solver.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <vector>

#include "../solver_options.hpp"
#include "algorithm_parameters.hpp"
#include "barrier_update.hpp"
#include "convergence_check.hpp"
#include "fraction_to_boundary.hpp"
#include "initialization.hpp"
#include "interior_point_types.hpp"
#include "ipm_data.hpp"
#include "iteration_summary.hpp"
#include "line_search.hpp"
#include "restoration_phase.hpp"
#include "search_direction.hpp"

namespace mintime {

/// `kNested`: this instance solves the elastic restoration problem of another one (no
/// restoration of its own; it stops as soon as the outer method accepts its point).
template <class Nlp, bool kNested = false>
class InteriorPoint {
  using P = ipm::AlgorithmParameters;
  using Clock = std::chrono::steady_clock;

 public:
  /// Sizes every buffer and analyses the KKT pattern. False if the backend refuses it.
  bool setup(Nlp& nlp, KktBackend backend) {
    nlp.set_defer_hessians(true);
    const int n = nlp.variables(), m = nlp.constraints();
    if (!direction_.setup(n, m, nlp.hessian_pattern(), nlp.jacobian_pattern(), backend)) return false;
    data_.setup(n, m, nlp.jacobian_pattern(), nlp.hessian_pattern().nonzeros());
    line_search_.setup(n, m);
    saved_.iterate.resize(n, m);
    shifted_residual_.assign(static_cast<std::size_t>(m), 0.0);
    prepared_ = false;
    if constexpr (!kNested) restoration_.setup(backend);
    return true;
  }

  /// The solver options' part that this method reads is copied here, and nowhere else.
  static IpmSettings settings_of(const SolverOptions& options) {
    IpmSettings settings;
    settings.tolerance = options.tolerance;
    settings.constraint_tolerance = options.constraint_tolerance;
    settings.acceptable_tolerance = options.acceptable_tolerance;
    settings.acceptable_iterations = options.acceptable_iterations;
    settings.max_iterations = options.max_iterations;
    settings.print_level = options.native.print_level;
    return settings;
  }

  IpmOutcome solve(Nlp& nlp, const IpmStart& start, const SolverOptions& options, double objective_scale,
                   Clock::time_point deadline) {
    return solve(nlp, start, settings_of(options), objective_scale, deadline);
  }

  IpmOutcome solve(Nlp& nlp, const IpmStart& start, const IpmSettings& settings, double objective_scale,
                   Clock::time_point deadline) {
    begin(nlp, start, settings, objective_scale, deadline);
    if (!ipm::initialize(nlp, data_, direction_.workspace(), start)) return IpmOutcome::EvaluationError;
    set_filter_bounds();
    clock_.begin();
    for (;;) {
      const double error = ipm::optimality_error(data_, 0.0).value();
      IpmOutcome outcome = IpmOutcome::Converged;
      if (convergence_.done(error, data_.max_violation(), data_.iterations, settings_, outcome))
        return outcome;
      if (clock_.next_would_overrun(data_.iterations, data_.deadline)) return IpmOutcome::TimeLimit;
      if (mu_update_.update(data_.mu, settings_.tolerance, [this](double mu) { return barrier_error(mu); }))
        data_.filter.reset();
      ++data_.iterations;
      summary_ = IterationSummary{};
      summary_.iteration = data_.iterations;
      // The Hessian only now: the convergence test above needed first derivatives only.
      if (!nlp.hessian(data_.scale, data_.it.lambda.data(), data_.hess.data()))
        return IpmOutcome::EvaluationError;
      if (!direction_.compute(data_, data_.hess.data(), /*objective=*/true))
        return IpmOutcome::NumericalFailure;
      summarise_direction();
      const int corrections = data_.second_order_corrections, watched = data_.watched_steps;
      const ipm::LineSearchResult searched = line_search_.search(nlp, data_, direction_);
      if (data_.second_order_corrections > corrections)
        summary_.event = IterationEvent::SecondOrderCorrection;
      const bool watched_step = data_.watched_steps > watched;
      if (watched_step) summary_.event = IterationEvent::WatchdogStep;
      const Flow flow = searched == ipm::LineSearchResult::StepTaken
                            ? after_step(nlp, error, watched_step, outcome)
                            : after_failed_search(nlp, searched, outcome);
      if (flow == Flow::Stop) return outcome;
      if (flow == Flow::Proceed && diverging()) return IpmOutcome::NumericalFailure;
      report();
    }
  }

  /// Real-time iteration, first half (the preparation): solve() capped at
  /// settings.max_iterations (0: the start is only evaluated), then the Newton system at the
  /// point reached, assembled and factorised, so that feedback() is one back-substitution.
  /// Converged, Acceptable and MaxIterations leave a prepared system; any other outcome none.
  IpmOutcome prepare(Nlp& nlp, const IpmStart& start, const IpmSettings& settings, double objective_scale,
                     Clock::time_point deadline) {
    prepared_ = false;
    IpmOutcome outcome = IpmOutcome::MaxIterations;
    if (settings.max_iterations > 0) {
      outcome = solve(nlp, start, settings, objective_scale, deadline);
      if (outcome != IpmOutcome::Converged && outcome != IpmOutcome::Acceptable &&
          outcome != IpmOutcome::MaxIterations)
        return outcome;
    } else {
      begin(nlp, start, settings, objective_scale, deadline);
      if (!ipm::initialize(nlp, data_, direction_.workspace(), start)) return IpmOutcome::EvaluationError;
      set_filter_bounds();
    }
    // The iterate's derivatives are at hand (solve() evaluates every accepted point); the
    // NLP's point may be a rejected trial point, so it is set again.
    nlp.set_point(data_.it.x.data());
    if (!nlp.hessian(data_.scale, data_.it.lambda.data(), data_.hess.data()))
      return IpmOutcome::EvaluationError;
    if (!direction_.compute(data_, data_.hess.data(), /*objective=*/true))
      return IpmOutcome::NumericalFailure;
    prepared_ = true;
    return outcome;
  }

  /// True between a successful prepare() and the feedback() that uses it.
  bool prepared() const { return prepared_; }

  /// Real-time iteration, second half (the feedback): the prepared Newton step with the
  /// constraint values moved by `constraint_shift` (g + shift: what a measured start changes,
  /// to first order), cut to the fraction to the boundary and taken without a line search,
  /// as a real-time iteration does. Returns the primal step length α (0 if none prepared).
  double feedback(const double* constraint_shift) {
    if (!prepared_) return 0.0;
    prepared_ = false;
    for (int r = 0; r < data_.m(); ++r)
      shifted_residual_[ipm::idx(r)] =
          data_.problem.residual(r, data_.g.data(), data_.it.s.data()) + constraint_shift[r];
    direction_.resolve(data_, shifted_residual_.data());
    const double tau = ipm::fraction_to_boundary_tau(data_.mu);
    const double alpha = ipm::primal_step_max(data_.problem, data_.it, data_.d, tau);
    const double alpha_dual = ipm::dual_step_max(data_.it, data_.d, tau);
    data_.make_trial(alpha);
    ipm::take_step(data_, alpha, alpha_dual);
    return alpha;
  }

  /// Reports every iteration to `callback` (null: the default printer, if print_level > 0).
  void set_iteration_callback(IterationCallback callback, void* context) {
    callback_ = callback;
    callback_context_ = context;
    if constexpr (!kNested) restoration_.set_iteration_callback(callback, context);
  }

  const std::vector<double>& x() const { return data_.it.x; }
  /// Multipliers in the problem's objective units (the objective scale divided out).
  double lambda(int r) const { return data_.it.lambda[ipm::idx(r)] / data_.scale; }
  double z_lower(int i) const { return data_.it.z_L[ipm::idx(i)] / data_.scale; }
  double z_upper(int i) const { return data_.it.z_U[ipm::idx(i)] / data_.scale; }
  int iterations() const { return data_.iterations; }
  /// Steps of this solve taken through a second-order correction.
  int second_order_corrections() const { return data_.second_order_corrections; }
  /// Full steps of this solve that the watchdog took without the filter's verdict.
  int watched_steps() const { return data_.watched_steps; }
  double mu() const { return data_.mu; }

 private:
  enum class Flow { Proceed, Recentred, Stop };

  void begin(Nlp& nlp, const IpmStart& start, const IpmSettings& settings, double objective_scale,
             Clock::time_point deadline) {
    settings_ = settings;
    reporting_ = callback_ != nullptr || settings.print_level > 0;
    elastic_allowed_ = start.lambda == nullptr;
    data_.scale = objective_scale;
    data_.deadline = deadline;
    data_.iterations = 0;
    data_.second_order_corrections = 0;
    data_.watched_steps = 0;
    data_.filter.reset();
    data_.problem.read_bounds(nlp);
    direction_.begin_solve();
    line_search_.begin_solve();
    mu_update_.begin(/*primal_dual_warm_start=*/start.lambda != nullptr);
    convergence_.begin();
    recentrings_ = tiny_steps_ = 0;
    escape_crawl_ = true;
  }

  void set_filter_bounds() {
    const double theta0 = data_.theta();
    data_.theta_max = P::theta_max_fact * std::max(1.0, theta0);
    data_.theta_min = P::theta_min_fact * std::max(1.0, theta0);
  }

  double barrier_error(double mu) const { return ipm::optimality_error(data_, mu).value(); }

  /// After an accepted step: the new point's derivatives, and the escape from crawling.
  /// `watched`: a watchdog step taken unchecked, which is no sign of crawling (and a
  /// restoration from it would lose the watch's start).
  Flow after_step(Nlp& nlp, double error, bool watched, IpmOutcome& outcome) {
    // Newton's quadratic convergence: from an error e with the barrier at or below the
    // tolerance the next error is about max(e², mu), so below sqrt(tol) the next point
    // probably converges and needs first derivatives only. (The barrier's floor, tol/10, is
    // seldom reached: Fiacco–McCormick's last update lands between it and tol.) A wrong
    // guess costs time, never accuracy.
    const bool converging = data_.mu <= settings_.tolerance && error <= std::sqrt(settings_.tolerance);
    if (!data_.evaluate(nlp, /*hessian_expected=*/!converging))
      return stop(outcome, IpmOutcome::EvaluationError);
    if constexpr (kNested) {
      if (nlp.accepted_by_outer()) return stop(outcome, IpmOutcome::Converged);
    }
    if (!watched) tiny_steps_ = data_.alpha_last < P::tiny_step ? tiny_steps_ + 1 : 0;
    if (kNested || !escape_crawl_ || tiny_steps_ < P::tiny_steps_before_restoration ||
        !(data_.theta() > settings_.constraint_tolerance))
      return Flow::Proceed;
    // Crawling: the filter accepts only tiny steps along a poor direction, far from
    // feasibility (Van der Pol on the dynamic grid). A few restoration steps move to a
    // better-conditioned point, as Ipopt's watchdog and restoration do. If restoration fails
    // from here, the crawl resumes where it was (it still may get through), and this
    // shortcut is not tried again in this solve.
    tiny_steps_ = 0;
    summary_.event = IterationEvent::TinyStepRestoration;
    save_iterate();
    const ipm::RestorationOutcome restoration = restore(nlp);
    if (restoration == ipm::RestorationOutcome::TimeLimit ||
        restoration == ipm::RestorationOutcome::MaxIterations)
      return stop(outcome, ipm::to_ipm_outcome(restoration));
    if (restoration != ipm::RestorationOutcome::Restored) {
      escape_crawl_ = false;
      restore_iterate();
      if (!data_.evaluate(nlp)) return stop(outcome, IpmOutcome::EvaluationError);
    }
    data_.alpha_last = 1.0;
    return Flow::Proceed;
  }

  /// After a failed line search: re-centring while allowed, then restoration.
  Flow after_failed_search(Nlp& nlp, ipm::LineSearchResult searched, IpmOutcome& outcome) {
    if (searched == ipm::LineSearchResult::TimedOut) return stop(outcome, IpmOutcome::TimeLimit);
    if (recentrings_ < P::max_recentrings) {
      // Stuck at the bounds (typically a warm start whose active set changed: tiny mu, huge
      // multipliers, fraction-to-boundary steps of 1e-2): raise the barrier and re-centre
      // the multipliers instead of taking the slow restoration path.
      ++recentrings_;
      summary_.event = IterationEvent::Recentring;
      recentre(
          std::max(P::recentre_mu_factor * data_.mu, std::min(P::recentre_mu_max, data_.max_violation())));
      // The NLP still holds the last rejected trial point: back to x, so that the next
      // Hessian is taken where the step starts.
      if (!data_.evaluate(nlp)) return stop(outcome, IpmOutcome::EvaluationError);
      return Flow::Recentred;
    }
    summary_.event = IterationEvent::Restoration;
    const ipm::RestorationOutcome restoration = restore(nlp);  // leaves the point evaluated
    if (restoration != ipm::RestorationOutcome::Restored)
      return stop(outcome, ipm::to_ipm_outcome(restoration));
    return Flow::Proceed;
  }

  static Flow stop(IpmOutcome& outcome, IpmOutcome value) {
    outcome = value;
    return Flow::Stop;
  }

  /// A nested solve (restoring a restoration) reports infeasibility instead.
  ipm::RestorationOutcome restore(Nlp& nlp) {
    summary_.restoration_theta = data_.theta();
    if constexpr (kNested) {
      (void)nlp;
      return ipm::RestorationOutcome::Infeasible;
    } else {
      const ipm::RestorationOutcome r =
          restoration_.restore(nlp, data_, direction_, settings_, elastic_allowed_);
      summary_.elastic_restoration = restoration_.used_elastic();
      line_search_.reset_watchdog();  // a new point: shortened steps before it do not count
      return r;
    }
  }

  /// A larger barrier parameter with primal-dual centred bound multipliers (z = mu / slack),
  /// least-squares λ and an empty filter.
  void recentre(double mu) {
    data_.mu = mu;
    data_.filter.reset();
    ipm::centre_multipliers(data_, direction_.workspace());
  }

  bool diverging() const {
    for (double v : data_.it.x)
      if (!(std::abs(v) < P::diverging_iterates_tol)) return true;
    return false;
  }

  /// The iterate, the barrier parameter and the filter, kept and put back (preallocated).
  void save_iterate() {
    saved_.iterate = data_.it;
    saved_.mu = data_.mu;
    saved_.filter = data_.filter;
  }
  void restore_iterate() {
    data_.it = saved_.iterate;
    data_.mu = saved_.mu;
    data_.filter = saved_.filter;
  }

  void summarise_direction() {
    if (!reporting_) return;
    summary_.step_x = norm_inf(data_.d.x);
    summary_.step_lambda = norm_inf(data_.d.lambda);
    summary_.alpha_max =
        ipm::primal_step_max(data_.problem, data_.it, data_.d, ipm::fraction_to_boundary_tau(data_.mu));
  }

  void report() {
    if (!reporting_) return;
    summary_.iterations = data_.iterations;
    summary_.restoration_problem = kNested;
    summary_.mu = data_.mu;
    summary_.theta = data_.theta();
    summary_.objective = data_.f / data_.scale;
    const ipm::OptimalityError e = ipm::optimality_error(data_, 0.0);
    summary_.optimality_error = e.value();
    summary_.delta_w = direction_.last_delta_w();
    summary_.alpha = data_.alpha_last;
    summary_.dual_infeasibility = e.dual;
    summary_.primal_infeasibility = e.primal;
    summary_.complementarity = e.complementarity;
    summary_.s_d = e.s_d;
    summary_.s_c = e.s_c;
    if (callback_ != nullptr) callback_(callback_context_, summary_);
    else print_iteration(stderr, summary_, settings_.print_level);
  }

  static double norm_inf(const std::vector<double>& v) {
    double m = 0.0;
    for (double e : v) m = std::max(m, std::abs(e));
    return m;
  }

  struct SavedState {
    ipm::Iterate iterate;
    double mu = 0.0;
    ipm::Filter filter;
  };
  struct NoRestoration {};

  ipm::IpmData data_;
  ipm::SearchDirection direction_;
  ipm::FilterLineSearch line_search_;
  ipm::MonotoneMuUpdate mu_update_;
  ipm::ConvergenceCheck convergence_;
  ipm::IterationClock clock_;
  std::conditional_t<kNested, NoRestoration, ipm::RestorationPhase<Nlp>> restoration_;
  SavedState saved_;  ///< the iterate before a crawl's restoration
  IpmSettings settings_;
  IterationSummary summary_;
  IterationCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
  int recentrings_ = 0, tiny_steps_ = 0;
  bool escape_crawl_ = true;              ///< the crawl's restoration not yet failed in this solve
  bool elastic_allowed_ = true;           ///< not in a primal-dual warm start (see restoration_phase.hpp)
  bool reporting_ = false;                ///< a callback or the default printer wants the summaries
  bool prepared_ = false;                 ///< a factorised Newton system waits for feedback()
  std::vector<double> shifted_residual_;  ///< feedback()'s constraint residual (preallocated)
};

}  // namespace mintime
