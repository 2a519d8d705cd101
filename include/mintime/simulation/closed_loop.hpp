#pragma once
// mintime/simulation/closed_loop.hpp — a controller driving a simulated plant.
//
//   mintime::plants::Servo truth;  truth.J *= 1.15;              // model mismatch
//   mintime::ClosedLoopOptions<Servo> sim;  sim.sample_time = 0.005;  sim.duration = 10;
//   sim.measurement_noise << 1e-4, 1e-3;
//   auto log = mintime::simulate_closed_loop(truth, controller, x0, {{0.0, target1}, {2.5, target2}}, sim);
//   mintime::write_csv(log, "servo.csv");
//
// The plant is integrated with its own model, integrator and step (it may differ from the
// controller's), the control is held over each sampling period (zero-order hold), the
// controller sees the state plus optional Gaussian noise (seeded, so runs repeat), and an
// optional constant input disturbance is added to the applied control.

#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "../control/controller.hpp"

namespace mintime {

template <class Plant>
struct ClosedLoopOptions {
  double sample_time = 0.005;
  double duration = 10.0;
  Integrator integrator = Integrator::RK5;                    ///< the simulated plant's integrator
  int substeps = 10;                                          ///< plant integration steps per sampling period
  StateOf<Plant> measurement_noise = StateOf<Plant>::Zero();  ///< standard deviation per state
  ControlOf<Plant> input_disturbance = ControlOf<Plant>::Zero();  ///< added to the applied control
  unsigned seed = 1;
  /// After every step, wait for the controller's background multi-stage step to finish
  /// (Controller::wait_for_search): the step that adopts it is then the next one, whatever the
  /// machine's speed, and a run whose wall-clock budgets never bind (step, cold and restart
  /// budgets well above the solves' times) repeats exactly. A real loop does not wait.
  bool wait_for_search = false;
};

/// A target commanded from `time` on.
template <class Plant>
struct TargetCommand {
  double time;
  StateOf<Plant> target;
};

template <class Plant>
struct ClosedLoopSample {
  double t;
  StateOf<Plant> x;         ///< true plant state at t
  StateOf<Plant> target;    ///< commanded target at t
  ControlOf<Plant> u;       ///< control applied on [t, t + sample_time)
  ControlStep<Plant> step;  ///< what the controller reported
};

template <class Plant>
using ClosedLoopLog = std::vector<ClosedLoopSample<Plant>>;

template <class TruePlant, class ModelPlant>
ClosedLoopLog<ModelPlant> simulate_closed_loop(const TruePlant& plant, Controller<ModelPlant>& controller,
                                               StateOf<ModelPlant> x,
                                               const std::vector<TargetCommand<ModelPlant>>& targets,
                                               const ClosedLoopOptions<ModelPlant>& options) {
  static_assert(TruePlant::nx == ModelPlant::nx && TruePlant::nu == ModelPlant::nu,
                "the simulated plant and the controller's model must have the same state and control sizes");
  ClosedLoopLog<ModelPlant> log;
  const int steps = static_cast<int>(options.duration / options.sample_time + 0.5);
  log.reserve(static_cast<std::size_t>(steps));
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::size_t next_target = 0;
  StateOf<ModelPlant> target = targets.empty() ? x : targets.front().target;
  for (int k = 0; k < steps; ++k) {
    const double t = k * options.sample_time;
    while (next_target < targets.size() && targets[next_target].time <= t + 1e-12)
      target = targets[next_target++].target;
    StateOf<ModelPlant> measured = x;
    for (int i = 0; i < ModelPlant::nx; ++i) measured[i] += options.measurement_noise[i] * gauss(rng);
    const ControlStep<ModelPlant> step = controller.step(measured, target, t);
    if (options.wait_for_search) controller.wait_for_search();
    const ControlOf<ModelPlant> applied = step.u + options.input_disturbance;
    log.push_back({t, x, target, applied, step});
    x = integrate_interval(plant, options.integrator, x, applied, options.sample_time, options.substeps);
  }
  return log;
}

/// t, states, targets, controls, step status, solver status, iterations, nodes, T, step_ms.
template <class Plant>
bool write_csv(const ClosedLoopLog<Plant>& log, const std::string& path) {
  std::ofstream f(path);
  if (!f) return false;
  f << "t";
  for (int i = 0; i < Plant::nx; ++i) f << ",x" << i;
  for (int i = 0; i < Plant::nx; ++i) f << ",target" << i;
  for (int i = 0; i < Plant::nu; ++i) f << ",u" << i;
  f << ",step_status,solver_status,iterations,nodes,T,step_ms\n";
  f.precision(10);
  for (const auto& s : log) {
    f << s.t;
    for (int i = 0; i < Plant::nx; ++i) f << ',' << s.x[i];
    for (int i = 0; i < Plant::nx; ++i) f << ',' << s.target[i];
    for (int i = 0; i < Plant::nu; ++i) f << ',' << s.u[i];
    f << ',' << to_string(s.step.status) << ',' << to_string(s.step.solver_status) << ',' << s.step.iterations
      << ',' << s.step.nodes << ',' << s.step.T << ',' << s.step.step_ms << '\n';
  }
  return static_cast<bool>(f);
}

}  // namespace mintime
