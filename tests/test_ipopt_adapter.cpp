// What only the Ipopt adapter has: its warm starts, finite-difference and limited-memory
// Hessians, its statuses for budgets and failures, a rejected Ipopt option. The paper's
// problems on every backend are in test_paper_problems.cpp.
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include "catch.hpp"

#include "broken_plant.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_ipopt_adapter {

using mintime::Derivatives;
using mintime::Grid;
using mintime::Integrator;
using mintime::Status;
using mintime::plants::Rocket;
using mintime::plants::Servo;
using mintime::plants::VanDerPol;

namespace {

template <class Plant>
mintime::Solution<Plant> solve(
    const mintime::Problem<Plant>& p,
    mintime::SolverOptions options = mintime::SolverOptions(mintime::SolverBackend::Ipopt)) {
  return mintime::IpoptSolver<Plant>(options).solve(p);
}

}  // namespace

TEST_CASE("the Ipopt adapter on the 4-node rocket: warm starts and every derivative mode",
          "[solve][rocket]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);  // RK5, 4 sub-steps
  const auto sol = solve(p);
  REQUIRE(sol.status == Status::Solved);
  SECTION("a primal-dual warm start converges at once to the same plan") {
    mintime::IpoptSolver<Rocket> solver;
    const auto cold = solver.solve(p);
    const auto warm = solver.solve(p, cold);
    REQUIRE(warm.status == Status::Solved);
    CHECK(warm.iterations <= 3);
    CHECK(warm.T == Approx(cold.T).epsilon(1e-7));  // within the solver tolerance
  }
  SECTION("finite differences and the limited-memory Hessian reach the same T") {
    for (auto mode : {Derivatives::FiniteDifference, Derivatives::LimitedMemory}) {
      mintime::SolverOptions o(mintime::SolverBackend::Ipopt);
      o.derivatives = mode;
      const auto other = solve(p, o);
      INFO(mintime::to_string(mode));
      REQUIRE(other.status == Status::Solved);
      CHECK(other.T == Approx(sol.T).epsilon(1e-6));
    }
  }
}

TEST_CASE("solver failures map to documented statuses", "[solve][status]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  SECTION("iteration limit") {
    mintime::SolverOptions o(mintime::SolverBackend::Ipopt);
    o.max_iterations = 2;
    CHECK(solve(p, o).status == Status::MaxIterations);
  }
  SECTION("CPU-time budget") {
    // Ipopt reads user CPU time, which Linux splits from system time by sampling at the
    // scheduler tick: a solve of a few milliseconds can see none pass. Fine integration
    // makes every iteration long enough for the budget to be seen to run out.
    auto slow = p;
    slow.substeps = 2000;
    mintime::SolverOptions o(mintime::SolverBackend::Ipopt);
    o.ipopt.max_cpu_seconds = 1e-9;
    CHECK(solve(slow, o).status == Status::TimeLimit);
  }
  SECTION("wall-clock budget") {
    mintime::SolverOptions o(mintime::SolverBackend::Ipopt);
    o.max_wall_seconds = 1e-9;
    const auto sol = solve(p, o);
    CHECK(sol.status == Status::TimeLimit);
    CHECK(sol.iterations <= 1);
  }
  SECTION("a plant that returns NaN stops cleanly") {
    const auto sol = solve(broken_plant_problem());
    INFO(sol.message);
    CHECK(sol.status == Status::EvaluationError);
  }
  SECTION("an unreachable target is reported as infeasible") {
    // One constant thrust cannot bring the rocket from rest to rest at s = 10.
    // With ΔT unbounded the iterates may instead run off to ever longer intervals
    // (Status::NumericalFailure, "iterates diverging"); a finite ΔT_max rules that out.
    auto q = p;
    q.intervals = 1;
    q.interval_max = 20.0;
    const auto sol = solve(q);
    INFO(sol.message);
    CHECK(sol.status == Status::Infeasible);
  }
  SECTION("a bad Ipopt option is an error, not a crash") {
    mintime::SolverOptions o(mintime::SolverBackend::Ipopt);
    o.ipopt.linear_solver = "no-such-solver";
    const auto sol = solve(p, o);
    CHECK_FALSE(mintime::is_success(sol.status));
  }
}

}  // namespace test_ipopt_adapter
