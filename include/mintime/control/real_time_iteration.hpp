#pragma once
// mintime/control/real_time_iteration.hpp — the controller's real-time iteration (as acados'
// RTI): one Newton step per sample, split around the measurement.
//
//   mintime::RealTimeIteration<Servo> rti;
//   // after applying u at time t, before the next sample (the preparation phase):
//   rti.prepare(native, problem_posed_at_the_predicted_start, shifted_plan, t + period, options);
//   // at the next sample (the feedback phase):
//   if (rti.usable(problem, target, now, period)) rti.feedback(native, measured, plan);
//
// prepare() linearises and factorises the KKT system of the next sample's problem at the
// shifted plan, started where the model says the plant will be one period later
// (predicted_start()). feedback() then only substitutes the measured start: one back-solve,
// a fraction-to-the-boundary step and a forward pass, so u is known microseconds after the
// measurement.
//
// The safeguards that keep it honest: a preparation whose point is a failed solve or
// violates the constraints by more than real_time.max_violation, or whose re-simulation
// (every real_time.verify_every-th) fails by more than restart.inaccurate_plan_tolerance, is
// not used; neither is one for another target, or for a time more than a quarter period from
// now; and a feedback step cut below real_time.min_step (the measurement far from the
// prediction) lets no preparation follow.
// The controller then runs its full step (a warm solve) and prepares again after it.

#include <algorithm>
#include <cmath>

#include "../integrators/integrator.hpp"
#include "../problem.hpp"
#include "../solution.hpp"
#include "../solvers/native/native_solver.hpp"
#include "../status.hpp"
#include "controller_options.hpp"
#include "plan_shift.hpp"

namespace mintime {

template <class Plant>
class RealTimeIteration {
 public:
  using State = StateOf<Plant>;
  using Control = ControlOf<Plant>;

  /// The model's state one `period` after `measured` (clamped to the state bounds) with `u`
  /// held: where the next sample's problem starts. Not finite when the model leaves its domain.
  /// `plan` is the plan whose first interval holds u: that interval's sub-steps (its length /
  /// substeps) are the finest the plan itself is integrated with, and the prediction takes
  /// none shorter. A period is usually a small part of that interval, so this is one step,
  /// where `problem.substeps` steps would resolve one sample far more finely than the plan
  /// it feeds is resolved.
  static State predicted_start(const Problem<Plant>& problem, const State& measured, const Control& u,
                               double period, const Solution<Plant>& plan) {
    const State start = measured.cwiseMax(problem.state_lower).cwiseMin(problem.state_upper);
    const double first_interval = plan.dt.empty() ? 0.0 : plan.dt.front();
    const int substeps = std::max(1, problem.substeps);
    const int steps =
        first_interval > period
            ? std::clamp(static_cast<int>(std::ceil(substeps * period / first_interval)), 1, substeps)
            : substeps;
    return integrate_interval(problem.plant, problem.integrator, start, u, period, steps);
  }

  /// Whether a preparation may follow the last step: the feedback step was not cut short.
  bool may_prepare(const ControllerOptions<Plant>& options) const {
    return alpha_ >= options.real_time.min_step;
  }

  /// The preparation phase for the sample at `time`: `problem` posed at the predicted start,
  /// `shifted` the plan moved on by a period. Sizes its buffers on the first call.
  void prepare(NativeSolver<Plant>& native, const Problem<Plant>& problem, const Solution<Plant>& shifted,
               double time, const ControllerOptions<Plant>& options) {
    const auto& rt = options.real_time;
    const bool verify = rt.verify_every > 0 && ++preparations_ % rt.verify_every == 0;
    const bool ready = native.prepare_into(problem, &shifted, rt.preparation_iterations, prepared_, verify);
    const auto& v = prepared_.verification;
    const double tolerance = options.restart.inaccurate_plan_tolerance;
    const bool degraded =
        is_failure(prepared_.status) || !(prepared_.max_violation <= rt.max_violation) ||
        (v.performed && !v.passed &&
         !(v.target_error <= tolerance && v.bound_violation <= tolerance && v.path_violation <= tolerance));
    ready_ = ready && !degraded;
    time_ = time;
    target_ = problem.target;
  }

  /// Whether the prepared system may answer the sample at `now` for `target`.
  bool usable(const Problem<Plant>& problem, const State& target, double now, double sample_time) const {
    if (!ready_ || changed_target(target_, target, problem.target_free)) return false;
    return std::abs(now - time_) <= 0.25 * sample_time;
  }

  /// The feedback phase: the plan for the measured start into `plan`. Uses the preparation up.
  void feedback(NativeSolver<Plant>& native, const State& measured, Solution<Plant>& plan) {
    alpha_ = native.feedback_into(measured, plan);
    ready_ = false;
  }

  /// A full step ran instead of a feedback: the next preparation may follow it.
  void full_step() { alpha_ = 1.0; }
  /// The preparation no longer matches the controller (new model, reset, a full step).
  void discard() { ready_ = false; }
  /// Sizes the buffer of the prepared point (allocation at set-up, not in the loop).
  Solution<Plant>& prepared_buffer() { return prepared_; }

 private:
  Solution<Plant> prepared_;  ///< the point the prepared system was linearised at
  State target_ = State::Zero();
  bool ready_ = false;  ///< a prepared system waits for the sample at time_
  double time_ = 0.0;
  double alpha_ = 1.0;  ///< the last feedback step's length (1: a full step)
  long preparations_ = 0;
};

}  // namespace mintime
