#pragma once
// mintime/solvers/native/restoration_phase.hpp — feasibility restoration (Wächter & Biegler
// 2006, §3.3; Ipopt's IpRestoPhase): when the line search finds no acceptable point, move to
// one the filter accepts by reducing the constraint violation θ alone.
//
//   ipm::RestorationPhase<Nlp> restoration;  restoration.setup(backend);
//   const ipm::RestorationOutcome r = restoration.restore(nlp, data, direction, settings, elastic_allowed);
//   if (r != ipm::RestorationOutcome::Restored) return ipm::to_ipm_outcome(r);
//
// Two stages. First, minimum-norm Gauss–Newton steps on the constraints (the Newton system
// with W = 0 and no objective: one factorisation per step, no multipliers) until the filter
// accepts the point. If they cannot reduce θ, Ipopt's elastic restoration problem
// (restoration_nlp.hpp) solved by a nested interior point, whose barrier parameter is
// max(μ, max violation) as in Ipopt, until its point reduces θ to κ_resto·θ_entry and the
// filter accepts it. Only when that converges to a point the filter does not accept is the
// problem reported locally infeasible.
//
// A primal-dual warm start (the controller's steps) stops after the first stage: a warm start
// that cannot be restored cheaply sits in the basin of a plan that no longer fits, and a
// cold start (the controller retries one within the step) is the faster way out.

#include <algorithm>
#include <cmath>
#include <vector>

#include "fraction_to_boundary.hpp"
#include "initialization.hpp"
#include "interior_point_types.hpp"
#include "ipm_data.hpp"
#include "iteration_summary.hpp"
#include "restoration_nlp.hpp"
#include "search_direction.hpp"

namespace mintime {
template <class Nlp, bool kNested>
class InteriorPoint;  // interior_point.hpp: the nested solver of the elastic problem
}  // namespace mintime

namespace mintime::ipm {

/// How a restoration ended. After a failed line search anything but Restored ends the solve;
/// after crawling, only TimeLimit and MaxIterations do (the crawl resumes otherwise).
enum class RestorationOutcome {
  Restored,          ///< at a point the filter accepts: back to normal iterations
  Infeasible,        ///< θ could not be reduced (a local minimiser of the infeasibility)
  NumericalFailure,  ///< no Gauss–Newton step, or none reducing θ while θ is within tolerance
  EvaluationError,   ///< NaN/Inf where the restoration moved to
  TimeLimit,         ///< deadline passed (the point reached so far is kept)
  MaxIterations,     ///< iteration limit reached (the point reached so far is kept)
};

inline IpmOutcome to_ipm_outcome(RestorationOutcome r) {
  switch (r) {
    case RestorationOutcome::Restored: break;
    case RestorationOutcome::Infeasible: return IpmOutcome::Infeasible;
    case RestorationOutcome::NumericalFailure: return IpmOutcome::NumericalFailure;
    case RestorationOutcome::EvaluationError: return IpmOutcome::EvaluationError;
    case RestorationOutcome::TimeLimit: return IpmOutcome::TimeLimit;
    case RestorationOutcome::MaxIterations: return IpmOutcome::MaxIterations;
  }
  return IpmOutcome::NumericalFailure;  // Restored does not end a solve
}

template <class Nlp>
class RestorationPhase {
  using ElasticNlp = RestorationNlp<Nlp>;
  using ElasticSolver = InteriorPoint<ElasticNlp, true>;

 public:
  /// The elastic problem is set up at its first use: it is needed rarely, never in a
  /// primal-dual warm start, and costs a second symbolic analysis of a larger system.
  void setup(KktBackend backend) {
    backend_ = backend;
    built_ = ready_ = false;
  }
  /// Passed on to the nested solver (its iterations are reported as the restoration problem's).
  void set_iteration_callback(IterationCallback callback, void* context) {
    callback_ = callback;
    callback_context_ = context;
  }
  /// Whether the last restore() went on to the elastic problem.
  bool used_elastic() const { return used_elastic_; }

  /// Restores from the current iterate (augmenting the filter with it first, as Ipopt does).
  RestorationOutcome restore(Nlp& nlp, IpmData& data, SearchDirection& direction, const IpmSettings& settings,
                             bool elastic_allowed) {
    used_elastic_ = false;
    const double theta_entry = data.theta();
    data.filter.add(theta_entry, data.barrier());
    const RestorationOutcome quick = gauss_newton(nlp, data, direction, settings, theta_entry);
    if (!elastic_allowed ||
        (quick != RestorationOutcome::Infeasible && quick != RestorationOutcome::NumericalFailure))
      return quick;
    used_elastic_ = true;
    return elastic(nlp, data, direction.workspace(), settings, theta_entry);
  }

 private:
  /// Gauss–Newton steps until θ <= κ_resto·θ_entry at a point the filter accepts. Infeasible:
  /// these steps cannot reduce θ.
  RestorationOutcome gauss_newton(Nlp& nlp, IpmData& data, SearchDirection& direction,
                                  const IpmSettings& settings, double theta_entry) {
    for (int k = 0; k < P::gauss_newton_max_steps; ++k) {
      if (data.iterations >= settings.max_iterations) return RestorationOutcome::MaxIterations;
      if (data.deadline_passed()) return RestorationOutcome::TimeLimit;
      ++data.iterations;
      if (!direction.compute(data, data.zero_hess.data(), /*objective=*/false))
        return RestorationOutcome::NumericalFailure;
      const GaussNewtonStep step = gauss_newton_step(nlp, data);
      if (step == GaussNewtonStep::TimedOut) return RestorationOutcome::TimeLimit;
      if (step == GaussNewtonStep::Blocked)
        return data.theta() > settings.constraint_tolerance ? RestorationOutcome::Infeasible
                                                            : RestorationOutcome::NumericalFailure;
      const double theta_now = data.theta();
      const bool done =
          theta_now <= P::kappa_resto * theta_entry && data.filter.acceptable(theta_now, data.barrier());
      if (!data.evaluate(nlp)) return RestorationOutcome::EvaluationError;
      if (done) {
        reset_multipliers_after_restoration(data, direction.workspace());
        return RestorationOutcome::Restored;
      }
    }
    return RestorationOutcome::Infeasible;
  }

  enum class GaussNewtonStep { Moved, Blocked, TimedOut };

  /// Backtracks along the Gauss–Newton direction until θ falls (primal step only; the
  /// multipliers are re-estimated once restoration ends).
  GaussNewtonStep gauss_newton_step(Nlp& nlp, IpmData& data) {
    double alpha = primal_step_max(data.problem, data.it, data.d, fraction_to_boundary_tau(data.mu));
    const double theta = data.theta();
    for (bool first = true; alpha > P::gauss_newton_alpha_min; alpha *= P::alpha_red_factor, first = false) {
      // As in the line search; an exhausted budget is not infeasibility.
      if (!first && data.deadline_passed()) return GaussNewtonStep::TimedOut;
      data.make_trial(alpha);
      if (!data.evaluate_trial(nlp)) continue;
      if (data.trial_theta() <= (1.0 - P::gauss_newton_decrease) * theta) {
        data.it.x = data.trial.x;  // same sizes: copies, no allocation
        data.it.s = data.trial.s;
        data.f = data.trial.f;
        data.g = data.trial.g;
        return GaussNewtonStep::Moved;
      }
    }
    return GaussNewtonStep::Blocked;
  }

  /// The elastic problem, solved by the nested interior point. Infeasible: it converged to a
  /// point the filter does not accept.
  RestorationOutcome elastic(Nlp& nlp, IpmData& data, KktWorkspace& w, const IpmSettings& settings,
                             double theta_entry) {
    if (!built_) {  // allocates, once per NLP structure (see setup)
      built_ = true;
      nlp_.setup(nlp);
      start_.assign(idx(nlp_.variables()), 0.0);
      ready_ = solver_.setup(nlp_, backend_);
      nlp.set_defer_hessians(true);
    }
    if (!ready_) return RestorationOutcome::Infeasible;
    const double mu_r = std::max(data.mu, data.max_violation());
    nlp_.begin(data.it.x.data(), data.g.data(), mu_r, data.mu, P::rho_resto, start_.data());
    theta_target_ = P::kappa_resto * theta_entry;
    data_ = &data;
    nlp_.set_acceptance(&RestorationPhase::accepts_restored, this);
    IpmSettings inner = settings;
    inner.max_iterations = std::max(0, settings.max_iterations - data.iterations);
    accepted_ = false;
    IpmStart start;
    start.x = start_.data();
    start.mu = mu_r;
    start.bound_push = P::resto_bound_push;
    start.centred_bound_multipliers = true;
    solver_.set_iteration_callback(callback_, callback_context_);
    const IpmOutcome result = solver_.solve(nlp_, start, inner, 1.0, data.deadline);
    data.iterations += solver_.iterations();
    const bool interrupted = result == IpmOutcome::TimeLimit || result == IpmOutcome::MaxIterations;
    if (!accepted_ && !interrupted)
      return result == IpmOutcome::EvaluationError ? RestorationOutcome::EvaluationError
                                                   : RestorationOutcome::Infeasible;
    // Back to the NLP at the accepted point, with slacks inside their bounds, centred bound
    // multipliers and least-squares λ (the old ones belong to the blocked iterate). An
    // interrupted restoration hands over its point too: a solve continued from the returned
    // iterate (the controller's next step) goes on from there, not from the blocked point.
    std::copy(solver_.x().begin(), solver_.x().begin() + data.n(), data.it.x.begin());
    if (!data.evaluate(nlp)) return RestorationOutcome::EvaluationError;
    data.problem.slacks_inside(data.g.data(), P::restored_slack_push, data.it.s.data());
    centre_multipliers(data, w);
    data.update_jtl();
    data.alpha_last = 1.0;
    if (!interrupted) return RestorationOutcome::Restored;
    return result == IpmOutcome::TimeLimit ? RestorationOutcome::TimeLimit
                                           : RestorationOutcome::MaxIterations;
  }

  /// The nested solve's stopping test: θ at most the target and acceptable to the outer
  /// filter (slacks pushed inside their bounds as they will be on return).
  static bool accepts_restored(void* context, const double* x, const double* g, double f) {
    auto& self = *static_cast<RestorationPhase*>(context);
    IpmData& data = *self.data_;
    double* s = data.trial.s.data();  // scratch: no trial point is live during the nested solve
    data.problem.slacks_inside(g, P::restored_slack_push, s);
    const double th = data.problem.theta(g, s);
    if (!(th <= self.theta_target_)) return false;
    const double phi = data.problem.barrier(data.scale * f, x, s, data.mu);
    self.accepted_ = std::isfinite(phi) && data.filter.acceptable(th, phi);
    return self.accepted_;
  }

  ElasticNlp nlp_;
  ElasticSolver solver_;
  std::vector<double> start_;
  IpmData* data_ = nullptr;  ///< the outer method's state, for accepts_restored
  IterationCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
  double theta_target_ = 0.0;
  KktBackend backend_ = KktBackend::EigenLdlt;
  bool built_ = false, ready_ = false, accepted_ = false, used_elastic_ = false;
};

}  // namespace mintime::ipm
