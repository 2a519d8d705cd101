#pragma once
// mintime/solvers/native/line_search.hpp — the backtracking filter line search with
// second-order corrections (Wächter & Biegler 2006, §2.3-2.4 and Algorithm A, steps 5-6;
// Ipopt's IpBacktrackingLineSearch with IpFilterLSAcceptor).
//
//   ipm::FilterLineSearch search;  search.setup(n, m);
//   search.begin_solve();                                    // once per solve
//   switch (search.search(nlp, data, direction)) {
//     case ipm::LineSearchResult::StepTaken: /* data.it is the accepted point */ break;
//     case ipm::LineSearchResult::Failed:    /* re-centre or restore */ break;
//     case ipm::LineSearchResult::TimedOut:  /* the deadline passed between trial points */ break;
//   }
//
// The step starts at the fraction-to-the-boundary α_max and halves until a trial point is
// acceptable to the filter on (θ, φ_μ), with Ipopt's switching condition and Armijo rule; the
// shortest step tried is W&B's α_min. Near feasibility (θ <= θ_min), a rejected full step
// that raised θ first gets second-order corrections (the same factorisation, the trial
// point's constraint values folded into the right-hand side) before backtracking. Not
// farther out: there, corrections verified fewer random Van der Pol problems in more
// iterations, and moved the paper's Van der Pol solve to another local optimum.
//
// Two of Ipopt's heuristics keep the filter from stalling the search: the watchdog
// (watchdog.hpp: after a run of shortened steps, full steps taken unchecked for a while) and
// the filter reset (filter_acceptor.hpp: a filter that alone rejected the last trial in
// several iterations in a row is cleared).

#include <algorithm>
#include <cmath>
#include <vector>

#include "filter_acceptor.hpp"
#include "fraction_to_boundary.hpp"
#include "ipm_data.hpp"
#include "search_direction.hpp"
#include "watchdog.hpp"

namespace mintime::ipm {

enum class LineSearchResult {
  StepTaken,  ///< a trial point was accepted and is the new iterate
  Failed,     ///< no acceptable point down to α_min: the method re-centres or restores
  TimedOut,   ///< the deadline passed between trial points
};

enum class SocResult {
  Accepted,        ///< a corrected point was accepted: the step is taken
  Rejected,        ///< none was: the search direction is as before, backtracking goes on
  DeadlinePassed,  ///< the deadline passed before a correction
};

/// Sets the iterate to the trial point with dual step alpha_dual on the bound multipliers
/// and the primal step alpha on λ (as Ipopt), then keeps every bound multiplier within κ_Σ
/// of its primal-dual value.
inline void take_step(IpmData& data, double alpha, double alpha_dual) {
  Iterate& it = data.it;
  const Direction& d = data.d;
  data.alpha_last = alpha;
  for (int i = 0; i < data.n(); ++i) {
    it.x[idx(i)] = data.trial.x[idx(i)];
    it.z_L[idx(i)] += alpha_dual * d.z_L[idx(i)];
    it.z_U[idx(i)] += alpha_dual * d.z_U[idx(i)];
  }
  for (int r = 0; r < data.m(); ++r) {
    it.s[idx(r)] = data.trial.s[idx(r)];
    it.lambda[idx(r)] += alpha * d.lambda[idx(r)];
    it.v_L[idx(r)] += alpha_dual * d.v_L[idx(r)];
    it.v_U[idx(r)] += alpha_dual * d.v_U[idx(r)];
  }
  data.problem.x_bounds.clamp_multipliers(it.x, it.z_L, it.z_U, data.mu);
  data.problem.s_bounds.clamp_multipliers(it.s, it.v_L, it.v_U, data.mu);
}

class FilterLineSearch {
 public:
  void setup(int n, int m) {
    kept_.resize(n, m);
    c_soc_.assign(idx(m), 0.0);
    watchdog_.setup(n, m);
  }

  /// A new solve: no watch, no shortened steps counted, every filter reset available.
  void begin_solve() {
    watchdog_.reset();
    filter_reset_.begin_solve();
  }
  /// A restored point: shortened steps before it do not count.
  void reset_watchdog() { watchdog_.reset(); }

  template <class Nlp>
  LineSearchResult search(Nlp& nlp, IpmData& data, SearchDirection& direction) {
    const double tau = fraction_to_boundary_tau(data.mu);
    double alpha_max = primal_step_max(data.problem, data.it, data.d, tau);
    FilterAcceptance test{data.theta(), data.barrier(), barrier_slope(data), data.theta_min, data.theta_max};
    watchdog_.begin_search(data.mu);
    filter_reset_.begin_search(data.mu);
    if (watchdog_.due()) watchdog_.start(data, test);
    bool skip_full_step = false;
    if (watchdog_.active()) {
      const WatchedStep watched = watched_full_step(nlp, data, alpha_max, tau);
      if (watched == WatchedStep::Taken) return LineSearchResult::StepTaken;
      // Given up: back at the watch's start, the search goes on along its direction from half
      // its full step (that one failed the filter when the watch began).
      watchdog_.give_up(data);
      // First derivatives suffice: the step from here is re-evaluated once accepted, and the
      // next Hessian is taken there.
      if (!data.evaluate(nlp, /*hessian_expected=*/false))
        return LineSearchResult::Failed;  // evaluated there before
      if (data.deadline_passed()) return LineSearchResult::TimedOut;
      test = watchdog_.reference();
      alpha_max = primal_step_max(data.problem, data.it, data.d, tau);
      skip_full_step = true;
    }
    return backtrack(nlp, data, direction, test, alpha_max, tau, skip_full_step);
  }

 private:
  enum class WatchedStep { Taken, GivenUp };

  /// The backtracking from alpha_max (from half of it with `skip_full_step`). The first trial
  /// is tried even below α_min and counts as a full step, as in Ipopt.
  template <class Nlp>
  LineSearchResult backtrack(Nlp& nlp, IpmData& data, SearchDirection& direction,
                             const FilterAcceptance& test, double alpha_max, double tau,
                             bool skip_full_step) {
    const double alpha_dual = dual_step_max(data.it, data.d, tau);
    const double alpha_min = test.alpha_min();
    double alpha = skip_full_step ? P::alpha_red_factor * alpha_max : alpha_max;
    for (bool first = true; (first && skip_full_step) || alpha >= alpha_min;
         alpha *= P::alpha_red_factor, first = false) {
      // A long backtracking (each trial integrating every interval) can outlast a real-time
      // budget on its own: the deadline is checked between trial points too.
      if (!first && data.deadline_passed()) return LineSearchResult::TimedOut;
      data.make_trial(alpha);
      if (!data.evaluate_trial(nlp)) continue;  // NaN/Inf at the trial point: a shorter step
      const double th_t = data.trial_theta();
      bool f_type = false;
      if (judge(data, test, alpha, th_t, f_type)) {
        accept(data, test, alpha, alpha_dual, f_type);
        watchdog_.count_step(/*shortened=*/!first);
        return LineSearchResult::StepTaken;
      }
      // After a watch, no correction: the factorisation is the last watched point's, not this one's.
      if (first && !skip_full_step && th_t >= test.theta && test.theta <= data.theta_min) {
        // The full step was rejected because the constraints' curvature raised θ (the
        // Maratos effect). Without a correction the search halves the step instead, and
        // near a flat optimum it alternates long and short steps for dozens of iterations.
        const SocResult soc = second_order_correction(nlp, data, direction, test, alpha, tau);
        if (soc == SocResult::Accepted) {
          watchdog_.count_step(/*shortened=*/false);
          return LineSearchResult::StepTaken;
        }
        if (soc == SocResult::DeadlinePassed) return LineSearchResult::TimedOut;
      }
    }
    return LineSearchResult::Failed;
  }

  /// One full step of a watch: accepted if the filter takes it against the watch's start
  /// (which then ends), else taken unchecked while the watch allows.
  template <class Nlp>
  WatchedStep watched_full_step(Nlp& nlp, IpmData& data, double alpha_max, double tau) {
    data.make_trial(alpha_max);
    if (!data.evaluate_trial(nlp)) return WatchedStep::GivenUp;
    const double alpha_dual = dual_step_max(data.it, data.d, tau);
    bool f_type = false;
    const FilterAcceptance& reference = watchdog_.reference();
    if (judge(data, reference, alpha_max, data.trial_theta(), f_type)) {
      accept(data, reference, alpha_max, alpha_dual, f_type);
      watchdog_.succeed();
      return WatchedStep::Taken;
    }
    if (!watchdog_.another_trial()) return WatchedStep::GivenUp;
    take_step(data, alpha_max, alpha_dual);  // unchecked: the filter is not augmented
    ++data.watched_steps;
    return WatchedStep::Taken;
  }

  /// The filter's verdict on the trial point, recorded for the filter reset heuristic.
  bool judge(IpmData& data, const FilterAcceptance& test, double a, double th_t, bool& f_type) {
    const TrialVerdict verdict = test.judge(data.filter, a, th_t, data.trial_barrier(), f_type);
    filter_reset_.record(verdict, data.filter);
    return verdict == TrialVerdict::Accepted;
  }

  /// ∇φ_μᵀd: the barrier objective's directional derivative along (Δx, Δs).
  static double barrier_slope(const IpmData& data) {
    const BoundBlock& xb = data.problem.x_bounds;
    const BoundBlock& sb = data.problem.s_bounds;
    double slope = 0.0;
    for (int i = 0; i < data.n(); ++i)
      slope += (data.grad[idx(i)] + xb.barrier_gradient(i, data.it.x[idx(i)], data.mu)) * data.d.x[idx(i)];
    for (int r = 0; r < data.m(); ++r)
      if (data.problem.inequality(r))
        slope += sb.barrier_gradient(r, data.it.s[idx(r)], data.mu) * data.d.s[idx(r)];
    return slope;
  }

  /// Augments the filter unless the step is f-type, then takes it.
  static void accept(IpmData& data, const FilterAcceptance& test, double a, double a_dual, bool f_type) {
    if (!f_type) data.filter.add((1.0 - P::gamma_theta) * test.theta, test.phi - P::gamma_phi * test.theta);
    take_step(data, a, a_dual);
  }

  /// Up to p_max corrected steps after the rejected first trial of step alpha0 (W&B to
  /// c_soc = α₀·c(x) + c(x_trial), then c_soc <- α_soc·c_soc + c(x_soc) while θ keeps
  /// falling by κ_soc.
  template <class Nlp>
  SocResult second_order_correction(Nlp& nlp, IpmData& data, SearchDirection& direction,
                                    const FilterAcceptance& test, double alpha0, double tau) {
    using std::swap;
    swap(data.d, kept_);  // keeps the search direction for the backtracking that follows a failure
    const double* g = data.g.data();
    for (int r = 0; r < data.m(); ++r)
      c_soc_[idx(r)] = alpha0 * data.problem.residual(r, g, data.it.s.data()) +
                       data.problem.residual(r, data.trial.g.data(), data.trial.s.data());
    double theta_old = test.theta;
    SocResult outcome = SocResult::Rejected;
    for (int p = 0; p < P::max_soc; ++p) {
      if (data.deadline_passed()) {
        outcome = SocResult::DeadlinePassed;
        break;
      }
      direction.resolve(data, c_soc_.data());  // writes every entry of data.d
      const double alpha_soc = primal_step_max(data.problem, data.it, data.d, tau);
      data.make_trial(alpha_soc);
      if (!data.evaluate_trial(nlp)) break;
      const double th_soc = data.trial_theta();
      bool f_type = false;
      if (judge(data, test, alpha0, th_soc, f_type)) {
        accept(data, test, alpha_soc, dual_step_max(data.it, data.d, tau), f_type);
        ++data.second_order_corrections;
        return SocResult::Accepted;
      }
      if (th_soc > P::kappa_soc * theta_old) break;
      theta_old = th_soc;
      for (int r = 0; r < data.m(); ++r)
        c_soc_[idx(r)] =
            alpha_soc * c_soc_[idx(r)] + data.problem.residual(r, data.trial.g.data(), data.trial.s.data());
    }
    swap(data.d, kept_);
    return outcome;
  }

  Direction kept_;             ///< the search direction while a correction is in data.d
  std::vector<double> c_soc_;  ///< the correction's constraint residual
  Watchdog watchdog_;
  FilterReset filter_reset_;
};

}  // namespace mintime::ipm
