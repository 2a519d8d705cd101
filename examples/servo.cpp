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
//   build/examples/servo --json | python3 -m json.tool

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "common/cli.hpp"
#include "common/modes.hpp"

namespace {

using mintime::plants::Servo;

examples::ExampleInfo servo_info() {
  examples::ExampleInfo info;
  info.program = "servo";
  info.title = "Servo drive (Section III-C)";
  info.states = {{"x", "x [rad]", "angle"}, {"x'", "x' [rad/s]", "angular velocity"}};
  info.controls = {{"u", "u [A]", "motor current"}};
  return info;
}

struct ServoSettings {
  examples::Settings output;  ///< json, plot_file, csv_file (mode ClosedLoop)
  double rate_hz = 200.0;
  double mismatch = 1.15;     ///< J *= mismatch, Fc *= 2 - mismatch
  bool noise = false;
};

std::string usage() {
  return "usage: servo [options]\n"
         "Servo drive (Section III-C): time-optimal feedback through four set points\n"
         "(2.0, -1.0, 3.0, 0.5 rad at t = 0, 2.5, 5, 7.5 s; 10 s in all).\n\n"
         "options:\n"
         "  --rate HZ         sampling rate of the controller (default 200); the step budget is\n"
         "                    60% of the period (80% with --solver native), the plant is\n"
         "                    integrated with RK5 at ~1 ms\n"
         "  --solver ipopt|native  NLP solver of the controller (default ipopt where built in,\n"
         "                    else native); native runs\n"
         "                    1 kHz: --solver native --rate 1000\n"
         "  --threads T       threads that integrate the intervals, T >= 1 (default 1)\n"
         "  --mismatch F      model mismatch of the simulated plant, 0 < F < 2: inertia J x F,\n"
         "                    Coulomb friction Fc x (2 - F) (default 1.15; 1: exact model)\n"
         "  --noise           measurement noise, standard deviation 1e-4 rad and 1e-3 rad/s\n"
         "  --csv FILE.csv    write the simulation log (one row per sample)\n"
         "  --plot FILE.png   draw angle, angular velocity and current with gnuplot\n"
         "  --json            print only one JSON object on stdout\n"
         "  --help            show this text\n\n"
         "A set point is reached if |x - target| < 0.01 rad and |x'| < 0.01 rad/s at the last\n"
         "sample before the next one is commanded (the last sample for the last one).\n\n"
         "exit status: 0 all set points reached, 1 not (or a file could not be written),\n"
         "2 bad arguments\n";
}

ServoSettings parse_servo_cli(int argc, char** argv) {
  ServoSettings s;
  s.output.mode = examples::Mode::ClosedLoop;
  const auto arity = [](const std::string& flag) {
    if (flag == "--rate" || flag == "--mismatch" || flag == "--csv" || flag == "--plot" || flag == "--solver" ||
        flag == "--threads")
      return examples::Arity::Value;
    if (flag == "--noise" || flag == "--json" || flag == "--help" || flag == "-h") return examples::Arity::None;
    return examples::Arity::Unknown;
  };
  try {
    examples::walk_arguments(argc, argv, arity, [&](const std::string& flag, const std::string& value) {
      if (flag == "--help" || flag == "-h") {
        std::cout << usage();
        std::exit(0);
      } else if (flag == "--rate") {
        s.rate_hz = examples::parse_double(flag, value, 0.0, 1e4);
      } else if (flag == "--mismatch") {
        s.mismatch = examples::parse_double(flag, value, 0.0, 2.0);
      } else if (flag == "--noise") {
        s.noise = true;
      } else if (flag == "--solver") {
        if (value == "ipopt") s.output.solver = mintime::SolverBackend::Ipopt;
        else if (value == "native") s.output.solver = mintime::SolverBackend::Native;
        else throw examples::ArgumentError("bad value '" + value + "' for --solver (expected ipopt or native)");
      } else if (flag == "--threads") {
        s.output.threads = examples::parse_int(flag, value, 1);
      } else if (flag == "--json") {
        s.output.json = true;
      } else if (flag == "--csv") {
        s.output.csv_file = examples::output_file(flag, value, ".csv");
      } else if (flag == "--plot") {
        s.output.plot_file = examples::output_file(flag, value, ".png");
      }
    });
    // Fewer than ~4 samples per 2.5 s set point leave nothing to control.
    if (s.rate_hz < 2.0) throw examples::ArgumentError("--rate must be >= 2 Hz");
  } catch (const examples::ArgumentError& error) {
    examples::fail("servo", usage(), error.what());
  }
  return s;
}

std::string format(const char* pattern, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  const examples::ExampleInfo info = servo_info();
  const ServoSettings settings = parse_servo_cli(argc, argv);
  mintime::tune_allocator_for_solver();  // keeps Ipopt's workspaces in the heap (faster steps)

  examples::ClosedLoopSetup<Servo, Servo> setup;
  // The controller's model: 4 nodes (3 interventions: accelerate, cruise or not, brake).
  setup.problem = mintime::plants::servo_controller_problem();
  setup.controller.state_scale << 1.0, 5.0;  // 1 rad, the velocity bound
  const double sample_time = 1.0 / settings.rate_hz;
  setup.controller.sample_time = sample_time;  // u_0 is held one period: the plan's first interval too
  // 60% of the sampling period: the library's default 3 ms at 200 Hz (one Ipopt iteration
  // of ~1 ms may run past the budget, and the max step must stay under the period). The
  // native solver's iterations take ~30 us here: 80% of the period.
  setup.controller.step_budget_seconds = settings.output.solver == mintime::SolverBackend::Native
                                             ? 0.8 / settings.rate_hz
                                             : 3.0e-3 * (200.0 / settings.rate_hz);

  // The plant: the same structure with the deliberately wrong parameters.
  setup.plant.J *= settings.mismatch;
  setup.plant.Fc *= 2.0 - settings.mismatch;
  setup.start << 0.0, 0.0;
  const auto at_rest = [](double angle) { return mintime::StateOf<Servo>(angle, 0.0); };
  const auto set_points = mintime::plants::servo_set_points();
  setup.targets.clear();
  for (std::size_t i = 0; i < set_points.size(); ++i) setup.targets.push_back({2.5 * i, at_rest(set_points[i])});
  setup.target_component = 0;  // the JSON lists the set-point angles
  setup.simulation.sample_time = sample_time;
  setup.simulation.duration = 10.0;
  setup.simulation.integrator = mintime::Integrator::RK5;
  setup.simulation.substeps = std::max(1, static_cast<int>(std::lround(sample_time / 1e-3)));  // ~1 ms steps
  if (settings.noise) setup.simulation.measurement_noise << 1e-4, 1e-3;

  std::ostringstream description;
  description << format("%g", settings.rate_hz) << " Hz, plant J x" << format("%g", settings.mismatch) << ", Fc x"
              << format("%g", 2.0 - settings.mismatch) << (settings.noise ? ", measurement noise" : "");
  setup.description = description.str();

  const examples::ExtraValues<Servo> extras = [&](const mintime::ClosedLoopLog<Servo>&) {
    return std::vector<examples::ExtraValue>{{"mismatch", "mismatch", settings.mismatch, "(J x F, Fc x (2 - F))"},
                                             {"noise", "noise", settings.noise ? 1.0 : 0.0, "(1: on)"}};
  };
  return examples::run_closed_loop(info, settings.output, setup, extras);
}
