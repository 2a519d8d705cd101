#pragma once
// mintime/control/regulation.hpp — the controller's control cost near the target.
//
//   mintime::ControllerOptions<Servo> options;
//   options.regulation.state_scale << 1.0, 5.0;           // 1 rad, the velocity bound
//   mintime::Regulation<Servo> regulation(options.regulation, problem.interval_min);
//   regulation.pose(problem, measured, target);           // before each solve
//   // 0.1 rad from the target (radius 0.2): β = smoothstep(0.5) = 0.5, so
//   // problem.control_weight = 0.05, problem.interval_min = max(interval_min, 0.025)
//
// Near the target the time-optimal problem degenerates: T -> 0 leaves the controls free, and a
// sampled loop chatters on vanishing bang-bang pulses. The controller therefore fades in a
// quadratic control cost weight · β · |u - u_ref|² (the paper's Section II-C) and a floor
// β · min_interval on every interval length, with β = smoothstep(1 - d / radius) of the
// scaled distance d = max_i |x_i - target_i| / state_scale_i over the fixed target components.
// The smoothstep makes the switch C1 in the state: β = 0 from the radius on, 1 at the target.
//
// u_ref is the user's target_control, or, where that is NaN, the control that holds the plant
// at rest at the target (holding_control.hpp). That one is cached: recomputed only when a fixed
// target component changes, or after model_changed(); nothing allocates.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "../model.hpp"
#include "../problem.hpp"
#include "controller_options.hpp"
#include "holding_control.hpp"

namespace mintime {

template <class Plant>
class Regulation {
 public:
  using State = StateOf<Plant>;
  using Control = ControlOf<Plant>;
  using Options = typename ControllerOptions<Plant>::RegulationOptions;

  /// `base_interval_min` is the problem's own interval_min: the floor near the target never
  /// goes below it.
  Regulation(const Options& options, double base_interval_min)
      : options_(options), base_interval_min_(base_interval_min) {
    if (options_.target_control.allFinite()) target_control_ = options_.target_control;
  }

  /// The regulation's reference as of the last pose() (before any: the user's target_control
  /// if finite, else 0). The controller also applies it, clamped, when it has no plan.
  const Control& target_control() const { return target_control_; }

  /// The model changed (Controller::set_plant): the holding control is recomputed at the next pose().
  void model_changed() { held_known_ = false; }

  /// β at the state `x` for `target`: 0 from the scaled distance `radius` on, 1 at the target.
  double weight_fraction(const State& x, const State& target,
                         const std::array<bool, Plant::nx>& target_free) const {
    double d = 0.0;
    for (int i = 0; i < Plant::nx; ++i)
      if (!target_free[static_cast<std::size_t>(i)])
        d = std::max(d, std::abs(x[i] - target[i]) / options_.state_scale[i]);
    const double s = std::clamp(1.0 - d / options_.radius, 0.0, 1.0);
    return s * s * (3.0 - 2.0 * s);  // smoothstep: the switch is C1 in the state
  }

  /// Writes the regulation at the state `x` for `target` into `problem`: control_weight,
  /// control_reference and interval_min (its target_free, plant, control bounds and
  /// interval_max are read).
  void pose(Problem<Plant>& problem, const State& x, const State& target) {
    update_target_control(problem, target);
    const double beta = weight_fraction(x, target, problem.target_free);
    problem.control_weight = beta * options_.weight;
    problem.control_reference = target_control_;
    problem.interval_min =
        std::min(std::max(base_interval_min_, beta * options_.min_interval), problem.interval_max);
  }

 private:
  /// The user's target_control, or the control holding the plant at this target (recomputed
  /// only when the target changes; no allocation).
  void update_target_control(const Problem<Plant>& problem, const State& target) {
    if (!options_.target_control.hasNaN()) {
      target_control_ = options_.target_control;
      return;
    }
    State fixed = target;  // a free component may be anything (even NaN); 0 keeps the cache valid
    for (int i = 0; i < Plant::nx; ++i)
      if (problem.target_free[static_cast<std::size_t>(i)]) fixed[i] = 0.0;
    if (held_known_ && fixed == held_target_) return;
    target_control_ = holding_control(problem.plant, fixed, problem.control_lower, problem.control_upper).u;
    held_target_ = fixed;
    held_known_ = true;
  }

  Options options_;
  double base_interval_min_;
  Control target_control_ = Control::Zero();  ///< the reference (see update_target_control)
  State held_target_ = State::Zero();         ///< the target target_control_ was computed for
  bool held_known_ = false;
};

}  // namespace mintime
