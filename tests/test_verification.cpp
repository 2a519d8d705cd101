// The verification: the fine re-simulation checks the state bounds after every integration
// step, not only at the points where the NLP imposes them, and the solvers refine the check
// points of a plan that crosses a bound between them (adaptive constraint transcription).
// Truth: closed forms of jerk-limited rest-to-rest moves (the S-curves of motion control) and
// of a hand-made plan whose peak lies between its nodes.
#include <cmath>
#include <string>

#include "backends.hpp"
#include "catch.hpp"

#include <mintime/mintime.hpp>
#include <mintime/plants/held_out_plants.hpp>
#include <mintime/plants/zoo_plants.hpp>

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_verification {

using mintime::BoundKind;
using mintime::SolverBackend;
using mintime::Status;
using mintime::plants::DoubleIntegrator;
using mintime::plants::TripleIntegrator;

namespace {

/// x''' = u, |u| <= jerk, |x''| <= acceleration, |x'| <= speed, rest to rest over `distance`.
/// When both limits are reached (speed >= acceleration²/jerk and distance >= speed·(speed /
/// acceleration + acceleration / jerk)) the optimum has 7 arcs (+j, 0, -j, cruise, -j, 0, +j)
/// and T* = distance/speed + speed/acceleration + acceleration/jerk.
mintime::Problem<TripleIntegrator> jerk_limited_move(double distance, double speed, double acceleration,
                                                     double jerk, int intervals) {
  mintime::Problem<TripleIntegrator> p;
  p.target << distance, 0.0, 0.0;
  p.control_lower << -jerk;
  p.control_upper << jerk;
  p.state_lower << -mintime::infinity, -speed, -acceleration;
  p.state_upper << mintime::infinity, speed, acceleration;
  p.intervals = intervals;
  p.substeps = 1;  // RK4 is exact for the cubic pieces
  p.time_guess = 10.0;
  return p;
}

double fine_bound_excess(const mintime::Problem<TripleIntegrator>& p,
                         const mintime::Solution<TripleIntegrator>& sol) {
  const auto check = mintime::resimulate(p, sol, mintime::Integrator::RK4, 4000);
  REQUIRE(check.finite);
  return check.bound_violation;
}

}  // namespace

TEST_CASE("the fine check finds a peak between the nodes, names it and places it", "[verification]") {
  // x'' = u from x = 0 at speed 1 with u = -1 for 2 s: x(t) = t - t²/2 peaks at x = 0.5 at
  // t = 1 and returns to 0. Both nodes lie inside x <= 0.4; the peak breaks it by 0.1.
  mintime::Problem<DoubleIntegrator> p;
  p.start << 0.0, 1.0;
  p.target << 0.0, -1.0;
  p.state_upper << 0.4, mintime::infinity;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.intervals = 1;
  mintime::Solution<DoubleIntegrator> plan;
  plan.status = Status::Solved;
  plan.dt = {2.0};
  plan.u = {mintime::ControlOf<DoubleIntegrator>::Constant(-1.0)};
  plan.s = {p.start, p.target};

  const auto report = mintime::resimulate(p, plan, mintime::Integrator::RK4, 1000);
  REQUIRE(report.finite);
  CHECK(report.target_error < 1e-12);
  CHECK(report.bound_violation == Approx(0.1).margin(1e-9));  // t = 1 is a fine step
  CHECK(report.worst.kind == BoundKind::State);
  CHECK(report.worst.index == 0);
  CHECK(report.worst.upper);
  CHECK(report.worst.interval == 0);
  CHECK(report.worst.time == Approx(1.0).margin(1e-9));
  CHECK(report.worst.between_checks);

  // With one interior check point the peak is a point the NLP imposes the bound at.
  p.interior_checks = 1;
  p.substeps = 2;
  const auto at_check = mintime::resimulate(p, plan, mintime::Integrator::RK4, 1000);
  CHECK(at_check.bound_violation == Approx(0.1).margin(1e-9));
  CHECK_FALSE(at_check.worst.between_checks);

  // The verification refuses the plan, and its message names the bound, the time and the interval.
  p.interior_checks = 0;
  p.substeps = 1;
  mintime::VerificationOptions options;
  const mintime::Verification v = mintime::verify(p, plan, options);
  CHECK_FALSE(v.passed);
  std::string message;
  mintime::describe_failed_verification(v, options, message);
  INFO(message);
  CHECK(message.find("upper bound of x[0]") != std::string::npos);
  CHECK(message.find("t = 1 ") != std::string::npos);
  CHECK(message.find("between check points") != std::string::npos);
}

TEST_CASE("a jerk-limited move reaches T* with default options on its minimal grid", "[verification]") {
  // 10 at speed 2, acceleration 1, jerk 1: T* = 5 + 2 + 1 = 8 on 7 arcs. At the nodes alone a
  // plan can hold the acceleration while the speed rises past its bound inside a long
  // interval (T = 7.456, the speed 2.61); the fine check refuses it and the refined check
  // points lead to the optimum.
  const double optimum = 10.0 / 2.0 + 2.0 / 1.0 + 1.0 / 1.0;
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const auto p = jerk_limited_move(10.0, 2.0, 1.0, 1.0, 7);
    const auto sol = mintime::Solver<TripleIntegrator>(mintime::SolverOptions(backend)).solve(p);
    INFO(mintime::to_string(sol.status)
         << ": " << sol.message << ", T = " << sol.T << ", " << sol.interior_checks << " checks, "
         << sol.verification.refinements << " refinements");
    REQUIRE(mintime::is_success(sol.status));
    CHECK(std::abs(sol.T - optimum) <= 1e-4 * optimum);
    CHECK(fine_bound_excess(p, sol) <= 1e-6);
    CHECK(sol.verification.bound_violation <= 1e-6);
  }
}

TEST_CASE("a speed-limited jerk move without an acceleration limit: 5 arcs, T* = D/v + 2 sqrt(v/j)",
          "[verification]") {
  // Without an acceleration bound the speed limit is reached by a jerk triangle of 2 sqrt(v/j)
  // each way: T* = 4/1 + 2 = 6.
  const double optimum = 4.0 / 1.0 + 2.0 * std::sqrt(1.0 / 1.0);
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    auto p = jerk_limited_move(4.0, 1.0, mintime::infinity, 1.0, 5);
    p.time_guess = 8.0;
    const auto sol = mintime::Solver<TripleIntegrator>(mintime::SolverOptions(backend)).solve(p);
    INFO(mintime::to_string(sol.status)
         << ": " << sol.message << ", T = " << sol.T << ", " << sol.interior_checks << " checks");
    REQUIRE(mintime::is_success(sol.status));
    CHECK(std::abs(sol.T - optimum) <= 1e-4 * optimum);
    CHECK(fine_bound_excess(p, sol) <= 1e-6);
  }
}

TEST_CASE("the multi-stage search finds the jerk-limited move's minimal grid with a plan that holds",
          "[verification][multistage]") {
  const double optimum = 8.0;
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const auto p = jerk_limited_move(10.0, 2.0, 1.0, 1.0, 11);
    mintime::MultiStageSolver<TripleIntegrator> search{mintime::SolverOptions(backend)};
    const auto r = search.solve(p);
    INFO(mintime::to_string(r.solution.status) << ": " << r.solution.message << ", T = " << r.solution.T
                                               << ", " << r.solution.nodes() << " nodes, " << r.message);
    REQUIRE(mintime::is_success(r.solution.status));
    CHECK(r.solution.intervals() == 7);
    CHECK(std::abs(r.solution.T - optimum) <= 1e-4 * optimum);
    CHECK(fine_bound_excess(p, r.solution) <= 1e-6);
  }
}

TEST_CASE("refinement can be switched off, and then the plan is refused, not returned as a success",
          "[verification]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    mintime::SolverOptions options(backend);
    options.verification.max_check_refinements = 0;
    const auto p = jerk_limited_move(10.0, 2.0, 1.0, 1.0, 7);
    const auto sol = mintime::Solver<TripleIntegrator>(options).solve(p);
    INFO(mintime::to_string(sol.status) << ": " << sol.message << ", T = " << sol.T);
    // Whatever the solver found, a success must hold on the fine trajectory.
    if (mintime::is_success(sol.status)) {
      CHECK(fine_bound_excess(p, sol) <= options.verification.bound_tolerance);
    } else {
      CHECK(sol.status == Status::SolvedInaccurate);
      CHECK(sol.message.find("between check points") != std::string::npos);
    }
    CHECK(sol.verification.refinements == 0);
  }
}

TEST_CASE("a control loop pays for the refined check points once", "[verification][control]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const auto p = jerk_limited_move(10.0, 2.0, 1.0, 1.0, 7);
    mintime::ControllerOptions<TripleIntegrator> options(backend);
    options.sample_time = 0.05;
    options.budgets.step_seconds = 1.0;  // budgets that do not bind: the test is about check points
    options.solver.max_wall_seconds = 10.0;
    mintime::Controller<TripleIntegrator> controller(p, options);
    mintime::StateOf<TripleIntegrator> x = p.start;
    int checks_after_first = -1;
    for (int k = 0; k < 20; ++k) {
      const auto step = controller.step(x, p.target, 0.05 * k);
      INFO("step " << k << ": " << mintime::to_string(step.status) << ", " << controller.plan().message);
      REQUIRE(step.status == mintime::StepStatus::Optimal);
      if (k == 0) {
        CHECK(controller.plan().verification.refinements > 0);  // the cold solve refined
        checks_after_first = controller.problem().interior_checks;
        CHECK(checks_after_first > p.interior_checks);
      } else {
        CHECK(controller.plan().verification.refinements == 0);  // the warm steps start with them
        CHECK(controller.problem().interior_checks == checks_after_first);
      }
      x = mintime::integrate_interval(p.plant, mintime::Integrator::RK4, x, step.u, 0.05, 1);
    }
    CHECK(fine_bound_excess(controller.problem(), controller.plan()) <= 1e-4);
  }
}

}  // namespace test_verification
