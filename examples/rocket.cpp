// rocket — the free-space rocket of the paper, Section III-A (Figure 1).
//
// Moves the rocket from rest at s = 0 (mass 1) to rest at s = 10 in minimum time, with
// |u| <= 1, -0.5 <= v <= 1.7 and m >= 0; the final mass is free. On the dynamic grid four
// shooting nodes (three control interventions: accelerate, cruise on the velocity bound,
// brake) already give the time-optimal sequence; the paper's uniform-grid reference needs
// 76 nodes of 0.1 s with forward Euler.
//
//   build/examples/rocket                       # dynamic grid, 4 nodes, RK5 x 4
//   build/examples/rocket --grid uniform        # 76 nodes, Euler, 1 substep
//   build/examples/rocket --multi-stage --nodes 20   # the multi-stage procedure: 20 -> 4 nodes
//   build/examples/rocket --single-stage --nodes 20  # merge redundant intervals at once
//   build/examples/rocket --closed-loop         # time-optimal feedback, 0.1 s sampling
//   build/examples/rocket --json | python3 -m json.tool
//   build/examples/rocket --plot /tmp/rocket.png

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <vector>

#include "common/closed_loop_report.hpp"
#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::Integrator;
using mintime::plants::Rocket;

const examples::ExampleInfo info{
    "rocket",
    "Free-space rocket (Section III-A)",
    {{"s", "s [m]", "distance"}, {"v", "v [m/s]", "velocity"}, {"m", "m [kg]", "mass"}},
    {{"u", "u [N]", "thrust"}}};

/// --closed-loop: the Controller on the 4-node dynamic grid steers the same Rocket model,
/// integrated more finely (RK5, 20 steps per 0.1 s sample), from rest at s = 0 to rest at
/// s = 10. The mass is free and not scheduled: the controller sees it as part of the state.
int closed_loop(const examples::Flags& flags) {
  // The paper's bounds, start and target; 20 RK4 steps per interval (enough for a 0.1 s loop)
  // and a bounded dT for a shifted plan that cannot reach the target.
  const mintime::Problem<Rocket> problem = mintime::plants::rocket_controller_problem();

  mintime::ControllerOptions<Rocket> options(flags.solver.backend);
  options.solver.derivatives = flags.solver.derivatives;
  options.solver.threads = flags.solver.threads;
  // Distance to the target in "full-scale" units (10 m, the velocity bound, the mass), for
  // the regulation near the target.
  options.regulation.state_scale << 10.0, 1.7, 1.0;
  options.sample_time = 0.1;            // u_0 is held 0.1 s: the plan's first interval too
  options.budgets.step_seconds = 0.05;  // half the sampling period

  mintime::ClosedLoopOptions<Rocket> simulation;
  simulation.sample_time = 0.1;
  simulation.substeps = 20;
  simulation.integrator = Integrator::RK5;
  simulation.duration = 9.0;

  mintime::Controller<Rocket> controller(problem, options);
  const mintime::ClosedLoopLog<Rocket> log =
      mintime::simulate_closed_loop(Rocket{}, controller, problem.start, {{0.0, problem.target}}, simulation);

  double v_max = log.front().x[1];
  for (const auto& sample : log) v_max = std::max(v_max, sample.x[1]);
  return examples::report_closed_loop(
      info, flags, "rest at s = 0 to rest at s = 10, 10 Hz, same model as the plant", controller, options,
      simulation, log, {{"max_velocity", "max velocity", v_max, "m/s (bound 1.7)"}});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{info.title + ": time-optimal transition on a dynamic shooting grid.", info.program};
  examples::Flags flags;
  examples::add_problem_flags(app, flags, "4 nodes, RK4 x 20, 10 Hz, 9 s, to s = 10, v = 0");
  app.footer(
      "--nodes, --integrator, --substeps and --checks default to the grid's:\n"
      "  dynamic: 4 nodes, rk5, 4 substeps (rounded up to a multiple of checks + 1), 0 checks\n"
      "  uniform: 76 nodes, euler, 1 substep, 0 checks (the paper's reference)\n\n"
      "exit status: 0 solved (closed loop: target reached), 1 not solved or a file could not be\n"
      "written, 2 bad arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster solves)

  if (flags.mode == examples::Mode::ClosedLoop) return closed_loop(flags);

  // The paper's bounds, start and target, on the grid the flags ask for.
  const bool uniform = flags.grid == mintime::Grid::Uniform;
  mintime::Problem<Rocket> problem = mintime::plants::rocket_problem();
  problem.grid = flags.grid;
  problem.intervals = flags.nodes.value_or(uniform ? 76 : 4) - 1;
  problem.integrator = flags.integrator.value_or(uniform ? Integrator::Euler : problem.integrator);
  problem.substeps = flags.substeps.value_or(uniform ? 1 : problem.substeps);
  problem.interior_checks = flags.checks.value_or(0);
  const int segments = problem.interior_checks + 1;  // sub-steps must be a multiple of it
  if (!uniform && !flags.substeps && segments > 1)
    problem.substeps = (problem.substeps + segments - 1) / segments * segments;

  if (flags.mode == examples::Mode::Solve) {
    // An invalid combination (e.g. --substeps 7 --checks 2) comes back as
    // Status::InvalidProblem with the reason in solution.message.
    const mintime::Solution<Rocket> solution = mintime::Solver<Rocket>(flags.solver).solve(problem);
    return examples::report(info, flags, problem, solution);
  }
  // The default MultiStageOptions: value_tolerance 1e-4 keeps an interval only if it buys
  // more than 0.01% of T.
  mintime::MultiStageSolver<Rocket> solver(flags.solver);
  const mintime::MultiStageResult<Rocket> result =
      flags.mode == examples::Mode::MultiStage ? solver.solve(problem) : solver.reduce_at_once(problem);
  return examples::report(info, flags, problem, result.solution, &result);
}
