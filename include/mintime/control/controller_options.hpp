#pragma once
// mintime/control/controller_options.hpp — how the closed-loop controller spends its steps.
//
//   mintime::ControllerOptions<Servo> options(mintime::SolverBackend::Native);  // real-time settings
//   options.sample_time = 1e-3;                // a 1 kHz loop
//   options.budgets.step_seconds = 0.8e-3;     // each step's solve within 80% of the period
//   options.solver.max_iterations = 8;         // or an iteration budget: deterministic steps
//   options.regulation.state_scale << 1.0, 5.0;
//   mintime::Controller<Servo> controller(problem, options);
//   // a bad field: every step returns StepStatus::InvalidOptions, controller.options_error() names it
//   if (std::string e = mintime::validate(options); !e.empty()) std::cerr << e << "\n";
//   // e.g. "budgets.step_seconds must be positive (got -1)"
//
// The fields come in groups: `budgets` (how long a solve may take), `restart` (what a step's
// outcome counts as, and when the plan is dropped: restart_policy.hpp), `regulation` (the
// control cost near the target: regulation.hpp), `multi_stage` (the paper's grid search in the
// loop) and `real_time` (real-time iteration: real_time_iteration.hpp); the solver, the
// sampling period and the log's size stand alone.

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include "../model.hpp"
#include "../multistage/multi_stage_options.hpp"
#include "../solvers/solver_options.hpp"

namespace mintime {

template <class Plant>
struct ControllerOptions {
  using Control = ControlOf<Plant>;
  using State = StateOf<Plant>;
  /// The real-time settings (realtime_solver) of `backend`, or of default_backend().
  ControllerOptions() : ControllerOptions(default_backend()) {}
  explicit ControllerOptions(SolverBackend backend) : solver(realtime_solver(backend)) {}

  /// The NLP solver of every step; its wall-clock budget is capped by budgets.step_seconds.
  SolverOptions solver;
  /// Sampling period. u_0 is held for one period whatever the plan says, so the first
  /// interval is bounded below by it (Problem::first_interval_min): without that, a switch
  /// inside the period overshoots state bounds (rocket: v = 1.78 instead of 1.7). 0: use the
  /// time elapsed since the previous step.
  double sample_time = 0.0;

  /// Wall-clock and iteration budgets of the solves.
  struct BudgetOptions {
    /// Wall-clock budget of one step's solve. Ipopt checks it after every iteration and may
    /// overrun by one, so the default leaves a 200 Hz period room for one more.
    double step_seconds = 3.0e-3;
    /// Budget of a cold solve (first step, after a reset): no plan exists to fall back on, so
    /// the controller waits for one (call step() once before the loop starts to pay it early).
    double cold_seconds = 1.0;
    int cold_max_iterations = 3000;  ///< iteration cap of a cold solve
    /// Budget of a cold restart inside the loop (after restart.after_failures failed steps);
    /// unset: the step budget. A restart that runs out of budget is continued by the next
    /// steps like any interrupted solve, so no step overruns its period even when a cold solve
    /// takes longer than one.
    std::optional<double> restart_seconds;
  };
  BudgetOptions budgets;

  /// Which results are applied, and when the plan is dropped for a cold solve
  /// (RestartPolicy, restart_policy.hpp).
  struct RestartOptions {
    int after_failures = 3;  ///< consecutive failed steps before a cold restart
    /// A warm-started step whose solve fails (infeasible, numerical failure; not a budget
    /// limit) retries from the paper's guess within the rest of the step's wall time and
    /// iterations. If that cold solve runs out of budget, the next steps continue it like any
    /// interrupted solve. Multi-stage steps are not retried.
    bool cold_retry_on_failure = true;
    /// Consecutive budget-limited steps before a cold restart (they keep improving the plan,
    /// so they are allowed to run much longer than failures).
    int after_early_terminations = 200;
    /// Budget-limited warm steps, with no converged one between them (real-time iterations do
    /// not count), whose iterate was too infeasible to apply (see
    /// early_termination_max_violation: the loop runs open on the previous plan) before a cold
    /// restart. Such a continuation is stuck: from an iterate pinned at bounds that the new
    /// optimum leaves, it takes fraction-to-boundary steps of 1e-4 (the servo at 10 kHz, past
    /// a switch under model mismatch: 200 steps, 20 ms without feedback). The continuation of
    /// a cold solve does not count: its first iterates are infeasible by nature.
    int after_stalled_steps = 3;
    /// Largest constraint violation (problem units) of an interrupted iterate whose control is
    /// still applied; otherwise the previous plan, shifted, supplies the control (Fallback).
    double early_termination_max_violation = 1e-3;
    /// A converged plan that misses the independent verification (Status::SolvedInaccurate)
    /// is still applied if its re-simulated target error and bound excess stay below this (in
    /// problem units): the loop corrects errors of this size at the next step, while treating
    /// the plan as a failure would drop to the fallback and then to cold restarts (the servo's
    /// RK5 x 10 NLP misses the 1e-4 bound check by ~3e-4 rad/s on long moves).
    double inaccurate_plan_tolerance = 1e-2;
  };
  RestartOptions restart;

  /// Quadratic control cost near the target (Regulation, regulation.hpp):
  /// weight · β · |u - target_control|², with β = smoothstep(1 - d / radius) and
  /// d = max_i |x_i - target_i| / state_scale_i over the fixed target components.
  struct RegulationOptions {
    /// Small on purpose: it only has to pick u among plans of (almost) equal T. A large weight
    /// makes a slow creep with tiny u cheaper than finishing, and the receding horizon then
    /// creeps forever (servo: 0.03 rad short with weight 1). Too small a weight, radius or
    /// interval floor lets plants of high relative degree chatter around the target on
    /// measurement noise. The defaults settle the paper's plants and all resting plants of the
    /// zoo but the undamped two-mass spring, which needs 0.3 within 0.3 and a 0.1 s floor
    /// (ZooProblem::regulation); larger values slow the servo's final approach by ~0.3 s.
    Control weight = Control::Constant(0.1);
    /// The control the regulation pulls towards, also what a step without any plan applies.
    /// NaN (the default): the control that holds the plant at rest at the current target
    /// (holding_control.hpp; the least-squares one where none does, as for a car).
    Control target_control = Control::Constant(std::numeric_limits<double>::quiet_NaN());
    /// Per component, the distance that counts as one (infinity: the component does not count).
    State state_scale = State::Constant(1.0);
    double radius = 0.2;  ///< scaled distance to the target below which the regulation fades in
    /// Near the target the interval lengths get a floor of β · min_interval, so the remaining
    /// manoeuvre is a short, gentle regulation instead of a vanishing bang-bang pulse that a
    /// sampled loop cannot follow (the "conventional" cost of Section II-C).
    double min_interval = 0.05;
  };
  RegulationOptions regulation;

  /// The paper's MULTISTAGESTEP inside the loop: the grid size follows the manoeuvre.
  struct MultiStageStepOptions {
    int every = 0;  ///< 0: fixed grid; k > 0: a multi-stage step every k-th step
    /// The multi-stage step runs on a worker thread of its own (background_search.hpp) and its
    /// grid is adopted at the first step after it finishes; the step that starts it solves on
    /// the current grid as usual, so the step budget holds. false: the k-th step itself runs
    /// the multi-stage step (two or three solves in one step). Falls back to false where two
    /// solves may not run at once (Ipopt whose MUMPS calls are not serialised).
    bool in_background = true;
    MultiStageOptions search{};  ///< the search itself; used when every > 0
  };
  MultiStageStepOptions multi_stage;

  /// Real-time iteration (as acados' RTI), native solver and sample_time > 0 only (otherwise
  /// every step is a full warm solve): after each step, prepare() poses the problem at the
  /// state predicted one sample ahead, runs preparation_iterations warm iterations there and
  /// factorises the Newton system; the next step's feedback moves it to the measured state
  /// and takes that one step (no integration: a back-substitution). A full warm solve runs
  /// instead at a new target, a late or early sample (by more than a quarter period), after
  /// set_plant(), and whenever the last preparation degraded (multi-stage steps are posed and
  /// their grids adopted at full steps only): its solve failed, its point violates the
  /// constraints by more than max_violation, its feedback step was cut below min_step by a
  /// bound, or (every verify_every preparations) its verification missed by more than
  /// restart.inaccurate_plan_tolerance.
  struct RealTimeOptions {
    bool enabled = false;
    int preparation_iterations =
        0;                  ///< warm iterations before the factorisation (0: one Newton step per sample)
    double min_step = 0.5;  ///< a shorter feedback step (cut at a bound) asks for a full solve next
    /// Largest constraint violation (problem units) of a prepared point. The feedback's Newton
    /// step removes a defect to first order, so this may exceed
    /// restart.early_termination_max_violation, which judges a point applied as it is. Where
    /// every interval sits at its floor (near the target), each shift leaves a defect of one
    /// sample's change of state: 1.6e-3 rad/s for the servo at 10 kHz, ten times that at
    /// 1 kHz; with 1e-3 each such sample was a full solve.
    double max_violation = 1e-2;
    int verify_every = 10;  ///< re-simulate every k-th prepared point (0: never)
  };
  RealTimeOptions real_time;

  /// Steps kept in log(); older ones are overwritten (the log never grows after set-up).
  /// 0 keeps one; at most max_log_capacity (about 7 minutes at 10 kHz), which bounds the
  /// memory the constructor reserves.
  std::size_t log_capacity = std::size_t(1) << 15;
  static constexpr std::size_t max_log_capacity = std::size_t(1) << 22;

  /// Looser tolerances and a short iteration cap: each step refines the previous plan.
  static SolverOptions realtime_solver(SolverBackend backend) {
    SolverOptions o(backend);
    o.max_iterations = 100;
    o.tolerance = 1e-6;
    o.constraint_tolerance = 1e-6;
    // Below the tolerance: a native warm start whose active set did not change converges in
    // its first iteration (a barrier at the tolerance itself costs a second one every step).
    if (backend == SolverBackend::Native) o.warm_start_mu_init = 1e-7;
    return o;
  }
};

/// Empty if `o` is usable, otherwise one message naming the first bad field as group.field
/// (the solver's options and the multi-stage search's included). NaN fails every rule;
/// infinity passes where it means "no limit".
template <class Plant>
std::string validate(const ControllerOptions<Plant>& o) {
  using detail::option_error;
  if (std::string e = validate(o.solver); !e.empty()) return "solver." + e;
  auto finite_at_least = [](double v, double low) { return std::isfinite(v) && v >= low; };
  if (!finite_at_least(o.sample_time, 0.0))
    return option_error("sample_time", "must be finite and >= 0", o.sample_time);

  const auto& b = o.budgets;
  if (!(b.step_seconds > 0.0))
    return option_error("budgets.step_seconds", "must be positive", b.step_seconds);
  if (!(b.cold_seconds > 0.0))
    return option_error("budgets.cold_seconds", "must be positive", b.cold_seconds);
  if (b.cold_max_iterations < 1)
    return option_error("budgets.cold_max_iterations", "must be >= 1", b.cold_max_iterations);
  if (b.restart_seconds && !(*b.restart_seconds > 0.0))
    return option_error("budgets.restart_seconds", "must be positive when set", *b.restart_seconds);

  const auto& r = o.restart;
  if (r.after_failures < 1) return option_error("restart.after_failures", "must be >= 1", r.after_failures);
  if (r.after_early_terminations < 1)
    return option_error("restart.after_early_terminations", "must be >= 1", r.after_early_terminations);
  if (r.after_stalled_steps < 1)
    return option_error("restart.after_stalled_steps", "must be >= 1", r.after_stalled_steps);
  if (!(r.early_termination_max_violation >= 0.0))
    return option_error("restart.early_termination_max_violation", "must be >= 0",
                        r.early_termination_max_violation);
  if (!(r.inaccurate_plan_tolerance >= 0.0))
    return option_error("restart.inaccurate_plan_tolerance", "must be >= 0", r.inaccurate_plan_tolerance);

  const auto& g = o.regulation;
  for (int c = 0; c < Plant::nu; ++c)
    if (!finite_at_least(g.weight[c], 0.0))
      return option_error("regulation.weight", "must be finite and >= 0 in every component", g.weight[c]);
  if (!g.target_control.allFinite() && !g.target_control.array().isNaN().all())
    return "regulation.target_control must be finite in every component, or NaN in all (the holding control)";
  for (int i = 0; i < Plant::nx; ++i)  // infinity: the component does not count in the distance
    if (!(g.state_scale[i] > 0.0))
      return option_error("regulation.state_scale", "must be positive in every component", g.state_scale[i]);
  if (!(g.radius > 0.0)) return option_error("regulation.radius", "must be positive", g.radius);
  if (!finite_at_least(g.min_interval, 0.0))
    return option_error("regulation.min_interval", "must be finite and >= 0", g.min_interval);

  const auto& m = o.multi_stage;
  if (m.every < 0) return option_error("multi_stage.every", "must be >= 0", m.every);
  if (m.every > 0)
    if (std::string e = validate(m.search); !e.empty()) return "multi_stage.search." + e;

  const auto& t = o.real_time;
  if (t.preparation_iterations < 0)
    return option_error("real_time.preparation_iterations", "must be >= 0", t.preparation_iterations);
  if (!(t.min_step >= 0.0 && t.min_step <= 1.0))
    return option_error("real_time.min_step", "must lie in [0, 1]", t.min_step);
  if (!(t.max_violation >= 0.0))
    return option_error("real_time.max_violation", "must be >= 0", t.max_violation);
  if (t.verify_every < 0) return option_error("real_time.verify_every", "must be >= 0", t.verify_every);

  if (o.log_capacity > o.max_log_capacity)
    return "log_capacity must be at most max_log_capacity = " + std::to_string(o.max_log_capacity) +
           " (got " + std::to_string(o.log_capacity) + ")";
  return {};
}

}  // namespace mintime
