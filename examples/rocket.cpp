// rocket — the free-space rocket of the paper, Section III-A (Figure 1).
//
// Moves the rocket from rest at s = 0 (mass 1) to rest at s = 10 in minimum time, with
// |u| <= 1, -0.5 <= v <= 1.7 and m >= 0; the final mass is free. On the dynamic grid four
// shooting nodes (three control interventions: accelerate, cruise on the velocity bound,
// brake) already give the time-optimal sequence; the paper's uniform-grid reference needs
// 76 nodes of 0.1 s with forward Euler.
//
//   build/examples/rocket                       # dynamic grid, 4 nodes, RK4 x 50
//   build/examples/rocket --grid uniform        # 76 nodes, Euler, 1 substep
//   build/examples/rocket --multi-stage --nodes 20   # the multi-stage procedure: 20 -> 4 nodes
//   build/examples/rocket --single-stage --nodes 20  # merge redundant intervals at once
//   build/examples/rocket --closed-loop         # time-optimal feedback, 0.1 s sampling
//   build/examples/rocket --json | python3 -m json.tool
//   build/examples/rocket --plot /tmp/rocket.png

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <algorithm>
#include <limits>

#include "common/cli.hpp"
#include "common/modes.hpp"

namespace {

using mintime::plants::Rocket;

examples::ExampleInfo rocket_info() {
  examples::ExampleInfo info;
  info.program = "rocket";
  info.title = "Free-space rocket (Section III-A)";
  info.dynamic_defaults = {4, mintime::Integrator::RK4, 50, 0};
  info.uniform_defaults = {76, mintime::Integrator::Euler, 1, 0};  // the paper's 0.1 s Euler reference
  info.states = {{"s", "s [m]", "distance"}, {"v", "v [m/s]", "velocity"}, {"m", "m [kg]", "mass"}};
  info.controls = {{"u", "u [N]", "thrust"}};
  info.closed_loop_setup = "4 nodes, RK4 x 20, 10 Hz, 9 s, to s = 10, v = 0";
  return info;
}

/// --closed-loop: the Controller on the 4-node dynamic grid steers the same Rocket model,
/// integrated more finely (RK5, 20 steps per 0.1 s sample), from rest at s = 0 to rest at
/// s = 10. The mass is free and not scheduled: the controller sees it as part of the state.
int closed_loop(const examples::ExampleInfo& info, const examples::Settings& settings) {
  examples::ClosedLoopSetup<Rocket, Rocket> setup;
  setup.problem = mintime::plants::rocket_problem(3);  // the paper's bounds, start and target
  setup.problem.substeps = 20;       // 20 RK4 steps per interval: enough for a 0.1 s loop
  setup.problem.interval_max = 20.0;  // keeps dT bounded if a shifted plan cannot reach the target
  // Distance to the target in "full-scale" units (10 m, the velocity bound, the mass), for the
  // regulation near the target.
  setup.controller.state_scale << 10.0, 1.7, 1.0;
  setup.controller.sample_time = 0.1;           // u_0 is held 0.1 s: the plan's first interval too
  setup.controller.step_budget_seconds = 0.05;  // half the sampling period
  setup.start = setup.problem.start;
  setup.targets = {{0.0, setup.problem.target}};
  setup.simulation.sample_time = 0.1;
  setup.simulation.substeps = 20;
  setup.simulation.integrator = mintime::Integrator::RK5;
  setup.simulation.duration = 9.0;
  setup.description = "rest at s = 0 to rest at s = 10, 10 Hz, same model as the plant";
  const examples::ExtraValues<Rocket> extras = [](const mintime::ClosedLoopLog<Rocket>& log) {
    double v_max = -std::numeric_limits<double>::infinity();
    for (const auto& sample : log) v_max = std::max(v_max, sample.x[1]);
    return std::vector<examples::ExtraValue>{{"max_velocity", "max velocity", v_max, "m/s (bound 1.7)"}};
  };
  return examples::run_closed_loop(info, settings, setup, extras);
}

}  // namespace

int main(int argc, char** argv) {
  const examples::ExampleInfo info = rocket_info();
  const examples::Settings settings = examples::parse_cli(argc, argv, info);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster solves)

  if (settings.mode == examples::Mode::ClosedLoop) return closed_loop(info, settings);

  mintime::Problem<Rocket> problem = mintime::plants::rocket_problem();  // the paper's bounds, start, target
  examples::apply(settings, problem);
  // --multi-stage/--single-stage: the default MultiStageOptions (value_tolerance 1e-4 keeps
  // an interval only if it buys more than 0.01% of T).
  return examples::run_open_loop(info, settings, problem);
}
