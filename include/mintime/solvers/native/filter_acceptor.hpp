#pragma once
// mintime/solvers/native/filter_acceptor.hpp — when the line search takes a trial point (Ipopt's
// IpFilterLSAcceptor): the test against the reference point and the filter (Wächter & Biegler
// 2006, §2.3: sufficient decrease of θ or φ_μ, the switching condition and Armijo's rule), and
// Ipopt's filter reset heuristic.
//
//   ipm::FilterAcceptance test{theta, phi, slope, theta_min, theta_max};  // the reference point
//   bool f_type = false;
//   const ipm::TrialVerdict verdict = test.judge(filter, alpha, theta_trial, phi_trial, f_type);
//   filter_reset.record(verdict, filter);   // may clear a filter that has blocked for long
//   if (verdict == ipm::TrialVerdict::Accepted) { /* take the step */ }

#include <algorithm>
#include <cmath>

#include "algorithm_parameters.hpp"
#include "filter.hpp"

namespace mintime::ipm {

/// Why a trial point was or was not accepted (the filter reset heuristic needs the reason).
enum class TrialVerdict {
  Accepted,
  AboveThetaMax,  ///< θ beyond the filter's upper bound θ_max (or φ not finite)
  NoProgress,     ///< not enough decrease of θ or φ against the reference point (or no Armijo decrease)
  Filtered,       ///< enough decrease, but dominated by a filter entry
};

/// The filter's acceptance test of a trial point, against a reference iterate (θ, φ, ∇φᵀd).
struct FilterAcceptance {
  double theta = 0.0, phi = 0.0, slope = 0.0, theta_min = 0.0, theta_max = 0.0;

  /// Trial (th_t, phi_t) at step `a` along the reference point's direction (a corrected step
  /// is judged at the step it corrects), with `a` in the switching condition and the Armijo
  /// rule. `f_type`: accepted on the objective alone (the filter is then not augmented). The
  /// reference point is tested before the filter, as in Ipopt, so that a rejection says which.
  TrialVerdict judge(const Filter& filter, double a, double th_t, double phi_t, bool& f_type) const {
    f_type = false;
    if (!std::isfinite(phi_t) || th_t > theta_max) return TrialVerdict::AboveThetaMax;
    const bool switching =
        slope < 0.0 && a * std::pow(-slope, P::s_phi) > P::delta * std::pow(theta, P::s_theta);
    const bool armijo = switching && theta <= theta_min;
    const bool progress = armijo
                              ? phi_t <= phi + P::eta_phi * a * slope
                              : th_t <= (1.0 - P::gamma_theta) * theta || phi_t <= phi - P::gamma_phi * theta;
    if (!progress) return TrialVerdict::NoProgress;
    if (!filter.acceptable(th_t, phi_t)) return TrialVerdict::Filtered;
    f_type = armijo;
    return TrialVerdict::Accepted;
  }

  /// W&B's α_min (eq. 23) times alpha_min_frac: below it, no step can be acceptable.
  double alpha_min() const {
    double alpha_min = P::gamma_theta;
    if (slope < 0.0)
      alpha_min = std::min(
          {P::gamma_theta, P::gamma_phi * theta / -slope,
           theta <= theta_min ? P::delta * std::pow(theta, P::s_theta) / std::pow(-slope, P::s_phi) : 1.0});
    return alpha_min * P::alpha_min_frac;
  }
};

/// Ipopt's filter reset heuristic (max_filter_resets, filter_reset_trigger): when, in
/// filter_reset_trigger iterations in a row, the last trial point rejected (below θ_max) before
/// the accepted one made enough progress against the reference point but was dominated by a
/// filter entry, the filter is cleared, at most max_filter_resets times per solve. The filter
/// keeps the points of a region the iterates have left; far from any trajectory (a swing-up
/// from the straight-line guess) those entries block every step that trades a larger θ for a
/// much lower φ, and the search crawls.
class FilterReset {
 public:
  void begin_solve() {
    resets_ = 0;
    begin_barrier_problem();
  }

  /// Called before every line search: a new μ is a new filter, and the count starts again.
  void begin_search(double mu) {
    if (mu != mu_) begin_barrier_problem();
    mu_ = mu;
  }

  /// Records a trial's verdict. On an acceptance, clears `filter` when the heuristic fires,
  /// before the caller adds the reference point's entry for an h-type step; true if it did.
  bool record(TrialVerdict verdict, Filter& filter) {
    if (verdict == TrialVerdict::AboveThetaMax) return false;  // the reason stays as it was (as Ipopt)
    if (verdict != TrialVerdict::Accepted) {
      last_rejection_filtered_ = verdict == TrialVerdict::Filtered;
      return false;
    }
    bool cleared = false;
    if (resets_ < P::max_filter_resets) {
      if (!last_rejection_filtered_) {
        successive_ = 0;
      } else if (++successive_ >= P::filter_reset_trigger) {
        filter.reset();
        ++resets_;
        successive_ = 0;
        cleared = true;
      }
    }
    last_rejection_filtered_ = false;
    return cleared;
  }

  int resets() const { return resets_; }

 private:
  void begin_barrier_problem() {
    successive_ = 0;
    last_rejection_filtered_ = false;
  }

  int successive_ = 0, resets_ = 0;
  bool last_rejection_filtered_ = false;
  double mu_ = -1.0;
};

}  // namespace mintime::ipm
