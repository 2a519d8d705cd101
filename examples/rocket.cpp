// rocket — the free-space rocket of the paper, Section III-A (Figure 1), step by step.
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

#include <CLI/CLI.hpp>

#include <algorithm>
#include <vector>

#include "common/closed_loop_report.hpp"
#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::Integrator;

// Step 1, the plant: eq. (7) of the paper, x = [s, v, m] (distance, velocity, mass) and
// u = thrust, against a quadratic drag, burning fuel as u². The operator is a template, so the
// library runs it on doubles to simulate and on dual numbers to differentiate it exactly.
// (mintime::plants::Rocket is the same plant, shared by the tests and benchmarks.)
struct Rocket {
  static constexpr int nx = 3;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);                                // s' = v
    dx(1) = (u(0) - 0.02 * x(1) * x(1)) / x(2);  // v' = (u - 0.02 v²) / m
    dx(2) = -0.01 * u(0) * u(0);                 // m' = -0.01 u²
  }
};

// Step 2, the transition: start, target, bounds, and a rough guess of the total time. The grid
// (dynamic or uniform), its size and the integrator come from the command line below.
mintime::Problem<Rocket> paper_problem() {
  mintime::Problem<Rocket> p;
  p.start << 0.0, 0.0, 1.0;              // at rest at s = 0, full mass
  p.target << 10.0, 0.0, 0.0;            // at rest at s = 10 ...
  p.target_free = {false, false, true};  // ... with whatever mass is left
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.state_lower << -mintime::infinity, -0.5, 0.0;
  p.state_upper << mintime::infinity, 1.7, mintime::infinity;
  p.intervals = 3;                 // 4 nodes: one interval per arc of the optimum
  p.integrator = Integrator::RK5;  // 4 RK5 steps per interval: T to 3e-8 of RK4 x 50
  p.substeps = 4;
  p.time_guess = 10.0;  // the guess need not be good
  return p;
}

const examples::ExampleInfo info{
    "rocket",
    "Free-space rocket (Section III-A)",
    {{"s", "s [m]", "distance"}, {"v", "v [m/s]", "velocity"}, {"m", "m [kg]", "mass"}},
    {{"u", "u [N]", "thrust"}}};

/// The grid the flags ask for: the dynamic grid's 4 nodes of RK5 x 4 by default, or the paper's
/// uniform reference (76 nodes of forward Euler).
mintime::Problem<Rocket> problem_on_grid(const examples::Flags& flags) {
  mintime::Problem<Rocket> problem = paper_problem();
  const bool uniform = flags.grid == mintime::Grid::Uniform;
  problem.grid = flags.grid;
  problem.intervals = flags.nodes.value_or(uniform ? 76 : 4) - 1;
  problem.integrator = flags.integrator.value_or(uniform ? Integrator::Euler : problem.integrator);
  problem.substeps = flags.substeps.value_or(uniform ? 1 : problem.substeps);
  problem.interior_checks = flags.checks.value_or(0);
  const int segments = problem.interior_checks + 1;  // sub-steps must be a multiple of it
  if (!uniform && !flags.substeps && segments > 1)
    problem.substeps = (problem.substeps + segments - 1) / segments * segments;
  return problem;
}

// Step 3, closing the loop (--closed-loop): the Controller on the 4-node dynamic grid steers a
// simulated rocket, the same model integrated more finely (RK5, 20 steps per 0.1 s sample),
// from rest at s = 0 to rest at s = 10. The mass is free and not scheduled: the controller
// sees it as part of the state.
int closed_loop(const examples::Flags& flags) {
  // The paper's transition; 20 RK4 steps per interval (enough for a 0.1 s loop) and a bounded
  // dT for a shifted plan that cannot reach the target.
  mintime::Problem<Rocket> problem = paper_problem();
  problem.integrator = Integrator::RK4;
  problem.substeps = 20;
  problem.interval_max = 20.0;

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

  const mintime::Problem<Rocket> problem = problem_on_grid(flags);
  if (flags.mode == examples::Mode::Solve) {
    // Step 4, the solve: never throws. An invalid combination (e.g. --substeps 7 --checks 2)
    // comes back as Status::InvalidProblem with the reason in solution.message.
    const mintime::Solution<Rocket> solution = mintime::Solver<Rocket>(flags.solver).solve(problem);
    return examples::report(info, flags, problem, solution);
  }
  // Or the number of interventions found by the multi-stage search (from --nodes): the default
  // MultiStageOptions keep an interval only if it buys more than 0.01 % of T.
  mintime::MultiStageSolver<Rocket> solver(flags.solver);
  const mintime::MultiStageResult<Rocket> result =
      flags.mode == examples::Mode::MultiStage ? solver.solve(problem) : solver.reduce_at_once(problem);
  return examples::report(info, flags, problem, result.solution, &result);
}
