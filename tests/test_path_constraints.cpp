// Path constraints h(x, u) on the plant: the same problem written with a box and with a path
// constraint gives the same optimum on every backend; the verification catches a violated
// one; malformed bounds and a NaN constraint give documented statuses.
#include "backends.hpp"
#include "catch.hpp"
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>

using mintime::Status;
using mintime::plants::RocketWithSpeedPath;

namespace {

struct VanDerPolSpeedPath : mintime::plants::VanDerPol {
  static constexpr int nh = 1;
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>&, Eigen::Matrix<T, nh, 1>& h) const {
    h(0) = x(1);
  }
};

struct NanPath : mintime::plants::DcMotor {
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u, Eigen::Matrix<T, nh, 1>& h) const {
    using std::sqrt;
    h(0) = u(0) + sqrt(x(1) - 100.0);  // NaN everywhere the motor can be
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
  mintime::Problem<VanDerPolSpeedPath> path;
  path.start = box.start;
  path.target = box.target;
  path.control_lower = box.control_lower;
  path.control_upper = box.control_upper;
  path.path_lower << box.state_lower[1];
  path.path_upper << box.state_upper[1];
  path.intervals = box.intervals;
  path.substeps = box.substeps;
  path.interior_checks = box.interior_checks;
  path.time_guess = box.time_guess;
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO(mintime::to_string(backend));
    const auto a = mintime::Solver<mintime::plants::VanDerPol>(mintime::SolverOptions(backend)).solve(box);
    const auto b = mintime::Solver<VanDerPolSpeedPath>(mintime::SolverOptions(backend)).solve(path);
    REQUIRE(a.status == Status::Solved);
    REQUIRE(b.status == Status::Solved);
    CHECK(std::abs(a.T - b.T) < 1e-6);
    CHECK(b.verification.path_violation < 1e-6);
  }
}

TEST_CASE("the verification reports a violated path constraint", "[path][verification]") {
  // The rocket solved without its speed limit runs faster than 1.7: checked against the
  // path-constrained problem, the plan must fail with the violation reported.
  auto free = mintime::plants::rocket_speed_path_problem(3);
  free.path_upper << 10.0;
  const auto fast = mintime::Solver<RocketWithSpeedPath>(mintime::SolverOptions(mintime::SolverBackend::Native)).solve(free);
  REQUIRE(mintime::is_success(fast.status));
  const auto limited = mintime::plants::rocket_speed_path_problem(3);
  const auto v = mintime::verify(limited, fast, mintime::VerificationOptions{});
  CHECK_FALSE(v.passed);
  CHECK(v.path_violation > 0.1);
  CHECK(v.bound_violation < 1e-6);  // no box is violated
}

TEST_CASE("malformed path bounds are refused, a NaN path constraint is an evaluation error", "[path][validation]") {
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
