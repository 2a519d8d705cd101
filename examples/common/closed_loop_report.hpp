#pragma once
// examples/common/closed_loop_report.hpp — how the examples judge and show a closed-loop run:
// per target whether it was reached, the controller's step times and statuses, as a summary
// or with --json as one JSON object; --csv and --plot.
//
//   const auto log = mintime::simulate_closed_loop(plant, controller, start, targets, simulation);
//   return examples::report_closed_loop(info, flags, "10 Hz", controller, options, simulation, log);
//
// A target is reached when the fixed (not target_free) components of the true state are
// within 0.01 of it at the last sample before the next target (the examples' targets are at
// rest, so this includes |velocity| < 0.01).

#include <mintime/mintime.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "flags.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace examples {

/// An example's own figure of the run, e.g. the rocket's largest velocity.
struct Extra {
  std::string key;    ///< in the JSON
  std::string label;  ///< in the summary, followed by the value and the unit
  double value;
  std::string unit;
};

/// Prints the summary or the JSON object, writes --csv and --plot; returns the exit status:
/// 0 when every target was reached and every file written, 1 otherwise.
template <class Plant>
int report_closed_loop(const ExampleInfo& info, const Flags& flags, const std::string& description,
                       const mintime::Controller<Plant>& controller,
                       const mintime::ControllerOptions<Plant>& options,
                       const mintime::ClosedLoopOptions<Plant>& simulation,
                       const mintime::ClosedLoopLog<Plant>& log, const std::vector<Extra>& extras = {}) {
  constexpr double tolerance = 1e-2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const mintime::Problem<Plant>& problem = controller.problem();
  const auto error = [&](const mintime::ClosedLoopSample<Plant>& s) {
    double e = 0.0;
    for (int i = 0; i < Plant::nx; ++i)
      if (!problem.target_free[static_cast<std::size_t>(i)]) e = std::max(e, std::abs(s.x[i] - s.target[i]));
    return e;
  };
  const auto describe = [&](const std::vector<double>& x) {  // "x = 2, x' = 0", free components "m free"
    std::string out;
    for (std::size_t i = 0; i < x.size(); ++i)
      out += (i ? ", " : "") + info.states[i].name + (std::isnan(x[i]) ? " free" : format(" = %.6g", x[i]));
    return out;
  };

  // Per target, i.e. per run of samples [first, last] with the same command: the target
  // (NaN for free components), when it was commanded and judged, the error then, and the time
  // from which the state stayed within the tolerance (NaN: not reached).
  std::vector<std::vector<double>> targets;
  std::vector<double> commanded_at, checked_at, final_error, settle_time;
  std::vector<bool> reached;
  for (std::size_t first = 0, last = 0; first < log.size(); first = ++last) {
    while (last + 1 < log.size() && log[last + 1].target == log[first].target) ++last;
    std::size_t settled = last + 1;
    while (settled > first && error(log[settled - 1]) < tolerance) --settled;
    targets.push_back(to_vector(log[first].target));
    for (int i = 0; i < Plant::nx; ++i)
      if (problem.target_free[static_cast<std::size_t>(i)]) targets.back()[static_cast<std::size_t>(i)] = nan;
    commanded_at.push_back(log[first].t);
    checked_at.push_back(log[last].t);
    final_error.push_back(error(log[last]));
    reached.push_back(settled <= last);
    settle_time.push_back(settled <= last ? log[settled].t - log[first].t : nan);
  }
  const auto targets_reached = std::count(reached.begin(), reached.end(), true);
  const bool all_reached = !reached.empty() && targets_reached == static_cast<std::ptrdiff_t>(reached.size());

  // Over every step of the run: the controller's own log keeps only the last log_capacity.
  const auto timing = [&](std::size_t skip) {
    std::vector<double> ms;
    for (std::size_t k = skip; k < log.size(); ++k) ms.push_back(log[k].step.step_ms);
    return mintime::step_timing(std::move(ms));
  };
  const mintime::StepTiming all = timing(0), warm = timing(1);  // warm: after the cold first step
  const double warm_max_ms = warm.steps > 0 ? warm.max_ms : nan;
  const double sample_ms = simulation.sample_time * 1e3;
  // The time until u was known (with real-time iteration the feedback alone), after the first step.
  std::vector<double> latency;
  for (std::size_t k = 1; k < log.size(); ++k) latency.push_back(log[k].step.feedback_ms);
  const mintime::StepTiming feedback = mintime::step_timing(std::move(latency));
  const bool any_feedback = feedback.steps > 0;
  const double latency_median = any_feedback ? feedback.median_ms : nan,
               latency_p99 = any_feedback ? feedback.p99_ms : nan,
               latency_max = any_feedback ? feedback.max_ms : nan;
  const auto over_sample_time =
      std::count_if(log.begin(), log.end(), [&](const auto& s) { return s.step.step_ms > sample_ms; });
  Json status_counts = Json::object();
  using mintime::StepStatus;
  for (const StepStatus status :
       {StepStatus::Optimal, StepStatus::EarlyTerminated, StepStatus::Fallback, StepStatus::NoPlan,
        StepStatus::InvalidInput, StepStatus::InvalidOptions, StepStatus::RealTimeIteration})
    status_counts[mintime::to_string(status)] =
        std::count_if(log.begin(), log.end(), [&](const auto& s) { return s.step.status == status; });
  // The grid over the run (it changes with multi-stage steps): fewest and most nodes, grids adopted.
  int nodes_min = 0, nodes_max = 0, grids_adopted = 0;
  for (const auto& s : log) {
    grids_adopted += s.step.adopted_search;
    if (s.step.nodes <= 0) continue;
    nodes_min = nodes_min == 0 ? s.step.nodes : std::min(nodes_min, s.step.nodes);
    nodes_max = std::max(nodes_max, s.step.nodes);
  }
  mintime::StateOf<Plant> state_min = log.front().x, state_max = state_min;
  double bound_violation = 0.0;  // of the problem's state bounds by the true state
  for (const auto& s : log) {
    state_min = state_min.cwiseMin(s.x);
    state_max = state_max.cwiseMax(s.x);
    bound_violation = std::max(
        {bound_violation, (problem.state_lower - s.x).maxCoeff(), (s.x - problem.state_upper).maxCoeff()});
  }
  const std::string controller_setup = format(
      "%s grid, %d nodes, %s x %d substeps, %d interior checks, %s solver; step budget %.4g ms, cold solve "
      "budget %.4g ms",
      mintime::to_string(problem.grid), problem.nodes(), mintime::to_string(problem.integrator),
      problem.substeps, problem.interior_checks, mintime::to_string(options.solver.backend),
      options.budgets.step_seconds * 1e3, options.budgets.cold_seconds * 1e3);
  std::string plant_setup =
      format("%s x %d substeps per %.4g ms sample (%.4g Hz), %.4g s, %d steps",
             mintime::to_string(simulation.integrator), simulation.substeps, sample_ms,
             1.0 / simulation.sample_time, simulation.duration, static_cast<int>(log.size()));
  if (!simulation.measurement_noise.isZero()) {
    plant_setup += ", measurement noise (std)";
    for (int i = 0; i < Plant::nx; ++i) plant_setup += format(" %.3g", simulation.measurement_noise[i]);
  }

  if (flags.json) {
    Json listed = Json::array();  // the whole targets, or one component of each (the servo's angles)
    for (const auto& target : targets)
      if (info.target_component >= 0)
        listed.push_back(target[static_cast<std::size_t>(info.target_component)]);
      else listed.push_back(target);
    Json json{{"example", info.program},
              {"mode", "closed-loop"},
              {"description", description},
              {"targets", listed},
              {"target_times", commanded_at},
              {"targets_reached", targets_reached},
              {"all_reached", all_reached},
              {"reached", reached},
              {"final_error", final_error},
              {"checked_at", checked_at},
              {"settle_time", settle_time},
              {"tolerance", tolerance},
              {"steps", log.size()},
              {"sample_time", simulation.sample_time},
              {"rate_hz", 1.0 / simulation.sample_time},
              {"duration", simulation.duration},
              {"step_budget_ms", options.budgets.step_seconds * 1e3},
              {"step_ms_median", all.median_ms},
              {"step_ms_p99", all.p99_ms},
              {"step_ms_max", all.max_ms},
              {"step_ms_max_after_first", warm_max_ms},
              {"first_step_ms", log.front().step.step_ms},
              {"steps_over_sample_time", over_sample_time},
              {"feedback_ms_median", latency_median},
              {"feedback_ms_p99", latency_p99},
              {"feedback_ms_max", latency_max},
              {"real_time_iteration", options.real_time.enabled},
              {"status_counts", status_counts},
              {"nodes_min", nodes_min},
              {"nodes_max", nodes_max},
              {"grids_adopted", grids_adopted},
              {"final_state", to_vector(log.back().x)},
              {"state_min", to_vector(state_min)},
              {"state_max", to_vector(state_max)},
              {"max_bound_violation", bound_violation},
              {"measurement_noise", to_vector(simulation.measurement_noise)},
              {"controller", controller_setup},
              {"solver", mintime::to_string(options.solver.backend)},
              {"threads", mintime::effective_threads(options.solver.threads)},
              {"plant", plant_setup},
              {"options_error", controller.options_error()}};
    for (const Extra& e : extras) json[e.key] = e.value;
    std::cout << json.dump(2) << "\n";
  } else {
    std::cout << info.title << ", closed loop\n"
              << description << "\ncontroller  " << controller_setup << "\nplant       " << plant_setup
              << "\n\n";
    if (!controller.options_error().empty())
      std::cout << "options refused     " << controller.options_error()
                << " (every step: invalid_options)\n\n";
    for (std::size_t j = 0; j < targets.size(); ++j)
      std::cout << "target " << j + 1 << "  " << describe(targets[j])
                << format("  (from t = %.3f s): %s, error %.2e at t = %.3f s", commanded_at[j],
                          reached[j] ? "reached" : "NOT REACHED", final_error[j], checked_at[j])
                << (reached[j] ? format(", within %g after %.3f s", tolerance, settle_time[j]) : "") << "\n";
    std::cout
        << "\ntargets reached     " << targets_reached << " of " << targets.size() << "\n"
        << format("step time [ms]      median %.3f, p99 %.3f, max %.3f over %d steps\n", all.median_ms,
                  all.p99_ms, all.max_ms, all.steps)
        << format(
               "                    first (cold) step %.3f, max after it %.3f; steps longer than the %.4g ms "
               "sample time: %d\n",
               log.front().step.step_ms, warm_max_ms, sample_ms, static_cast<int>(over_sample_time))
        << format("feedback latency    median %.4f, p99 %.4f, max %.4f ms (until u is known%s)\n",
                  latency_median, latency_p99, latency_max,
                  options.real_time.enabled ? "; real-time iteration" : "")
        << "step status        ";
    for (auto it = status_counts.begin(); it != status_counts.end(); ++it)
      std::cout << (it == status_counts.begin() ? " " : ", ") << it.key() << " " << it.value();
    std::cout << format("\nnodes               %d to %d", nodes_min, nodes_max)
              << (options.multi_stage.every > 0
                      ? format(" (%d grids adopted from multi-stage steps)", grids_adopted)
                      : "")
              << "\nfinal state         " << describe(to_vector(log.back().x)) << "\n"
              << format("bound violation     %.3g (true state vs the state bounds)\n", bound_violation);
    for (const Extra& e : extras)
      std::cout << format("%-20s%.7g ", e.label.c_str(), e.value) << e.unit << "\n";
  }

  std::ostream& notes = flags.json ? std::cerr : std::cout;  // stdout holds only the JSON object
  bool written = true;
  if (!flags.csv_file.empty()) {
    written = mintime::write_csv(log, flags.csv_file);
    if (written) notes << "log written to " << flags.csv_file << "\n";
    else std::cerr << info.program << ": error: cannot write " << flags.csv_file << "\n";
  }
  if (!flags.plot_file.empty()) {
    const std::string title = info.title + ", closed loop: " + description;
    const bool plotted = plot_closed_loop(flags.plot_file, info, title, problem, log, simulation.sample_time);
    if (plotted) notes << "plot written to " << flags.plot_file << "\n";
    written = written && plotted;
  }
  return all_reached && written ? 0 : 1;
}

}  // namespace examples
