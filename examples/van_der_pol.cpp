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

#include <algorithm>
#include <limits>

#include "common/cli.hpp"
#include "common/modes.hpp"

namespace {

using mintime::plants::VanDerPol;

examples::ExampleInfo van_der_pol_info() {
  examples::ExampleInfo info;
  info.program = "van_der_pol";
  info.title = "Van der Pol oscillator (Section III-B)";
  // substeps must be a multiple of checks + 1: 50 RK4 steps split into 10 segments.
  info.dynamic_defaults = {5, mintime::Integrator::RK4, 50, 9};
  info.uniform_defaults = {20, mintime::Integrator::Euler, 1, 0};  // the paper's reference, T = 1.8087 s
  // The oscillator is dimensionless apart from time, hence the units.
  info.states = {{"x", "x [-]", "position"}, {"x'", "x' [1/s]", "velocity"}};
  info.controls = {{"u", "u [1/s^2]", "forcing"}};
  info.multi_stage_nodes = 20;  // like the paper, reduce from the uniform reference's size
  info.closed_loop_setup = "5 nodes, RK4 x 10, 9 checks, 50 Hz, 3 s, to [1, 0]";
  return info;
}

/// --closed-loop: the Controller on the 5-node dynamic grid steers the same model,
/// integrated more finely (RK5, 10 steps per 0.02 s sample), from [0, 0] to [1, 0].
int closed_loop(const examples::ExampleInfo& info, const examples::Settings& settings) {
  examples::ClosedLoopSetup<VanDerPol, VanDerPol> setup;
  setup.problem = mintime::plants::van_der_pol_problem(4);  // the paper's bounds, start and target
  setup.problem.interior_checks = 9;  // the velocity bound between the nodes (Remark 1)
  setup.problem.substeps = 10;        // one RK4 step per check segment
  setup.controller.state_scale << 1.0, 0.8;  // position, velocity bound
  setup.controller.step_budget_seconds = 0.01;  // half the 0.02 s sampling period
  // sample_time stays 0 (the first interval's floor is the time since the previous step, i.e.
  // 0.02 s from the second step on): with the floor on the very first, cold solve, Ipopt ends
  // from the paper's guess in a T = 6.34 s local minimum (u = -0.05 first) instead of 2.26 s.
  setup.controller.sample_time = 0.0;
  // Resting at x = 1 takes u = x = 1, the upper control bound: the target is on the edge of
  // what the plant can hold, and an overshoot to x > 1 cannot be stopped there (x'' < 0 for
  // every admissible u), so it costs a long way round. Hence the regulation near the target
  // settles at u = 1 instead of the default 0, and starts further out (0.3 instead of 0.05,
  // scaled: ~0.24 in x', six samples of full braking) so that the last braking pulse,
  // shorter than a sampling period, is not applied for a whole one.
  setup.controller.target_control << 1.0;
  setup.controller.regulation_radius = 0.3;
  setup.start = setup.problem.start;
  setup.targets = {{0.0, setup.problem.target}};
  setup.simulation.sample_time = 0.02;
  setup.simulation.substeps = 10;
  setup.simulation.integrator = mintime::Integrator::RK5;
  setup.simulation.duration = 3.0;
  setup.description = "[0, 0] to [1, 0], 50 Hz, same model as the plant";
  const examples::ExtraValues<VanDerPol> extras = [](const mintime::ClosedLoopLog<VanDerPol>& log) {
    double v_max = -std::numeric_limits<double>::infinity();
    for (const auto& sample : log) v_max = std::max(v_max, sample.x[1]);
    return std::vector<examples::ExtraValue>{{"max_velocity", "max velocity", v_max, "1/s (bound 0.8)"}};
  };
  return examples::run_closed_loop(info, settings, setup, extras);
}

}  // namespace

int main(int argc, char** argv) {
  const examples::ExampleInfo info = van_der_pol_info();
  const examples::Settings settings = examples::parse_cli(argc, argv, info);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster solves)

  if (settings.mode == examples::Mode::ClosedLoop) return closed_loop(info, settings);

  mintime::Problem<VanDerPol> problem = mintime::plants::van_der_pol_problem();  // the paper's bounds, start, target
  examples::apply(settings, problem);
  mintime::MultiStageOptions multi_stage;
  // On the state-constrained arc (x' = 0.8, u = x) the optimal control varies continuously,
  // so every interval removed from it costs a little T. With the default tolerance (1e-4)
  // the reduction from 20 nodes stops at 6 (T = 1.79096 s), although 5 nodes cost only 0.27%
  // more (1.79585 s). Accepting up to 0.5% of T per removed intervention reproduces the
  // paper's 5 nodes; 4 nodes would cost 2.3% and are still refused.
  multi_stage.value_tolerance = 5e-3;
  return examples::run_open_loop(info, settings, problem, multi_stage);
}
