#pragma once
// examples/common/closed_loop_report.hpp — how the examples judge and present a closed-loop
// run (mintime::simulate_closed_loop): per target whether it was reached, the controller's
// step timing and statuses, as a readable summary or as one JSON object.
//
//   const auto log = mintime::simulate_closed_loop(plant, controller, x0, targets, sim);
//   const auto summary = examples::summarize(info, log, targets, problem, controller_options, sim,
//                                            controller.timing(), controller.timing(1));
//   examples::print_closed_loop(std::cout, info, summary);   // or closed_loop_json(...)
//
// A target counts as reached when every fixed (not target_free) component of the true plant
// state is within `tolerance` of it at the last sample before the next target is commanded
// (the last sample of the run for the last target). The targets of the paper's examples
// are all at rest, so this includes |velocity| < tolerance.

#include <mintime/mintime.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "example_info.hpp"
#include "json.hpp"
#include "report.hpp"

namespace examples {

/// How one commanded target went.
struct TargetOutcome {
  double commanded_at = 0.0;    ///< first sample at which the controller saw it
  std::vector<double> target;   ///< the commanded state, NaN for free components
  double checked_at = std::numeric_limits<double>::quiet_NaN();  ///< the sample it is judged at
  std::vector<double> state;    ///< true plant state at checked_at
  double error = std::numeric_limits<double>::quiet_NaN();       ///< max |x_i - target_i| over fixed i
  bool reached = false;         ///< error < tolerance
  /// Time from commanded_at to the first sample from which the state stays within
  /// tolerance up to checked_at (NaN if not reached).
  double settle_time = std::numeric_limits<double>::quiet_NaN();
};

/// An example-specific figure, e.g. the rocket's largest velocity.
struct ExtraValue {
  std::string key;    ///< JSON member name
  std::string label;  ///< for the summary
  double value;
  std::string unit;   ///< appended in the summary
};

struct ClosedLoopSummary {
  std::string description;  ///< one line: the scenario
  std::string controller;   ///< one line: the controller's grid, integrator, budgets
  std::string solver;       ///< "ipopt" or "native"
  int threads = 1;          ///< evaluation threads of the controller's solver (after clamping)
  std::string plant;        ///< one line: the simulated plant's integration and duration
  std::vector<TargetOutcome> targets;
  int targets_reached = 0;
  double tolerance = 1e-2;
  int steps = 0;
  double sample_time = 0.0, duration = 0.0, step_budget_ms = 0.0;
  /// Wall time of the controller's steps over the whole run, the first (cold) one included.
  double step_ms_median = 0.0, step_ms_p99 = 0.0, step_ms_max = 0.0;
  double first_step_ms = 0.0;            ///< the cold initialisation (no plan yet)
  double step_ms_max_after_first = 0.0;  ///< the worst warm-started step
  int steps_over_sample_time = 0;        ///< steps that took longer than the sampling period
  /// Steps per StepStatus (every status, zeros included, in declaration order).
  std::vector<std::pair<std::string, int>> status_counts;
  std::vector<double> final_state;       ///< true state at the last sample
  std::vector<double> state_min, state_max;  ///< of the true state over the run
  /// Largest violation of the problem's state bounds by the true state (0: none).
  double max_bound_violation = 0.0;
  std::vector<double> measurement_noise;  ///< standard deviation per state (zeros: none)
  std::vector<std::string> state_names;  ///< for the summary
  std::vector<ExtraValue> extras;

  bool all_reached() const { return !targets.empty() && targets_reached == static_cast<int>(targets.size()); }
};

/// Judges a closed-loop log (see the file comment). `problem` and `controller` are what the
/// controller was built from, `simulation` the simulator's settings; the step timing is the
/// controller's own (Controller::timing), over every step and after the first.
template <class Plant>
ClosedLoopSummary summarize(const ExampleInfo& info, const mintime::ClosedLoopLog<Plant>& log,
                            const std::vector<mintime::TargetCommand<Plant>>& targets,
                            const mintime::Problem<Plant>& problem, const mintime::ControllerOptions<Plant>& controller,
                            const mintime::ClosedLoopOptions<Plant>& simulation, const mintime::StepTiming& all_steps,
                            const mintime::StepTiming& after_first, double tolerance = 1e-2) {
  using detail::format;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ClosedLoopSummary s;
  s.tolerance = tolerance;
  s.steps = static_cast<int>(log.size());
  s.sample_time = simulation.sample_time;
  s.duration = simulation.duration;
  s.step_budget_ms = controller.step_budget_seconds * 1e3;
  s.solver = mintime::to_string(controller.solver.backend);
  s.threads = mintime::effective_threads(controller.solver.threads);
  s.measurement_noise = to_vector(simulation.measurement_noise);
  for (const auto& c : info.states) s.state_names.push_back(c.name);
  s.controller = std::string(mintime::to_string(problem.grid)) + " grid, " + std::to_string(problem.nodes()) + " nodes, " +
                 mintime::to_string(problem.integrator) + " x " + std::to_string(problem.substeps) + " substeps, " +
                 std::to_string(problem.interior_checks) + " interior checks, " + mintime::to_string(controller.solver.backend) +
                 " solver; step budget " +
                 format("%.4g", s.step_budget_ms) + " ms, cold solve budget " +
                 format("%.4g", controller.cold_budget_seconds * 1e3) + " ms";
  s.plant = std::string(mintime::to_string(simulation.integrator)) + " x " + std::to_string(simulation.substeps) +
            " substeps per " + format("%.4g", simulation.sample_time * 1e3) + " ms sample (" +
            format("%.4g", 1.0 / simulation.sample_time) + " Hz), " + format("%.4g", simulation.duration) + " s, " +
            std::to_string(s.steps) + " steps";
  if (!simulation.measurement_noise.isZero()) {
    s.plant += ", measurement noise (std)";
    for (int i = 0; i < Plant::nx; ++i) s.plant += " " + format("%.3g", simulation.measurement_noise[i]);
  }

  const auto fixed = [&](int i) { return !problem.target_free[static_cast<std::size_t>(i)]; };
  const auto error = [&](const mintime::StateOf<Plant>& x, const mintime::StateOf<Plant>& target) {
    double e = 0.0;
    for (int i = 0; i < Plant::nx; ++i)
      if (fixed(i)) e = std::max(e, std::abs(x[i] - target[i]));
    return e;
  };

  // Which command each sample saw: the same rule as simulate_closed_loop (the first target
  // applies from the start, later ones from the first sample at or after their time).
  std::vector<int> active(log.size(), 0);
  {
    std::size_t next = 0;
    int current = 0;
    for (std::size_t k = 0; k < log.size(); ++k) {
      while (next < targets.size() && targets[next].time <= log[k].t + 1e-12) current = static_cast<int>(next++);
      active[k] = current;
    }
  }
  for (std::size_t j = 0; j < targets.size(); ++j) {
    TargetOutcome o;
    o.commanded_at = targets[j].time;
    for (int i = 0; i < Plant::nx; ++i) o.target.push_back(fixed(i) ? targets[j].target[i] : nan);
    std::size_t first = log.size(), last = log.size();
    for (std::size_t k = 0; k < log.size(); ++k)
      if (active[k] == static_cast<int>(j)) {
        if (first == log.size()) first = k;
        last = k;
      }
    if (last < log.size()) {
      o.commanded_at = log[first].t;
      o.checked_at = log[last].t;
      o.state = to_vector(log[last].x);
      o.error = error(log[last].x, targets[j].target);
      o.reached = o.error < tolerance;
      if (o.reached) {
        std::size_t k = last;
        while (k > first && error(log[k - 1].x, targets[j].target) < tolerance) --k;
        o.settle_time = log[k].t - o.commanded_at;
      }
    }
    s.targets_reached += o.reached ? 1 : 0;
    s.targets.push_back(o);
  }

  s.step_ms_median = all_steps.median_ms;
  s.step_ms_p99 = all_steps.p99_ms;
  s.step_ms_max = all_steps.max_ms;
  s.step_ms_max_after_first = after_first.steps > 0 ? after_first.max_ms : nan;
  if (!log.empty()) s.first_step_ms = log.front().step.step_ms;
  s.steps_over_sample_time = static_cast<int>(std::count_if(
      log.begin(), log.end(), [&](const auto& sample) { return sample.step.step_ms > simulation.sample_time * 1e3; }));

  using mintime::StepStatus;
  for (const StepStatus status : {StepStatus::Optimal, StepStatus::EarlyTerminated, StepStatus::Fallback,
                                  StepStatus::NoPlan, StepStatus::InvalidInput})
    s.status_counts.emplace_back(mintime::to_string(status), 0);
  for (const auto& sample : log) {
    const std::string name = mintime::to_string(sample.step.status);
    auto it = std::find_if(s.status_counts.begin(), s.status_counts.end(), [&](const auto& c) { return c.first == name; });
    if (it == s.status_counts.end()) it = s.status_counts.insert(s.status_counts.end(), {name, 0});
    ++it->second;
  }

  if (!log.empty()) {
    s.final_state = to_vector(log.back().x);
    s.state_min = s.state_max = s.final_state;
  }
  for (const auto& sample : log)
    for (int i = 0; i < Plant::nx; ++i) {
      const auto n = static_cast<std::size_t>(i);
      s.state_min[n] = std::min(s.state_min[n], sample.x[i]);
      s.state_max[n] = std::max(s.state_max[n], sample.x[i]);
      s.max_bound_violation = std::max({s.max_bound_violation, problem.state_lower[i] - sample.x[i],
                                        sample.x[i] - problem.state_upper[i]});
    }
  return s;
}

namespace detail {

/// "x = 2, x' = 0" (free components: "m free").
inline std::string describe_state(const std::vector<std::string>& names, const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string name = i < names.size() ? names[i] : "x" + std::to_string(i);
    out += (i ? ", " : "") + (std::isnan(values[i]) ? name + " free" : name + " = " + format("%.6g", values[i]));
  }
  return out;
}

}  // namespace detail

inline void print_closed_loop(std::ostream& out, const ExampleInfo& info, const ClosedLoopSummary& s) {
  using detail::format;
  out << info.title << ", closed loop\n" << s.description << "\n"
      << "controller  " << s.controller << "\n"
      << "plant       " << s.plant << "\n\n";
  for (std::size_t j = 0; j < s.targets.size(); ++j) {
    const TargetOutcome& o = s.targets[j];
    out << "target " << j + 1 << "  " << detail::describe_state(s.state_names, o.target) << "  (from t = "
        << format("%.3f", o.commanded_at) << " s): ";
    if (std::isnan(o.checked_at)) {
      out << "NOT REACHED (never active)\n";
      continue;
    }
    out << (o.reached ? "reached" : "NOT REACHED") << ", error " << format("%.2e", o.error) << " at t = "
        << format("%.3f", o.checked_at) << " s";
    if (o.reached) out << ", within " << format("%g", s.tolerance) << " after " << format("%.3f", o.settle_time) << " s";
    out << "\n";
  }
  out << "\ntargets reached     " << s.targets_reached << " of " << s.targets.size() << "\n"
      << "step time [ms]      median " << format("%.2f", s.step_ms_median) << ", p99 " << format("%.2f", s.step_ms_p99)
      << ", max " << format("%.2f", s.step_ms_max) << " over " << s.steps << " steps\n"
      << "                    first (cold) step " << format("%.2f", s.first_step_ms) << ", max after it "
      << format("%.2f", s.step_ms_max_after_first) << "; steps longer than the "
      << format("%.4g", s.sample_time * 1e3) << " ms sample time: " << s.steps_over_sample_time << "\n"
      << "step status        ";
  for (std::size_t i = 0; i < s.status_counts.size(); ++i)
    out << (i ? ", " : " ") << s.status_counts[i].first << " " << s.status_counts[i].second;
  out << "\nfinal state         " << detail::describe_state(s.state_names, s.final_state) << "\n"
      << "bound violation     " << format("%.3g", s.max_bound_violation) << " (true state vs the state bounds)\n";
  for (const ExtraValue& e : s.extras)
    out << format("%-20s", e.label.c_str()) << format("%.7g", e.value) << (e.unit.empty() ? "" : " " + e.unit) << "\n";
}

/// `target_component` >= 0: `targets` lists that component of each target (the servo's
/// angles); -1: the whole target states, null for free components.
inline JsonObject closed_loop_json(const ExampleInfo& info, const ClosedLoopSummary& s, int target_component = -1) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> times, errors, settle, checked, component;
  std::vector<std::vector<double>> rows;
  std::vector<bool> reached;
  for (const TargetOutcome& o : s.targets) {
    times.push_back(o.commanded_at);
    errors.push_back(o.error);
    settle.push_back(o.settle_time);
    checked.push_back(o.checked_at);
    reached.push_back(o.reached);
    rows.push_back(o.target);
    component.push_back(target_component >= 0 && static_cast<std::size_t>(target_component) < o.target.size()
                            ? o.target[static_cast<std::size_t>(target_component)]
                            : nan);
  }
  JsonObject counts;
  for (const auto& [name, count] : s.status_counts) counts.integer(name, count);
  JsonObject json;
  json.string("example", info.program).string("mode", "closed-loop").string("description", s.description);
  if (target_component >= 0) json.numbers("targets", component);
  else json.rows("targets", rows);
  json.numbers("target_times", times)
      .integer("targets_reached", s.targets_reached)
      .boolean("all_reached", s.all_reached())
      .booleans("reached", reached)
      .numbers("final_error", errors)
      .numbers("checked_at", checked)
      .numbers("settle_time", settle)
      .number("tolerance", s.tolerance)
      .integer("steps", s.steps)
      .number("sample_time", s.sample_time)
      .number("rate_hz", 1.0 / s.sample_time)
      .number("duration", s.duration)
      .number("step_budget_ms", s.step_budget_ms)
      .number("step_ms_median", s.step_ms_median)
      .number("step_ms_p99", s.step_ms_p99)
      .number("step_ms_max", s.step_ms_max)
      .number("step_ms_max_after_first", s.step_ms_max_after_first)
      .number("first_step_ms", s.first_step_ms)
      .integer("steps_over_sample_time", s.steps_over_sample_time)
      .object("status_counts", counts)
      .numbers("final_state", s.final_state)
      .numbers("state_min", s.state_min)
      .numbers("state_max", s.state_max)
      .number("max_bound_violation", s.max_bound_violation)
      .numbers("measurement_noise", s.measurement_noise)
      .string("controller", s.controller)
      .string("solver", s.solver)
      .integer("threads", s.threads)
      .string("plant", s.plant);
  for (const ExtraValue& e : s.extras) json.number(e.key, e.value);
  return json;
}

}  // namespace examples
