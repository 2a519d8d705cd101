// Path constraints h(x, u) on the plant: the same problem written with a box and with a path
// constraint gives the same optimum on every backend; the verification catches a violated
// one; malformed bounds and a NaN constraint give documented statuses. Terminal conditions:
// target tolerances and terminal constraints r(x(T)) against closed-form optima.
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>
#include <mintime/plants/zoo.hpp>
#include "backends.hpp"
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_path_constraints {

using mintime::Status;
using mintime::plants::RocketWithSpeedPath;

namespace {

struct NanPath : mintime::plants::DcMotor {
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
            Eigen::Matrix<T, nh, 1>& h) const {
    using std::sqrt;
    h(0) = u(0) + sqrt(x(1) - 100.0);  // NaN everywhere the motor can be
  }
};

/// The double integrator whose terminal condition is its position alone, r = x1.
struct ReachPosition : mintime::plants::DoubleIntegrator {
  static constexpr int nr = 1;
  template <class T>
  void terminal(const Eigen::Matrix<T, nx, 1>& x, Eigen::Matrix<T, nr, 1>& r) const {
    r(0) = x(0);
  }
};

/// x1 = 4 from rest at 0 with the speed free, |u| <= 1: full thrust, T = sqrt(8).
mintime::Problem<ReachPosition> reach_position_problem(int intervals) {
  mintime::Problem<ReachPosition> p;
  p.target_free = {true, true};
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.terminal_lower << 4.0;
  p.terminal_upper << 4.0;
  p.intervals = intervals;
  p.time_guess = 3.0;
  return p;
}

/// The undamped oscillator that must reach the energy level (x1² + x2²)/2 = 2.
struct ReachEnergy : mintime::plants::HarmonicOscillator {
  static constexpr int nr = 1;
  template <class T>
  void terminal(const Eigen::Matrix<T, nx, 1>& x, Eigen::Matrix<T, nr, 1>& r) const {
    r(0) = 0.5 * (x(0) * x(0) + x(1) * x(1));
  }
};

}  // namespace

TEST_CASE("the rocket's speed bound as a path constraint reproduces T = 7.5541095765 on 4 nodes", "[path]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto p = mintime::plants::rocket_speed_path_problem(3);
    const auto sol = mintime::Solver<RocketWithSpeedPath>(mintime::SolverOptions(backend)).solve(p);
    INFO(sol.message);
    REQUIRE(sol.status == Status::Solved);
    CHECK(std::abs(sol.T - 7.5541095765) < 1e-6);
    CHECK(sol.verification.passed);
    CHECK(sol.verification.path_violation < 1e-6);
  }
}

TEST_CASE("Van der Pol's speed bound as a path constraint with 9 interior checks matches the box", "[path]") {
  auto box = mintime::plants::van_der_pol_problem(4);
  box.interior_checks = 9;
  const auto path = mintime::plants::state_bound_as_path<1>(box);
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto a = mintime::Solver<mintime::plants::VanDerPol>(mintime::SolverOptions(backend)).solve(box);
    const auto b = mintime::Solver<mintime::plants::StateBoundAsPath<mintime::plants::VanDerPol, 1>>(
                       mintime::SolverOptions(backend))
                       .solve(path);
    REQUIRE(a.status == Status::Solved);
    REQUIRE(b.status == Status::Solved);
    CHECK(std::abs(a.T - b.T) < 1e-6);
    // After every fine step, not only at the 9 check points: the arc on the bound bulges past
    // it between them by less than the verification's tolerance.
    CHECK(b.verification.path_violation <= mintime::VerificationOptions{}.bound_tolerance);
    CHECK(b.verification.path_violation == Approx(a.verification.bound_violation).margin(1e-9));
  }
}

TEST_CASE("the verification reports a violated path constraint", "[path][verification]") {
  // The rocket solved without its speed limit runs faster than 1.7: checked against the
  // path-constrained problem, the plan must fail with the violation reported.
  auto free = mintime::plants::rocket_speed_path_problem(3);
  free.path_upper << 10.0;
  const auto fast =
      mintime::Solver<RocketWithSpeedPath>(mintime::SolverOptions(mintime::SolverBackend::Native))
          .solve(free);
  REQUIRE(mintime::is_success(fast.status));
  const auto limited = mintime::plants::rocket_speed_path_problem(3);
  const auto v = mintime::verify(limited, fast, mintime::VerificationOptions{});
  CHECK_FALSE(v.passed);
  CHECK(v.path_violation > 0.1);
  CHECK(v.bound_violation < 1e-6);  // no box is violated
}

TEST_CASE("malformed path bounds are refused, a NaN path constraint is an evaluation error",
          "[path][validation]") {
  auto p = mintime::plants::dc_motor_problem(3);
  p.path_lower << 2.0;  // above the upper bound 1.5
  CHECK(mintime::validate(p).find("path constraint 0") != std::string::npos);
  p = mintime::plants::dc_motor_problem(3);
  p.path_upper << std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(mintime::validate(p).empty());
  p = mintime::plants::dc_motor_problem(3);
  p.path_upper << 1e300;
  CHECK_FALSE(mintime::validate(p).empty());

  mintime::Problem<NanPath> q;
  q.target << 10.0, 0.0;
  q.control_lower << -1.0;
  q.control_upper << 1.0;
  q.path_lower << -1.5;
  q.path_upper << 1.5;
  q.intervals = 3;
  q.time_guess = 8.0;
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto sol = mintime::Solver<NanPath>(mintime::SolverOptions(backend)).solve(q);
    CHECK_FALSE(mintime::is_success(sol.status));
    CHECK((sol.status == Status::EvaluationError || sol.status == Status::NumericalFailure));
    for (const auto& u : sol.u) CHECK(u.allFinite());
  }
}

TEST_CASE("a target tolerance: rest to rest over 4 within 0.5 takes 2*sqrt(3.5)", "[terminal]") {
  auto p = mintime::plants::double_integrator_problem(4.0, mintime::infinity);
  p.intervals = 2;
  p.time_guess = 3.0;
  p.target_tolerance << 0.5, 0.0;  // the position within 0.5, the speed exactly 0
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto sol =
        mintime::Solver<mintime::plants::DoubleIntegrator>(mintime::SolverOptions(backend)).solve(p);
    REQUIRE(mintime::is_success(sol.status));
    CHECK(std::abs(sol.T - 2.0 * std::sqrt(3.5)) < 1e-6);
    CHECK(std::abs(sol.s.back()(0) - 3.5) < 1e-6);
    CHECK(sol.verification.target_error < 1e-6);
  }
  p.target_tolerance << -0.1, 0.0;
  CHECK(mintime::validate(p).find("target_tolerance") != std::string::npos);
}

TEST_CASE("multi-stage with a terminal constraint: from 20 nodes to the one interval of full thrust",
          "[terminal][multistage]") {
  // r = x1 = 4, the speed free: the optimum is one arc (u = 1, T = sqrt(8)), so n* = 2 nodes.
  const auto p = reach_position_problem(19);
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto r = mintime::MultiStageSolver<ReachPosition>(mintime::SolverOptions(backend)).solve(p);
    INFO(r.message << " / " << r.solution.message);
    REQUIRE(mintime::is_success(r.solution.status));
    CHECK(r.solution.nodes() == 2);
    CHECK(std::abs(r.solution.T - std::sqrt(8.0)) < 1e-6);
    CHECK(r.solution.verification.passed);
  }
}

TEST_CASE("terminal constraints: a position alone, an energy level", "[terminal]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    {  // r = x1 = 4 with the speed free: full thrust, T = sqrt(8)
      const auto p = reach_position_problem(1);
      const auto sol = mintime::Solver<ReachPosition>(mintime::SolverOptions(backend)).solve(p);
      REQUIRE(mintime::is_success(sol.status));
      CHECK(std::abs(sol.T - std::sqrt(8.0)) < 1e-6);
      CHECK(std::abs(sol.s.back()(0) - 4.0) < 1e-6);
    }
    {  // from rest at (-1, 0) to energy 2 (radius 2): u = +1 maximises dE/dt = x2·u while x2 > 0,
      // along the circle about (1, 0) of radius 2, r² = 5 - 4 cos t = 4 at T = acos(1/4)
      mintime::Problem<ReachEnergy> p;
      p.start << -1.0, 0.0;
      p.target_free = {true, true};
      p.control_lower << -1.0;
      p.control_upper << 1.0;
      p.terminal_lower << 2.0;
      p.terminal_upper << 2.0;
      p.intervals = 1;
      p.substeps = 50;
      p.time_guess = 2.0;
      const auto sol = mintime::Solver<ReachEnergy>(mintime::SolverOptions(backend)).solve(p);
      INFO(mintime::to_string(sol.status) << " T = " << sol.T);
      REQUIRE(mintime::is_success(sol.status));
      CHECK(std::abs(sol.T - std::acos(0.25)) < 1e-6);
      CHECK(std::abs(0.5 * sol.s.back().squaredNorm() - 2.0) < 1e-6);
      // Checked against a demand the plan does not meet, the verification says so.
      auto harder = p;
      harder.terminal_lower << 3.0;
      harder.terminal_upper << 3.0;
      const auto v = mintime::verify(harder, sol, mintime::VerificationOptions{});
      CHECK_FALSE(v.passed);
      CHECK(v.target_error > 0.9);
    }
  }
  auto bad = mintime::Problem<ReachEnergy>{};
  bad.terminal_lower << 3.0;
  bad.terminal_upper << 2.0;
  CHECK(mintime::validate(bad).find("terminal constraint 0") != std::string::npos);
}

}  // namespace test_path_constraints
