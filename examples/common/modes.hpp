#pragma once
// examples/common/modes.hpp — the run modes shared by the examples, output included.
//
//   // one solve, --multi-stage or --single-stage on the problem the flags describe:
//   return examples::run_open_loop(info, settings, problem, multi_stage_options);
//   // a Controller driving a simulated plant (--closed-loop, the servo):
//   return examples::run_closed_loop(info, settings, setup, extras);
//
// Each prints the summary (or the JSON object with --json), writes --plot and --csv, and
// returns the exit status: 0 on success (solved; closed loop: every target reached) with
// every requested file written, 1 otherwise.

#include <mintime/mintime.hpp>

#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "closed_loop_report.hpp"
#include "example_info.hpp"
#include "multi_stage_report.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace examples {

/// Settings::mode Solve, MultiStage or SingleStage on `requested` (the problem the flags
/// describe). A reduction reports the final grid's solution (nodes, T, table, figure)
/// plus the stages and every NLP solve.
template <class Plant>
int run_open_loop(const ExampleInfo& info, const Settings& settings, const mintime::Problem<Plant>& requested,
                  const mintime::MultiStageOptions& multi_stage = {}) {
  mintime::SolverOptions options(settings.solver);
  options.derivatives = settings.derivatives;
  options.threads = settings.threads;
  mintime::Problem<Plant> problem = requested;
  mintime::Solution<Plant> solution;
  std::optional<mintime::MultiStageResult<Plant>> reduction;
  if (settings.mode == Mode::MultiStage || settings.mode == Mode::SingleStage) {
    mintime::MultiStageSolver<Plant> solver(options, multi_stage);
    reduction = settings.mode == Mode::MultiStage ? solver.solve(requested) : solver.reduce_at_once(requested);
    solution = reduction->solution;
    if (solution.intervals() > 0) problem.intervals = solution.intervals();  // the final grid
  } else {
    // An invalid combination (e.g. --substeps 7 --checks 2) comes back as Status::InvalidProblem
    // with the reason in solution.message, which the summary and the JSON both show.
    solution = mintime::Solver<Plant>(options).solve(problem);
  }
  // Re-simulating with a much finer integrator checks the plan independently of the solver.
  const mintime::ResimulationReport check = mintime::resimulate(problem, solution);

  if (settings.json) {
    JsonObject json = solution_json(info, settings, problem, solution, check);
    if (reduction) add_reduction_json(json, settings.mode, requested.nodes(), *reduction);
    std::cout << json.str() << "\n";
  } else if (reduction) {
    std::cout << info.title << "\nrequested grid: " << describe_setup(settings, requested) << "\n\n";
    print_reduction(std::cout, settings.mode, requested.nodes(), *reduction);
    std::cout << "\nfinal grid: ";
    print_summary(std::cout, info, settings, problem, solution, check, false);
  } else {
    print_summary(std::cout, info, settings, problem, solution, check);
  }

  bool plotted = true;
  if (!settings.plot_file.empty()) {
    std::string title = figure_title(info, problem, solution);
    if (reduction) title += std::string(" (") + to_string(settings.mode) + " from " + std::to_string(requested.nodes()) + ")";
    plotted = plot_solution(settings.plot_file, info, title, problem, solution);
    if (plotted) (settings.json ? std::cerr : std::cout) << "plot written to " << settings.plot_file << "\n";
  }
  const bool solved = mintime::is_success(solution.status) && (!reduction || reduction->converged);
  return solved && plotted ? 0 : 1;
}

/// Everything a closed-loop run needs besides the output flags.
template <class Plant, class TruePlant>
struct ClosedLoopSetup {
  std::string description;                       ///< one line for the summary and the figure
  mintime::Problem<Plant> problem;               ///< the controller's (its start/target are replaced)
  mintime::ControllerOptions<Plant> controller;  ///< solver and derivatives are taken from the flags
  TruePlant plant;                               ///< the simulated plant (may differ from the model)
  mintime::StateOf<Plant> start = mintime::StateOf<Plant>::Zero();
  std::vector<mintime::TargetCommand<Plant>> targets;
  mintime::ClosedLoopOptions<Plant> simulation;
  int target_component = -1;  ///< see closed_loop_json
  double tolerance = 1e-2;    ///< see summarize
};

template <class Plant>
using ExtraValues = std::function<std::vector<ExtraValue>(const mintime::ClosedLoopLog<Plant>&)>;

/// Simulates, judges and reports one closed-loop run (uses Settings::json, plot_file,
/// csv_file, derivatives). `extras` adds example-specific figures computed from the log.
template <class Plant, class TruePlant>
int run_closed_loop(const ExampleInfo& info, const Settings& settings, const ClosedLoopSetup<Plant, TruePlant>& setup,
                    const ExtraValues<Plant>& extras = {}) {
  mintime::ControllerOptions<Plant> options = setup.controller;
  options.solver = mintime::ControllerOptions<Plant>::realtime_solver(settings.solver);
  options.solver.derivatives = settings.derivatives;
  options.solver.threads = settings.threads;
  mintime::Controller<Plant> controller(setup.problem, options);
  // The first step is the cold solve (no plan yet, cold_budget_seconds); it is part of the
  // loop and reported separately as first_step_ms.
  const mintime::ClosedLoopLog<Plant> log =
      mintime::simulate_closed_loop(setup.plant, controller, setup.start, setup.targets, setup.simulation);

  ClosedLoopSummary summary = summarize(info, log, setup.targets, setup.problem, options, setup.simulation,
                                        controller.timing(), controller.timing(1), setup.tolerance);
  summary.description = setup.description;
  if (extras) summary.extras = extras(log);

  if (settings.json) std::cout << closed_loop_json(info, summary, setup.target_component).str() << "\n";
  else print_closed_loop(std::cout, info, summary);

  std::ostream& notes = settings.json ? std::cerr : std::cout;
  bool written = true;
  if (!settings.csv_file.empty()) {
    if (mintime::write_csv(log, settings.csv_file)) {
      notes << "log written to " << settings.csv_file << "\n";
    } else {
      std::cerr << info.program << ": error: cannot write " << settings.csv_file << "\n";
      written = false;
    }
  }
  if (!settings.plot_file.empty()) {
    const std::string title = info.title + ", closed loop: " + setup.description;
    if (plot_closed_loop(settings.plot_file, info, title, setup.problem, log, setup.simulation.sample_time))
      notes << "plot written to " << settings.plot_file << "\n";
    else
      written = false;
  }
  return summary.all_reached() && written ? 0 : 1;
}

}  // namespace examples
