// dc_motor — a rest-to-rest move of a DC motor under a current and a voltage limit.
//
// x = [angle, speed], x' = [speed, u] with u the current (normalised: unit inertia); |u| <= 1
// is a box, the supply voltage |u + 0.5·x₂| <= 1.5 a path constraint (plants/
// constrained_plants.hpp). From rest at 0 to rest at 10 the optimum is: full current until
// the back-EMF makes the voltage limit bite (x₂ = 1 at t = 1), the voltage-limited arc
// u = 1.5 - 0.5·x₂ (x₂ = 3 - 2·exp(-(t - 1)/2)), then full braking, switching where the arc
// meets the braking parabola: T* = 6.6888536587 s (the derivation is in docs/examples.md).
// On the arc the control varies, so a piecewise-constant plan approaches T* from above as
// intervals are added there; the example shows that convergence.
//
//   build/examples/dc_motor                       # 13 nodes, and the convergence 4 .. 21 nodes
//   build/examples/dc_motor --nodes 6 --json      # one JSON object
//   build/examples/dc_motor --plot /tmp/dc_motor.png
//   build/examples/dc_motor --closed-loop         # feedback at 50 Hz, the motor 10 % heavier

#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/closed_loop_report.hpp"
#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::plants::DcMotor;

const examples::ExampleInfo info{"dc_motor",
                                 "DC motor with a current and a voltage limit",
                                 {{"x1", "angle [rad]", "angle"}, {"x2", "speed [rad/s]", "speed"}},
                                 {{"u", "current", "current (|u| <= 1)"}},
                                 -1,
                                 {{"voltage", "u + 0.5 x2", "supply voltage (|u + 0.5 x2| <= 1.5)"}}};

/// T* from the phases above, solved for the switch time by bisection (independent of the NLP).
double optimal_time() {
  const auto miss = [](double tau) {  // distance covered minus 10 when braking starts tau after t = 1
    const double v = 3.0 - 2.0 * std::exp(-tau / 2.0);
    return 0.5 + 3.0 * tau - 4.0 * (1.0 - std::exp(-tau / 2.0)) + v * v / 2.0 - 10.0;
  };
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) (miss(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  const double tau = 0.5 * (lo + hi);
  return 1.0 + tau + 3.0 - 2.0 * std::exp(-tau / 2.0);
}

/// --closed-loop: the controller on 7 nodes steers a motor with 10 % more inertia than its
/// model from 0 to 10 and back to 4, at 50 Hz; the voltage limit is a path constraint of every
/// step's plan. Reported: the largest voltage the real motor saw.
int closed_loop(const examples::Flags& flags) {
  mintime::Problem<DcMotor> problem =
      mintime::plants::dc_motor_problem(6);  // 7 nodes: the voltage arc needs several
  mintime::ControllerOptions<DcMotor> options(flags.solver.backend);
  options.solver.threads = flags.solver.threads;
  options.regulation.state_scale << 10.0, 3.0;
  options.sample_time = 0.02;
  options.budgets.step_seconds = 0.01;
  mintime::ClosedLoopOptions<DcMotor> simulation;
  simulation.sample_time = 0.02;
  simulation.substeps = 20;
  simulation.duration = 20.0;
  DcMotor motor;
  motor.inertia = 1.1;
  mintime::Controller<DcMotor> controller(problem, options);
  const mintime::ClosedLoopLog<DcMotor> log = mintime::simulate_closed_loop(
      motor, controller, problem.start,
      {{0.0, mintime::StateOf<DcMotor>(10.0, 0.0)}, {10.0, mintime::StateOf<DcMotor>(4.0, 0.0)}}, simulation);
  double voltage = 0.0;
  for (const auto& s : log) voltage = std::max(voltage, std::abs(s.step.u[0] + motor.back_emf * s.x[1]));
  return examples::report_closed_loop(info, flags, "0 to 10 and back to 4 rad, 50 Hz, motor inertia x1.1",
                                      controller, options, simulation, log,
                                      {{"max_voltage", "max voltage", voltage, "(limit 1.5)"}});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{info.title + ": time-optimal rest-to-rest move, 0 to 10 rad.", info.program};
  examples::Flags flags;
  examples::add_solver_and_output_flags(app, flags);
  int nodes = 13;
  app.add_option("--nodes", nodes, "shooting nodes of the reported plan (default 13)")
      ->check(CLI::Range(2, 200));
  bool feedback = false;
  app.add_flag("--closed-loop", feedback,
               "time-optimal feedback at 50 Hz on a motor 10 % heavier than the model");
  app.footer("exit status: 0 solved, 1 not solved or a file could not be written, 2 bad arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();
  if (feedback) return closed_loop(flags);

  const double t_star = optimal_time();
  mintime::Solver<DcMotor> solver(flags.solver);

  // The convergence: 4 nodes (one interval per arc) upwards. Each grid starts from the
  // previous plan with its longest interval split, a feasible start as fast as that plan;
  // where the solve still ends slower (another local optimum of the non-unique grid), the
  // default cold start is tried too and the faster plan kept.
  examples::Json convergence = examples::Json::array();
  mintime::Solution<DcMotor> plan, reported;
  for (int n = 4; n <= std::max(21, nodes); ++n) {
    mintime::Problem<DcMotor> p = mintime::plants::dc_motor_problem(n - 1);
    const double previous = plan.intervals() == 0 ? mintime::infinity : plan.T;
    plan = plan.intervals() == 0 ? solver.solve(p) : solver.solve(p, mintime::grow(plan));
    if (!mintime::is_success(plan.status) || plan.T > previous) {
      mintime::Solution<DcMotor> cold = solver.solve(p);
      if (mintime::is_success(cold.status) && (!mintime::is_success(plan.status) || cold.T < plan.T))
        plan = cold;
    }
    convergence.push_back({{"nodes", n},
                           {"status", mintime::to_string(plan.status)},
                           {"T", plan.T},
                           {"T_minus_T_star", plan.T - t_star}});
    if (n == nodes) reported = plan;
  }
  mintime::Problem<DcMotor> problem = mintime::plants::dc_motor_problem(nodes - 1);
  if (nodes < 4) reported = solver.solve(problem);

  if (!flags.json) {
    std::cout << info.title << "\nT* = " << examples::format("%.10f", t_star)
              << " s (bang to x2 = 1, voltage-limited arc, bang braking)\n\nconvergence (each grid from the "
                 "previous):\n"
              << examples::format("  %5s  %-10s %12s %12s\n", "nodes", "status", "T [s]", "T - T* [s]");
    for (const auto& c : convergence)
      std::cout << examples::format("  %5d  %-10s %12.6f %12.3e\n", c["nodes"].get<int>(),
                                    c["status"].get<std::string>().c_str(), c["T"].get<double>(),
                                    c["T_minus_T_star"].get<double>());
    std::cout << "\nthe plan on " << nodes << " nodes:\n";
  }
  const examples::Json extra{
      {"T_star", t_star}, {"T_relative_error", (reported.T - t_star) / t_star}, {"convergence", convergence}};
  return examples::report(info, flags, problem, reported,
                          static_cast<const mintime::MultiStageResult<DcMotor>*>(nullptr), extra);
}
