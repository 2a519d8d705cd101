#pragma once
// mintime/control/controller.hpp — time-optimal feedback (the paper's FEEDBACKCONTROLSTEP).
//
//   auto problem = mintime::plants::servo_problem(0.0, 1.0, 3);   // bounds, model, 4 nodes
//   mintime::Controller<Servo> controller(problem);                 // ControllerOptions{}
//   for (double t = 0; ; t += 0.005) {                              // 200 Hz
//     auto step = controller.step(measure(), target, t);
//     apply(step.u);                         // always finite and within the control bounds
//   }
//
// Each step: (1) the previous plan is shifted by the time elapsed since the last step
// (expired intervals dropped, the first one shortened); in fixed-grid mode the grid is
// grown back to its size by splitting the longest interval. (2) s_0 and s_n are replaced by
// the measured state and the current target. (3) the NLP is solved warm-started, within the
// step's wall-clock budget (optionally a multi-stage step every k-th sample). (4) u_0 of the
// new plan is returned.
//
// Near the target the time-optimal problem degenerates (T -> 0 leaves the controls free).
// The controller therefore fades in a quadratic control cost (the paper's Section II-C) as
// the scaled distance to the target falls below `regulation_radius`, so the plant settles
// at the target control instead of chattering.
//
// Cold retry: a warm solve that fails outright (infeasible, numerical failure; not a budget
// limit) is retried from the paper's guess with what is left of the step's budget; if that
// runs out, the next steps continue it. Multi-stage steps are not retried.
//
// Re-initialisation policy: after `reinit_after_failures` consecutive failed steps the plan is
// discarded and the next step starts from the paper's initial guess (a cold solve). Such a
// restart runs within restart_budget_seconds (default: the step budget) and, if the budget
// runs out, continues over the following steps; only the first step and steps after an
// explicit reset() get cold_budget_seconds.
//
// Real-time hygiene: after the first warm step, a fixed-grid step allocates nothing in the
// library's code (the plan buffers are reused and swapped, the log is a preallocated ring).
// Ipopt allocates internally on every solve; tests/test_realtime.cpp counts both. A
// multi-stage step changes the grid size and allocates; with Ipopt, a cold retry may too
// (setting its options copies their strings).
//
// Common mistake: calling step() with `now` going backwards; the step is then refused
// (StepStatus::InvalidInput) and the previous control is returned.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "../grids/resize.hpp"
#include "../multistage/multi_stage.hpp"
#include "../solvers/solver.hpp"
#include "plan_shift.hpp"

namespace mintime {

/// Outcome of one controller step.
enum class StepStatus {
  Optimal,          ///< the solve succeeded (or converged within ControllerOptions::inaccurate_plan_tolerance of the verification); u is the first control of the new plan
  EarlyTerminated,  ///< the step budget (wall time or iterations) ran out; u from the interrupted iterate if it nearly satisfies the dynamics, else from the previous shifted plan; the iterate warm-starts the next step
  Fallback,         ///< the solve failed (infeasible, numerical trouble), and so did the cold retry if the budget allowed one; u from the previous shifted plan
  NoPlan,           ///< no usable plan exists yet (the first solves failed); u is the target control
  InvalidInput,     ///< non-finite measurement or target, or time went backwards; the previous u is repeated
};

inline const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Optimal: return "optimal";
    case StepStatus::EarlyTerminated: return "early_terminated";
    case StepStatus::Fallback: return "fallback";
    case StepStatus::NoPlan: return "no_plan";
    case StepStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

template <class Plant>
struct ControllerOptions {
  using Control = ControlOf<Plant>;
  using State = StateOf<Plant>;
  SolverBackend solver = SolverBackend::Ipopt;  ///< which NLP solver runs the steps
  IpoptOptions ipopt = realtime_ipopt();       ///< Ipopt settings of every step (see realtime_ipopt)
  NativeOptions native = realtime_native();    ///< native solver settings of every step
  /// Wall-clock budget of one step's solve. Checked after every Ipopt iteration (~1 ms each
  /// here and a step may overrun by one), so 3 ms keeps the max step under a 5 ms period.
  double step_budget_seconds = 3.0e-3;
  /// Budget of a cold solve (first step, after a reset): no plan exists to fall back on, so
  /// the controller waits for one (call step() once before the loop starts to pay it early).
  double cold_budget_seconds = 1.0;
  int cold_max_iterations = 3000;  ///< iteration cap of a cold solve
  /// Budget of a cold restart inside the loop (after reinit_after_failures failed steps);
  /// negative: the step budget. A restart that runs out of budget is continued by the next
  /// steps like any interrupted solve, so no step overruns its period (a 1 kHz servo's cold
  /// solve takes ~0.8 ms with the native solver, with Ipopt ~20 ms).
  double restart_budget_seconds = -1.0;
  int multi_stage_every = 0;              ///< 0: fixed grid; k > 0: a multi-stage step every k-th step
  MultiStageOptions multi_stage{};        ///< used when multi_stage_every > 0
  /// Sampling period. u_0 is held for one period whatever the plan says, so the first
  /// interval is bounded below by it (Problem::first_interval_min): without that, a switch
  /// inside the period overshoots state bounds (rocket: v = 1.78 instead of 1.7). 0: use the
  /// time elapsed since the previous step.
  double sample_time = 0.0;
  int reinit_after_failures = 3;          ///< consecutive failed steps before a cold restart
  /// A warm-started step whose solve fails (infeasible, numerical failure; not a budget
  /// limit) retries from the paper's guess within the rest of the step's wall time and
  /// iterations. If that cold solve runs out of budget, the next steps continue it like any
  /// interrupted solve. Multi-stage steps are not retried.
  bool cold_retry_on_failure = true;
  /// Consecutive budget-limited steps before a cold restart (they keep improving the plan,
  /// so they are allowed to run much longer than failures).
  int reinit_after_early_terminations = 200;
  /// Largest constraint violation (problem units) of an interrupted iterate whose control is
  /// still applied; otherwise the previous plan, shifted, supplies the control (Fallback).
  double early_termination_max_violation = 1e-3;
  /// Quadratic control cost near the target: weight · β · |u - target_control|², with
  /// β = smoothstep(1 - d / regulation_radius) and d = max_i |x_i - target_i| / state_scale_i
  /// over the fixed target components.
  /// Small on purpose: it only has to pick u among plans of (almost) equal T. A large weight
  /// makes a slow creep with tiny u cheaper than finishing, and the receding horizon then
  /// creeps forever (servo: 0.03 rad short with weight 1).
  Control regulation_weight = Control::Constant(0.01);
  Control target_control = Control::Zero();
  State state_scale = State::Constant(1.0);
  double regulation_radius = 0.05;
  /// Near the target the interval lengths get a floor of β · regulation_min_interval, so
  /// the remaining manoeuvre is a short, gentle regulation instead of a vanishing bang-bang
  /// pulse that a sampled loop cannot follow (the "conventional" cost of Section II-C).
  double regulation_min_interval = 0.02;
  /// A converged plan that misses the independent verification (Status::SolvedInaccurate)
  /// is still applied if its re-simulated target error and bound excess stay below this (in
  /// problem units): the loop corrects errors of this size at the next step, while treating
  /// the plan as a failure would drop to the fallback and then to cold restarts (the servo's
  /// RK5 x 10 NLP misses the 1e-4 bound check by ~3e-4 rad/s on long moves).
  double inaccurate_plan_tolerance = 1e-2;
  /// Steps kept in log(); older ones are overwritten (the log never grows after set-up).
  std::size_t log_capacity = std::size_t(1) << 15;

  static IpoptOptions realtime_ipopt() {
    IpoptOptions o;
    o.max_iterations = 100;
    o.tolerance = 1e-6;
    o.constraint_tolerance = 1e-6;
    return o;
  }
  static NativeOptions realtime_native() {
    NativeOptions o;
    o.max_iterations = 100;
    o.tolerance = 1e-6;
    o.constraint_tolerance = 1e-6;
    // Below the tolerance: a warm start whose active set did not change converges in its
    // first iteration (a barrier at the tolerance itself costs a second one every step).
    o.warm_start_mu_init = 1e-7;
    return o;
  }
};

template <class Plant>
struct ControlStep {
  ControlOf<Plant> u = ControlOf<Plant>::Zero();
  StepStatus status = StepStatus::NoPlan;
  Status solver_status = Status::SolverError;  ///< status of this step's NLP solve (of the cold retry, if one ran)
  int iterations = 0;               ///< NLP iterations of the step, the cold retry's included
  bool cold_retry = false;          ///< the warm solve failed and a cold solve was tried within the step
  int nodes = 0;                    ///< nodes of the plan after this step
  double T = 0.0;                   ///< remaining time of the plan after this step
  double step_ms = 0.0;             ///< wall time of the whole step
};

/// Step-time statistics over a controller's log (milliseconds).
struct StepTiming {
  int steps = 0;
  double median_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
};

template <class Plant>
class Controller {
 public:
  using State = StateOf<Plant>;
  using Control = ControlOf<Plant>;

  /// `problem` gives the model, bounds, integrator and the grid size; its start and target
  /// are replaced at every step.
  explicit Controller(Problem<Plant> problem, ControllerOptions<Plant> options = {})
      : problem_(std::move(problem)), options_(std::move(options)), solver_(with_budget(options_)),
        multi_stage_(with_budget(options_), options_.multi_stage), intervals_(problem_.intervals),
        base_interval_min_(problem_.interval_min) {
    log_.reserve(std::max<std::size_t>(1, options_.log_capacity));
    for (auto* buffer : {&plan_, &warm_, &shifted_, &result_}) clear_keeping_capacity(*buffer);  // sizes the messages
  }

  const Solution<Plant>& plan() const { return plan_; }
  const Problem<Plant>& problem() const { return problem_; }
  /// The last log_capacity steps (nodes, T, status, timing), oldest first.
  std::vector<ControlStep<Plant>> log() const {
    std::vector<ControlStep<Plant>> out(log_.begin() + static_cast<std::ptrdiff_t>(log_next_), log_.end());
    out.insert(out.end(), log_.begin(), log_.begin() + static_cast<std::ptrdiff_t>(log_next_));
    return out;
  }

  /// Median, p99 and max step time, skipping the first `skip` steps (e.g. the cold start).
  StepTiming timing(std::size_t skip = 0) const {
    StepTiming t;
    const std::vector<ControlStep<Plant>> steps = log();
    if (steps.size() <= skip) return t;
    std::vector<double> ms;
    ms.reserve(steps.size() - skip);
    for (std::size_t i = skip; i < steps.size(); ++i) ms.push_back(steps[i].step_ms);
    std::sort(ms.begin(), ms.end());
    auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1) + 0.5)]; };
    t.steps = static_cast<int>(ms.size());
    t.median_ms = at(0.5);
    t.p99_ms = at(0.99);
    t.max_ms = ms.back();
    return t;
  }

  /// Forgets the plan: the next step solves from the paper's initial guess.
  void reset() {
    clear_keeping_capacity(plan_);  // the buffers are kept for reuse
    clear_keeping_capacity(warm_);
    has_plan_ = false;
    restarting_ = false;
    failures_ = early_ = 0;
  }

  ControlStep<Plant> step(const State& measured, const State& target, double now) {
    const auto t0 = std::chrono::steady_clock::now();
    ControlStep<Plant> out;
    out.u = last_u_;
    auto finish = [&](StepStatus status) {
      out.status = status;
      if (!out.u.allFinite()) out.u = safe_target_control();
      out.u = out.u.cwiseMax(problem_.control_lower).cwiseMin(problem_.control_upper);
      last_u_ = out.u;
      out.nodes = has_plan_ ? plan_.nodes() : 0;
      out.T = has_plan_ ? plan_.T : 0.0;
      out.step_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      record(out);
      return out;
    };

    bool target_ok = true;
    for (int i = 0; i < Plant::nx; ++i)
      if (!problem_.target_free[static_cast<std::size_t>(i)] && !std::isfinite(target[i])) target_ok = false;
    if (!measured.allFinite() || !target_ok || !std::isfinite(now) || (started_ && now < last_time_)) {
      if (!started_) out.u = safe_target_control();
      return finish(StepStatus::InvalidInput);
    }
    const double elapsed = started_ ? now - last_time_ : 0.0;
    started_ = true;
    last_time_ = now;

    // (1) shift the previous plan and the warm start, (2) new start and target.
    auto shift = [&](Solution<Plant>& plan) {
      shift_plan(plan, elapsed);
      plan.s.front() = measured;
      for (int i = 0; i < Plant::nx; ++i)
        if (!problem_.target_free[static_cast<std::size_t>(i)]) plan.s.back()[i] = target[i];
      if (options_.multi_stage_every == 0)
        while (plan.intervals() < intervals_) grow_in_place(plan);
    };
    // Copy-assignment reuses shifted_'s buffers: no allocation once they have held a plan.
    Solution<Plant>& shifted = shifted_;
    if (has_plan_) {
      shifted = plan_;
      shift(shifted);
      shift(warm_);
    }
    problem_.start = measured.cwiseMax(problem_.state_lower).cwiseMin(problem_.state_upper);
    problem_.target = target;
    problem_.intervals = has_plan_ ? warm_.intervals() : intervals_;
    // The floor applies to warm steps only: a cold solve from the paper's guess with a long
    // first interval lands in poor local minima (Van der Pol: T = 6.3 s instead of 1.8 s).
    problem_.first_interval_min = !has_plan_ ? 0.0 : options_.sample_time > 0.0 ? options_.sample_time : elapsed;
    update_regulation(measured, target);

    // (3) solve.
    ++steps_;
    Solution<Plant>& sol = result_;
    const bool multi = options_.multi_stage_every > 0 && has_plan_ && steps_ % options_.multi_stage_every == 0;
    if (multi) {
      sol = multi_stage_.step(problem_, warm_);
    } else if (has_plan_) {
      solver_.solve_into(problem_, &warm_, sol);
      // A failed warm start sits in the basin of a plan that no longer fits (see
      // cold_retry_on_failure). The retry needs room for a few iterations at the warm
      // solve's pace, and drops the first-interval floor like every cold solve (with the
      // floor the stress suite's servo loop had no-plan steps and 2 ms steps).
      const double left = options_.step_budget_seconds - seconds_since(t0);
      const double per_iteration = 1e-3 * sol.solve_ms / std::max(1, sol.iterations);
      const int iterations_left = step_iterations() - sol.iterations;
      if (options_.cold_retry_on_failure && is_failure(sol.status) && left > 3.0 * per_iteration &&
          iterations_left > 0) {
        out.cold_retry = true;
        problem_.first_interval_min = 0.0;
        const int warm_iterations = sol.iterations;
        cold_solve(left, iterations_left, sol);
        sol.iterations += warm_iterations;
      }
    } else {
      const double budget = !restarting_ ? options_.cold_budget_seconds
                            : options_.restart_budget_seconds < 0.0 ? options_.step_budget_seconds
                                                                    : options_.restart_budget_seconds;
      restarting_ = false;
      cold_solve(budget, options_.cold_max_iterations, sol);
    }
    out.solver_status = sol.status;
    out.iterations = sol.iterations;

    // (4) the control to apply.
    const bool close_enough = sol.status == Status::SolvedInaccurate && sol.verification.performed &&
                              sol.verification.target_error <= options_.inaccurate_plan_tolerance &&
                              sol.verification.bound_violation <= options_.inaccurate_plan_tolerance;
    if ((is_success(sol.status) || close_enough) && !sol.u.empty() && sol.u.front().allFinite()) {
      std::swap(plan_, sol);  // swaps the buffers; result_ is refilled by the next solve
      warm_ = plan_;
      has_plan_ = true;
      failures_ = early_ = 0;
      out.u = plan_.u.front();
      return finish(StepStatus::Optimal);
    }
    const bool budget_hit = sol.status == Status::TimeLimit || sol.status == Status::MaxIterations;
    if (budget_hit && !sol.u.empty() && sol.u.front().allFinite() && !sol.primal.empty() &&
        sol.intervals() == problem_.intervals && (has_plan_ || early_ + 1 < options_.reinit_after_early_terminations)) {
      // The budget ran out mid-solve. The interrupted iterate warm-starts the next step, so
      // the solve continues where it stopped. Its control is applied only if it nearly
      // satisfies the dynamics: interior-point iterates far from feasibility can ask for full
      // thrust the wrong way. Otherwise the previous plan, shifted, keeps supplying it.
      ++early_;
      const bool usable = sol.max_violation <= options_.early_termination_max_violation;
      if (usable || !has_plan_) {
        plan_ = sol;
      } else {
        std::swap(plan_, shifted);
      }
      std::swap(warm_, sol);
      has_plan_ = true;
      out.u = (usable || plan_.T > 0.0) ? plan_.u.front() : safe_target_control();
      if (early_ >= options_.reinit_after_early_terminations) restart();
      return finish(StepStatus::EarlyTerminated);
    }
    ++failures_;
    if (has_plan_) {
      std::swap(plan_, shifted);  // keep following the previous plan
      warm_ = plan_;
      // A plan that has run out says nothing about what to do now: hold the target control.
      out.u = plan_.T > 0.0 ? plan_.u.front() : safe_target_control();
    } else {
      out.u = safe_target_control();
    }
    const StepStatus status = has_plan_ ? StepStatus::Fallback : StepStatus::NoPlan;
    if (failures_ >= options_.reinit_after_failures) restart();
    return finish(status);
  }

 private:
  /// A reset inside the loop: the next cold solve gets the restart budget.
  void restart() {
    reset();
    restarting_ = true;
  }

  void cold_solve(double budget_seconds, int max_iterations, Solution<Plant>& sol) {
    solver_.set_budget(budget_seconds, max_iterations);
    solver_.solve_into(problem_, nullptr, sol);
    solver_.set_options(with_budget(options_));  // the cold path may allocate
  }

  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// The iteration cap of a warm step's solve.
  int step_iterations() const {
    return options_.solver == SolverBackend::Native ? options_.native.max_iterations : options_.ipopt.max_iterations;
  }

  /// The solve ended without a usable result for a reason other than its budget.
  static bool is_failure(Status s) {
    return s == Status::Infeasible || s == Status::NumericalFailure || s == Status::EvaluationError || s == Status::SolverError;
  }

  static SolverOptions with_budget(const ControllerOptions<Plant>& o) {
    SolverOptions s;
    s.backend = o.solver;
    s.ipopt = o.ipopt;
    s.native = o.native;
    s.ipopt.max_wall_seconds = std::min(s.ipopt.max_wall_seconds, o.step_budget_seconds);
    s.native.max_wall_seconds = std::min(s.native.max_wall_seconds, o.step_budget_seconds);
    return s;
  }


  void record(const ControlStep<Plant>& step) {
    if (log_.size() < log_.capacity()) {
      log_.push_back(step);
    } else {
      log_[log_next_] = step;
      log_next_ = (log_next_ + 1) % log_.size();
    }
  }

  Control safe_target_control() const {
    return options_.target_control.cwiseMax(problem_.control_lower).cwiseMin(problem_.control_upper);
  }

  void update_regulation(const State& x, const State& target) {
    double d = 0.0;
    for (int i = 0; i < Plant::nx; ++i)
      if (!problem_.target_free[static_cast<std::size_t>(i)])
        d = std::max(d, std::abs(x[i] - target[i]) / options_.state_scale[i]);
    const double s = std::clamp(1.0 - d / options_.regulation_radius, 0.0, 1.0);
    const double beta = s * s * (3.0 - 2.0 * s);  // smoothstep: the switch is C1 in the state
    problem_.control_weight = beta * options_.regulation_weight;
    problem_.control_reference = options_.target_control;
    problem_.interval_min = std::min(std::max(base_interval_min_, beta * options_.regulation_min_interval), problem_.interval_max);
  }

  Problem<Plant> problem_;
  ControllerOptions<Plant> options_;
  Solver<Plant> solver_;
  MultiStageSolver<Plant> multi_stage_;
  int intervals_;
  double base_interval_min_;
  Solution<Plant> plan_;  ///< the plan whose first control is applied (shifted every step)
  Solution<Plant> warm_;  ///< the next warm start: the plan, or an interrupted iterate
  Solution<Plant> shifted_;  ///< the previous plan shifted to now (the fallback)
  Solution<Plant> result_;   ///< this step's solve
  bool has_plan_ = false;
  bool restarting_ = false;  ///< the next cold solve is a restart inside the loop
  bool started_ = false;
  double last_time_ = 0.0;
  Control last_u_ = Control::Zero();
  int failures_ = 0;
  int early_ = 0;
  long steps_ = 0;
  std::vector<ControlStep<Plant>> log_;  ///< ring buffer of log_capacity steps
  std::size_t log_next_ = 0;             ///< oldest entry once the ring is full
};

}  // namespace mintime
