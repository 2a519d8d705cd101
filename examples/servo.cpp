// servo — time-optimal feedback control of a servo drive, the paper's Section III-C (Figure 4).
//
// A Controller on a 4-node dynamic grid (RK5 x 10 per interval) drives the servo of eq. (9)
// (|u| <= 1 A, |x'| <= 5 rad/s) through four set points, each commanded at standstill:
// 2.0 rad at t = 0, -1.0 rad at 2.5 s, 3.0 rad at 5 s and 0.5 rad at 7.5 s. The simulated
// plant deliberately differs from the controller's model (inertia J x1.15, Coulomb friction
// Fc x0.85 by default), is integrated with RK5 at ~1 ms and is sampled at 200 Hz; every
// sample the controller gets 3 ms (60% of the period) to re-solve the warm-started NLP.
//
//   build/examples/servo                        # 200 Hz, J x1.15, Fc x0.85
//   build/examples/servo --plot /tmp/servo.png --csv /tmp/servo.csv
//   build/examples/servo --rate 100 --mismatch 1.3 --noise
//   build/examples/servo --solver native --rate 10000 --real-time-iteration --substeps 5
//   build/examples/servo --json | python3 -m json.tool

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/closed_loop_report.hpp"
#include "common/flags.hpp"

namespace {

using mintime::plants::Servo;

const examples::ExampleInfo info{"servo",
                                 "Servo drive (Section III-C)",
                                 {{"x", "x [rad]", "angle"}, {"x'", "x' [rad/s]", "angular velocity"}},
                                 {{"u", "u [A]", "motor current"}},
                                 0};  // the JSON lists the set-point angles

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{info.title +
                   ": time-optimal feedback through four set points\n"
                   "(2.0, -1.0, 3.0, 0.5 rad at t = 0, 2.5, 5, 7.5 s; 10 s in all).",
               info.program};
  double rate_hz = 200.0;
  double mismatch = 1.15;
  bool noise = false;
  int multi_stage_every = 0;
  examples::Flags flags;  // --solver, --threads, --json, --plot, --csv
  // Fewer than ~4 samples per 2.5 s set point leave nothing to control.
  app.add_option(
         "--rate", rate_hz,
         "sampling rate of the controller (default 200); the step budget is 60% of the period (80% with "
         "--solver native, which runs 1 kHz: --solver native --rate 1000)")
      ->type_name("HZ")
      ->check(CLI::Range(2.0, 1e5));
  app.add_option(
         "--mismatch", mismatch,
         "model mismatch of the simulated plant, 0 < F < 2: inertia J x F, Coulomb friction Fc x (2 - F) "
         "(default 1.15; 1: exact model)")
      ->type_name("F");
  app.add_flag("--noise", noise, "measurement noise, standard deviation 1e-4 rad and 1e-3 rad/s");
  app.add_option(
         "--multi-stage-every", multi_stage_every,
         "a multi-stage step every K samples, run beside the loop; its grid (the minimal number of "
         "interventions for the move at hand) is adopted at a later step (default 0: the fixed 4-node grid)")
      ->type_name("K")
      ->check(CLI::Range(0, 1000000));
  int substeps = 0;
  app.add_option(
         "--substeps", substeps,
         "integrator sub-steps per interval of the controller's model (default 10, RK5; 5 costs half "
         "but misses the target by up to 5e-3 rad on this loop's long moves, 20 passes the verification "
         "on all of them: benchmarks/integrators)")
      ->type_name("N")
      ->check(CLI::Range(1, 1000));
  bool real_time_iteration = false;
  int preparation_iterations = 0;
  app.add_flag(
      "--real-time-iteration", real_time_iteration,
      "real-time iteration (native solver): each sample applies one Newton step of a system prepared "
      "after the previous sample");
  app.add_option("--preparation-iterations", preparation_iterations,
                 "with --real-time-iteration: warm iterations at the predicted state before the "
                 "factorisation (default 0)")
      ->type_name("K")
      ->check(CLI::Range(0, 100));
  examples::add_solver_and_output_flags(app, flags);
  app.callback([&mismatch] {
    if (!(mismatch > 0.0 && mismatch < 2.0)) throw CLI::ValidationError("--mismatch", "must lie in (0, 2)");
  });
  app.footer(
      "A set point is reached if |x - target| < 0.01 rad and |x'| < 0.01 rad/s at the last sample\n"
      "before the next one is commanded (the last sample for the last one).\n\n"
      "exit status: 0 all set points reached, 1 not (or a file could not be written), 2 bad arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster steps)

  // The controller's model: 4 nodes (3 interventions: accelerate, cruise or not, brake).
  mintime::Problem<Servo> problem = mintime::plants::servo_controller_problem();
  if (substeps > 0) problem.substeps = substeps;
  const double sample_time = 1.0 / rate_hz;
  mintime::ControllerOptions<Servo> options(flags.solver.backend);
  options.solver.threads = flags.solver.threads;
  options.regulation.state_scale << 1.0, 5.0;  // 1 rad, the velocity bound
  options.sample_time = sample_time;           // u_0 is held one period: the plan's first interval too
  options.multi_stage.every = multi_stage_every;
  options.real_time.enabled = real_time_iteration;
  options.real_time.preparation_iterations = preparation_iterations;
  // 60% of the sampling period: the library's default 3 ms at 200 Hz (one Ipopt iteration
  // of ~1 ms may run past the budget, and the max step must stay under the period). The
  // native solver's iterations take ~30 us here: 80% of the period.
  options.budgets.step_seconds =
      flags.solver.backend == mintime::SolverBackend::Native ? 0.8 * sample_time : 3.0e-3 * (200.0 / rate_hz);

  // The plant: the same structure with the deliberately wrong parameters.
  Servo plant;
  plant.J *= mismatch;
  plant.Fc *= 2.0 - mismatch;
  mintime::ClosedLoopOptions<Servo> simulation;
  simulation.sample_time = sample_time;
  simulation.duration = 10.0;
  simulation.integrator = mintime::Integrator::RK5;
  simulation.substeps = std::max(1, static_cast<int>(std::lround(sample_time / 1e-3)));  // ~1 ms steps
  if (noise) simulation.measurement_noise << 1e-4, 1e-3;
  std::vector<mintime::TargetCommand<Servo>> targets;  // each set point at rest, 2.5 s apart
  for (const double angle : mintime::plants::servo_set_points())
    targets.push_back({2.5 * static_cast<double>(targets.size()), mintime::StateOf<Servo>(angle, 0.0)});

  mintime::Controller<Servo> controller(problem, options);
  const mintime::ClosedLoopLog<Servo> log =
      mintime::simulate_closed_loop(plant, controller, mintime::StateOf<Servo>::Zero(), targets, simulation);

  const std::string description =
      examples::format("%g Hz, plant J x%g, Fc x%g", rate_hz, mismatch, 2.0 - mismatch) +
      (noise ? ", measurement noise" : "");
  return examples::report_closed_loop(info, flags, description, controller, options, simulation, log,
                                      {{"mismatch", "mismatch", mismatch, "(J x F, Fc x (2 - F))"},
                                       {"noise", "noise", noise ? 1.0 : 0.0, "(1: on)"},
                                       {"multi_stage_every", "multi-stage every",
                                        static_cast<double>(multi_stage_every), "samples (0: fixed grid)"}});
}
