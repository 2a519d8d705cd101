#pragma once
// mintime/control/control_step.hpp — what one controller step reports.
//
//   mintime::ControlStep<Servo> step = controller.step(measured, target, now);
//   if (step.status == mintime::StepStatus::NoPlan) warn("holding the target control");
//   apply(step.u);  // always finite and within the control bounds

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "../model.hpp"
#include "../status.hpp"

namespace mintime {

/// Outcome of one controller step.
enum class StepStatus {
  Optimal,  ///< the solve succeeded (or converged within ControllerOptions::restart.inaccurate_plan_tolerance
            ///< of the verification); u is the first control of the new plan
  EarlyTerminated,  ///< the step budget (wall time or iterations) ran out; u from the interrupted iterate if
                    ///< it nearly satisfies the dynamics, else from the previous shifted plan; the iterate
                    ///< warm-starts the next step
  Fallback,  ///< the solve failed (infeasible, numerical trouble), and so did the cold retry if the budget
             ///< allowed one; u from the previous shifted plan
  NoPlan,    ///< no usable plan exists yet (the first solves failed); u is the target control
  InvalidInput,    ///< non-finite measurement or target, or time went backwards; the previous u is repeated
  InvalidOptions,  ///< the ControllerOptions were rejected (Controller::options_error() names the field):
                   ///< nothing is solved; u is options.regulation.target_control if finite, else 0, clamped
                   ///< to the control bounds
  RealTimeIteration,  ///< ControllerOptions::real_time.enabled: u from one Newton step of the system
                      ///< prepared at the previous step
};

inline const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Optimal: return "optimal";
    case StepStatus::EarlyTerminated: return "early_terminated";
    case StepStatus::Fallback: return "fallback";
    case StepStatus::NoPlan: return "no_plan";
    case StepStatus::InvalidInput: return "invalid_input";
    case StepStatus::InvalidOptions: return "invalid_options";
    case StepStatus::RealTimeIteration: return "real_time_iteration";
  }
  return "unknown";
}

template <class Plant>
struct ControlStep {
  ControlOf<Plant> u = ControlOf<Plant>::Zero();
  StepStatus status = StepStatus::NoPlan;
  Status solver_status =
      Status::SolverError;      ///< status of this step's NLP solve (of the cold retry, if one ran)
  int iterations = 0;           ///< NLP iterations of the step, the cold retry's included
  bool cold_retry = false;      ///< the warm solve failed and a cold solve was tried within the step
  bool adopted_search = false;  ///< this step started from the grid of a finished background multi-stage step
  int nodes = 0;                ///< nodes of the plan after this step
  double T = 0.0;               ///< remaining time of the plan after this step
  double step_ms = 0.0;  ///< wall time of the whole step (with real-time iteration: feedback and preparation)
  double feedback_ms = 0.0;  ///< wall time until u was known (the feedback alone in real-time iteration)
};

/// Step-time statistics over a controller's log (milliseconds).
struct StepTiming {
  int steps = 0;
  double median_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
};

/// Median, p99 (nearest rank) and max of step times in milliseconds, given in any order.
inline StepTiming step_timing(std::vector<double> ms) {
  StepTiming t;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) {
    return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1) + 0.5)];
  };
  t.steps = static_cast<int>(ms.size());
  t.median_ms = at(0.5);
  t.p99_ms = at(0.99);
  t.max_ms = ms.back();
  return t;
}

/// The last `capacity` steps in a ring sized once, so recording a step never allocates.
template <class Plant>
class StepLog {
 public:
  explicit StepLog(std::size_t capacity) { ring_.reserve(std::max<std::size_t>(1, capacity)); }

  void record(const ControlStep<Plant>& step) {
    if (ring_.size() < ring_.capacity()) {
      ring_.push_back(step);
    } else {
      ring_[next_] = step;
      next_ = (next_ + 1) % ring_.size();
    }
  }
  bool empty() const { return ring_.empty(); }
  /// The newest step (the log must not be empty).
  ControlStep<Plant>& newest() { return ring_[(next_ + ring_.size() - 1) % ring_.size()]; }

  /// Oldest first.
  std::vector<ControlStep<Plant>> steps() const {
    std::vector<ControlStep<Plant>> out(ring_.begin() + static_cast<std::ptrdiff_t>(next_), ring_.end());
    out.insert(out.end(), ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(next_));
    return out;
  }

  /// Median, p99 and max step time, skipping the first `skip` steps (e.g. the cold start).
  StepTiming timing(std::size_t skip = 0) const {
    std::vector<double> ms;
    ms.reserve(ring_.size() > skip ? ring_.size() - skip : 0);
    for (std::size_t i = skip; i < ring_.size(); ++i)
      ms.push_back(ring_[(next_ + i) % ring_.size()].step_ms);  // oldest first
    return step_timing(std::move(ms));
  }

 private:
  std::vector<ControlStep<Plant>> ring_;
  std::size_t next_ = 0;  ///< the oldest entry once the ring is full
};

}  // namespace mintime
