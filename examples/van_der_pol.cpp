// van_der_pol — the Van der Pol oscillator of the paper, Section III-B (Figure 2).
//
// Drives x'' + (x^2 - 1) x' + x = u from [0, 0] to [1, 0] in minimum time with |u| <= 1 and
// |x'| <= 0.8. While the velocity bound is active the optimal control is not constant
// (u = x), so the dynamic grid checks the bound at interior points of every interval
// (the paper's Remark 1, default 9 checks) and reaches T close to the uniform 20-node
// reference (paper: 1.8093 s dynamic vs 1.8087 s uniform) with only 5 nodes.
//
//   build/examples/van_der_pol                  # dynamic grid, 5 nodes, RK4 x 50, 9 checks
//   build/examples/van_der_pol --grid uniform   # 20 nodes, Euler, 1 substep, no checks
//   build/examples/van_der_pol --multi-stage    # the multi-stage procedure from 20 nodes
//   build/examples/van_der_pol --single-stage   # merge redundant intervals at once
//   build/examples/van_der_pol --closed-loop    # time-optimal feedback, 0.02 s sampling
//   build/examples/van_der_pol --json | python3 -m json.tool
//   build/examples/van_der_pol --plot /tmp/vdp.png

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>

#include "common/closed_loop_report.hpp"
#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::Integrator;
using mintime::plants::VanDerPol;

// The oscillator is dimensionless apart from time, hence the units.
const examples::ExampleInfo info{"van_der_pol",
                                 "Van der Pol oscillator (Section III-B)",
                                 {{"x", "x [-]", "position"}, {"x'", "x' [1/s]", "velocity"}},
                                 {{"u", "u [1/s^2]", "forcing"}}};

/// --closed-loop: the Controller on the 5-node dynamic grid steers the same model,
/// integrated more finely (RK5, 10 steps per 0.02 s sample), from [0, 0] to [1, 0].
int closed_loop(const examples::Flags& flags) {
  mintime::Problem<VanDerPol> problem =
      mintime::plants::van_der_pol_problem(4);  // the paper's bounds, start and target
  problem.interior_checks = 9;                  // the velocity bound between the nodes (Remark 1)
  problem.substeps = 10;                        // one RK4 step per check segment

  mintime::ControllerOptions<VanDerPol> options(flags.solver.backend);
  options.solver.derivatives = flags.solver.derivatives;
  options.solver.threads = flags.solver.threads;
  options.regulation.state_scale << 1.0, 0.8;  // position, velocity bound
  options.budgets.step_seconds = 0.01;         // half the 0.02 s sampling period
  // sample_time stays 0 (the first interval's floor is the time since the previous step, i.e.
  // 0.02 s from the second step on): with the floor on the very first, cold solve, Ipopt ends
  // from the paper's guess in a T = 6.34 s local minimum (u = -0.05 first) instead of 2.26 s.
  options.sample_time = 0.0;
  // Resting at x = 1 takes u = x = 1, the upper control bound (the controller finds that
  // holding control itself): the target is on the edge of what the plant can hold, and an
  // overshoot to x > 1 cannot be stopped there (x'' < 0 for every admissible u), so it costs
  // a long way round. Hence the regulation starts further out (0.3, scaled: ~0.24 in x', six
  // samples of full braking) so that the last braking pulse, shorter than a sampling period,
  // is not applied for a whole one.
  options.regulation.radius = 0.3;

  mintime::ClosedLoopOptions<VanDerPol> simulation;
  simulation.sample_time = 0.02;
  simulation.substeps = 10;
  simulation.integrator = Integrator::RK5;
  simulation.duration = 3.0;

  mintime::Controller<VanDerPol> controller(problem, options);
  const mintime::ClosedLoopLog<VanDerPol> log = mintime::simulate_closed_loop(
      VanDerPol{}, controller, problem.start, {{0.0, problem.target}}, simulation);

  double v_max = log.front().x[1];
  for (const auto& sample : log) v_max = std::max(v_max, sample.x[1]);
  return examples::report_closed_loop(info, flags, "[0, 0] to [1, 0], 50 Hz, same model as the plant",
                                      controller, options, simulation, log,
                                      {{"max_velocity", "max velocity", v_max, "1/s (bound 0.8)"}});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{info.title + ": time-optimal transition on a dynamic shooting grid.", info.program};
  examples::Flags flags;
  examples::add_problem_flags(app, flags, "5 nodes, RK4 x 10, 9 checks, 50 Hz, 3 s, to [1, 0]");
  app.footer(
      "--nodes, --integrator, --substeps and --checks default to the grid's:\n"
      "  dynamic: 5 nodes, rk4, 50 substeps, 9 checks (--multi-stage, --single-stage: 20 nodes)\n"
      "  uniform: 20 nodes, euler, 1 substep, 0 checks (the paper's reference)\n\n"
      "exit status: 0 solved (closed loop: target reached), 1 not solved or a file could not be\n"
      "written, 2 bad arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster solves)

  if (flags.mode == examples::Mode::ClosedLoop) return closed_loop(flags);

  // The paper's bounds, start and target, on the grid the flags ask for. Like the paper, a
  // grid reduction starts from the uniform reference's 20 nodes; on the dynamic grid the
  // substeps are a multiple of checks + 1 (50 RK4 steps in 10 segments).
  const bool uniform = flags.grid == mintime::Grid::Uniform;
  const bool reduce = flags.mode != examples::Mode::Solve;
  mintime::Problem<VanDerPol> problem = mintime::plants::van_der_pol_problem();
  problem.grid = flags.grid;
  problem.intervals = flags.nodes.value_or(uniform || reduce ? 20 : 5) - 1;
  problem.integrator = flags.integrator.value_or(uniform ? Integrator::Euler : Integrator::RK4);
  problem.substeps = flags.substeps.value_or(uniform ? 1 : 50);
  problem.interior_checks = flags.checks.value_or(uniform ? 0 : 9);

  if (flags.mode == examples::Mode::Solve) {
    const mintime::Solution<VanDerPol> solution = mintime::Solver<VanDerPol>(flags.solver).solve(problem);
    return examples::report(info, flags, problem, solution);
  }
  // On the state-constrained arc (x' = 0.8, u = x) the optimal control varies continuously,
  // so every interval removed from it costs a little T. With the default tolerance (1e-4)
  // the reduction from 20 nodes stops at 6 (T = 1.79096 s), although 5 nodes cost only 0.27%
  // more (1.79585 s). Accepting up to 0.5% of T per removed intervention reproduces the
  // paper's 5 nodes; 4 nodes would cost 2.3% and are still refused.
  mintime::MultiStageOptions multi_stage;
  multi_stage.value_tolerance = 5e-3;
  mintime::MultiStageSolver<VanDerPol> solver(flags.solver, multi_stage);
  const mintime::MultiStageResult<VanDerPol> result =
      flags.mode == examples::Mode::MultiStage ? solver.solve(problem) : solver.reduce_at_once(problem);
  return examples::report(info, flags, problem, result.solution, &result);
}
