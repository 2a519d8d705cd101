// The hybrid objective T + w·∫L dt (objective/running_cost.hpp) and the final-state cost:
// the time/energy front of a double integrator against its closed form (Pontryagin), the
// derivatives of a nonlinear running cost against finite differences, and the multi-stage
// search and the controller on problems with a running cost and with path constraints.
#include <cmath>
#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>
#include <mintime/plants/time_energy.hpp>
#include "backends.hpp"
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_objective {

using mintime::Status;
using mintime::plants::TimeEnergyPlant;

TEST_CASE("closed form: the time/energy optimum is continuous at w = 1 and tends to bang-bang",
          "[objective]") {
  const auto below = mintime::plants::time_energy_optimum(1.0 - 1e-9);
  const auto at = mintime::plants::time_energy_optimum(1.0);
  CHECK(std::abs(below.T - std::sqrt(6.0)) < 1e-6);
  CHECK(std::abs(at.T - std::sqrt(6.0)) < 1e-12);
  CHECK(std::abs(below.energy - at.energy) < 1e-6);
  const auto small = mintime::plants::time_energy_optimum(1e-6);
  CHECK(std::abs(small.T - 2.0) < 1e-3);
  CHECK(std::abs(small.energy - 2.0) < 1e-3);
  // The optimum of T + w E over the closed-form family is at its own w (the front's slope).
  for (double w : {0.05, 0.3, 2.0}) {
    const double own = mintime::plants::time_energy_optimum(w).cost(w);
    for (double other : {w * 0.8, w * 1.25}) CHECK(own < mintime::plants::time_energy_optimum(other).cost(w));
  }
}

TEST_CASE("the time/energy front of the double integrator matches the closed form on every backend",
          "[objective]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    mintime::Solver<TimeEnergyPlant> solver{mintime::SolverOptions(backend)};
    for (double w : {0.0, 0.1, 0.5, 1.0, 3.0}) {
      INFO("w = " << w);
      const auto p = mintime::plants::time_energy_problem(w, 20);
      const auto sol = solver.solve(p);
      INFO(sol.message);
      REQUIRE(mintime::is_success(sol.status));
      CHECK(sol.verification.passed);
      const auto best = mintime::plants::time_energy_optimum(w);
      const double energy = mintime::accrued_cost(sol);
      CHECK(std::abs(sol.cost - (sol.T + w * energy)) < 1e-9);
      // A piecewise-constant control is a restriction: never better than the optimum, and
      // within 0.5 % of it on 20 intervals.
      CHECK(sol.cost >= best.cost(w) - 1e-6);
      CHECK(sol.cost <= best.cost(w) * 1.005);
      CHECK(std::abs(sol.T - best.T) < 0.05 * best.T);
      // The re-simulated effort is the integral the NLP reports.
      double effort = 0.0;
      for (int k = 0; k < sol.intervals(); ++k) effort += sol.u[k].squaredNorm() * sol.dt[k];
      CHECK(std::abs(effort - energy) < 1e-6);
    }
  }
}

TEST_CASE("a finer grid approaches the hybrid optimum from above", "[objective]") {
  const double w = 0.5;
  const double best = mintime::plants::time_energy_optimum(w).cost(w);
  double previous = std::numeric_limits<double>::infinity();
  mintime::Solver<TimeEnergyPlant> solver{mintime::SolverOptions(mintime::SolverBackend::Native)};
  for (int intervals : {5, 10, 20, 40}) {
    auto p = mintime::plants::time_energy_problem(w, intervals);
    p.grid = mintime::Grid::Uniform;  // nested grids: each refines the last
    const auto sol = solver.solve(p);
    INFO(intervals << " intervals: " << sol.message);
    REQUIRE(mintime::is_success(sol.status));
    CHECK(sol.cost >= best - 1e-6);
    CHECK(sol.cost <= previous + 1e-9);
    previous = sol.cost;
  }
  CHECK(previous - best < 2e-3);
}

TEST_CASE("a final-state weight alone: maximise the speed reached in a fixed time budget", "[objective]") {
  // Reach x1 = 1 as fast as possible while arriving as fast as possible: cost T - 0.5·v(T),
  // |u| <= 1, v free. Closed form: full thrust, T = sqrt(2), v(T) = sqrt(2).
  mintime::Problem<mintime::plants::DoubleIntegrator> p;
  p.target << 1.0, 0.0;
  p.target_free = {false, true};
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.intervals = 3;
  p.time_guess = 1.5;
  p.final_state_weight << 0.0, -0.5;
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto sol =
        mintime::Solver<mintime::plants::DoubleIntegrator>(mintime::SolverOptions(backend)).solve(p);
    INFO(sol.message);
    REQUIRE(sol.status == Status::Solved);
    CHECK(std::abs(sol.T - std::sqrt(2.0)) < 1e-6);
    CHECK(std::abs(sol.cost - (std::sqrt(2.0) - 0.5 * std::sqrt(2.0))) < 1e-6);
  }
  p.final_state_weight << 0.0, std::nan("");
  const auto bad = mintime::Solver<mintime::plants::DoubleIntegrator>().solve(p);
  CHECK(bad.status == Status::InvalidProblem);
  CHECK(bad.message.find("final_state_weight") != std::string::npos);
}

TEST_CASE("multi-stage: the DC motor's voltage limit and the hybrid objective",
          "[objective][multistage][path]") {
  const double T_star = 6.6888536587;
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    const auto motor = mintime::plants::dc_motor_problem(19);
    const auto r = mintime::MultiStageSolver<mintime::plants::DcMotor>(options).solve(motor);
    INFO(r.message << " / " << r.solution.message);
    REQUIRE(mintime::is_success(r.solution.status));
    CHECK(r.solution.verification.passed);
    CHECK(r.solution.verification.path_violation < 1e-4);
    // On the voltage arc the control varies, so every extra interval buys a little: the search
    // stops where one more buys less than value_tolerance from the solver's local optimum
    // (native 7 nodes, 6.8189; Ipopt 5 nodes, 6.9759, its 6-node solve ending at the same T).
    CHECK(r.solution.T >= T_star - 1e-6);
    CHECK(r.solution.T <= T_star * 1.05);

    // The hybrid objective through the same search: a verified plan, never better than the
    // closed form, and the solves compare costs, not times.
    const auto hybrid = mintime::plants::time_energy_problem(0.5, 19);
    const auto h = mintime::MultiStageSolver<TimeEnergyPlant>(options).solve(hybrid);
    INFO(h.message << " / " << h.solution.message);
    REQUIRE(mintime::is_success(h.solution.status));
    CHECK(h.solution.verification.passed);
    const double best = mintime::plants::time_energy_optimum(0.5).cost(0.5);
    CHECK(h.solution.cost >= best - 1e-6);
    CHECK(h.solution.cost <= best * 1.01);
  }
}

namespace {
/// Budgets by iterations, not wall time: the same steps on a loaded machine or under a sanitizer.
template <class Plant>
void deterministic(mintime::ControllerOptions<Plant>& o) {
  o.budgets.step_seconds = 10.0;
  o.budgets.cold_seconds = 10.0;
  o.solver.max_iterations = 30;
}
}  // namespace

TEST_CASE("controller: closed loops with the voltage limit and with the hybrid objective",
          "[objective][control][path]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    mintime::ClosedLoopOptions<mintime::plants::DcMotor> sim;
    sim.sample_time = 0.02;
    {
      // The motor, 10 % heavier than its model, 0 -> 10 at 50 Hz: the voltage on the real
      // motor stays within its limit and the target is reached.
      const auto model = mintime::plants::dc_motor_problem(6);
      mintime::ControllerOptions<mintime::plants::DcMotor> options(backend);
      options.sample_time = sim.sample_time;
      deterministic(options);
      mintime::Controller<mintime::plants::DcMotor> controller(model, options);
      mintime::plants::DcMotor real;
      real.inertia = 1.1;
      sim.duration = 10.0;
      const auto log =
          mintime::simulate_closed_loop(real, controller, model.start, {{0.0, model.target}}, sim);
      double worst_voltage = 0.0;
      for (const auto& s : log) {
        REQUIRE(s.u.allFinite());
        worst_voltage = std::max(worst_voltage, std::abs(s.u(0) + real.back_emf * s.x(1)));
      }
      INFO("final state " << log.back().x.transpose() << ", largest voltage " << worst_voltage);
      CHECK(std::abs(log.back().x(0) - 10.0) < 0.02);
      CHECK(std::abs(log.back().x(1)) < 0.02);
      CHECK(worst_voltage < 1.5 + 0.02);
    }
    {
      // The hybrid objective in closed loop: the accrued cost is measured as it grows (it
      // shifts the cost by a constant), and the loop reaches the target.
      const auto model = mintime::plants::time_energy_problem(0.5, 8);
      mintime::ControllerOptions<TimeEnergyPlant> options(backend);
      options.sample_time = sim.sample_time;
      deterministic(options);
      mintime::Controller<TimeEnergyPlant> controller(model, options);
      mintime::ClosedLoopOptions<TimeEnergyPlant> loop;
      loop.sample_time = sim.sample_time;
      loop.duration = 5.0;
      const auto log =
          mintime::simulate_closed_loop(model.plant, controller, model.start, {{0.0, model.target}}, loop);
      const auto& end = log.back().x;
      INFO("final state " << end.transpose());
      CHECK(std::abs(end(0) - 1.0) < 0.01);
      CHECK(std::abs(end(1)) < 0.01);
      // The effort spent stays near the optimum's (the loop re-plans from sampled states).
      CHECK(end(2) < 1.2 * mintime::plants::time_energy_optimum(0.5).energy);
      for (const auto& s : log) REQUIRE(s.u.allFinite());
    }
  }
}

}  // namespace test_objective
