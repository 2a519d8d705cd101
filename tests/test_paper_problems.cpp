// The paper's problems on every backend this build has (tests/backends.hpp), checked against
// the paper's values and against an independent fine re-simulation of the returned controls;
// bad input refused alike. What only the Ipopt adapter has is in test_ipopt_adapter.cpp.
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include "backends.hpp"
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_paper_problems {

using mintime::Grid;
using mintime::Integrator;
using mintime::SolverBackend;
using mintime::Status;
using mintime::plants::Rocket;

namespace {

template <class Plant>
mintime::Solution<Plant> solve(const mintime::Problem<Plant>& p, mintime::SolverOptions options) {
  return mintime::Solver<Plant>(options).solve(p);
}

// The returned controls, applied from the start state with RK4 and >= 1000 steps per interval
// (independent of the NLP's integrator and nodes), must reach the target and respect the bounds
// after every step within the verification's tolerance (1e-4): where a state rides its bound
// (Van der Pol's |x'| <= 0.8 arc) a piecewise-constant control bulges past it between the check
// points, by up to 1e-4 once the solver has refined them, and by up to 3e-2 before.
template <class Plant>
void check_resimulation(const mintime::Problem<Plant>& p, const mintime::Solution<Plant>& sol) {
  const auto report = mintime::resimulate(p, sol);
  INFO("target error " << report.target_error << ", bound violation " << report.bound_violation);
  CHECK(report.finite);
  CHECK(report.target_error < 1e-3);
  CHECK(report.bound_violation <= mintime::VerificationOptions{}.bound_tolerance);
}

template <class Plant>
mintime::Problem<Plant> euler(mintime::Problem<Plant> p) {
  p.integrator = Integrator::Euler;
  p.substeps = 1;
  return p;
}

}  // namespace

TEST_CASE("rocket, uniform grid with 76 nodes and forward Euler: the paper's reference T",
          "[paper][rocket]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    const auto p = euler(mintime::plants::rocket_problem(75, Grid::Uniform));
    const auto sol = solve(p, options);
    // Ipopt converges, but forward Euler with 0.1 s steps misses the target by ~8e-3 when the
    // controls are re-simulated accurately: the built-in verification must flag that.
    REQUIRE(sol.status == Status::SolvedInaccurate);
    CHECK(sol.verification.performed);
    CHECK(sol.verification.target_error > 1e-3);
    CHECK(sol.message.find("re-simulated plan misses the target") != std::string::npos);
    CHECK(sol.nodes() == 76);
    CHECK(sol.intervals() == 75);
    CHECK(sol.T == Approx(7.5537).margin(5e-4));
    CHECK(sol.max_violation < 1e-6);
    for (double dt : sol.dt) CHECK(dt == Approx(sol.T / 75).epsilon(1e-12));
  }
}

TEST_CASE("rocket, dynamic grid with 4 nodes: accelerate, cruise on the velocity bound, brake",
          "[paper][rocket]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);  // RK5, 4 sub-steps
    const auto sol = solve(p, options);
    REQUIRE(sol.status == Status::Solved);
    CHECK(sol.nodes() == 4);
    CHECK(sol.T == Approx(7.5541).margin(5e-4));
    CHECK(sol.u[0](0) == Approx(1.0).margin(1e-6));
    CHECK(sol.u[1](0) == Approx(0.02 * 1.7 * 1.7).margin(1e-3));
    CHECK(sol.u[2](0) == Approx(-1.0).margin(1e-6));
    CHECK(sol.s[1](1) == Approx(1.7).margin(1e-6));  // cruise starts on the bound
    CHECK(sol.s[3](0) == Approx(10.0).margin(1e-8));
    CHECK(sol.s[3](2) < 1.0);  // the free final mass was burnt
    CHECK(sol.verification.performed);
    CHECK(sol.verification.passed);
    CHECK(sol.verification.target_error < 1e-6);
    check_resimulation(p, sol);
  }
}

TEST_CASE("rocket, uniform grid with 4 nodes is feasible but slower than the dynamic grid",
          "[paper][rocket]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    const auto sol = solve(mintime::plants::rocket_problem(3, Grid::Uniform), options);
    REQUIRE(sol.status == Status::Solved);
    CHECK(sol.T > 7.6);
  }
}

TEST_CASE("Van der Pol, uniform grid with 20 nodes and forward Euler: the paper's T = 1.8087 s",
          "[paper][vdp]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    auto p = euler(mintime::plants::van_der_pol_problem(19, Grid::Uniform));
    const auto sol = solve(p, options);
    REQUIRE(sol.status == Status::SolvedInaccurate);  // Euler x1 again: flagged by the re-simulation
    CHECK(sol.nodes() == 20);
    CHECK(sol.T == Approx(1.8087).margin(5e-4));
    DYNAMIC_SECTION("with the check switched off the same plan is a plain success ("
                    << mintime::to_string(backend) << ")") {
      mintime::SolverOptions o(backend);
      o.verification.enabled = false;
      const auto unchecked = solve(p, o);
      CHECK(unchecked.status == Status::Solved);
      CHECK_FALSE(unchecked.verification.performed);
      CHECK(unchecked.T == Approx(sol.T).epsilon(1e-12));
    }
  }
}

TEST_CASE("accurate integration: returned controls survive an independent fine re-simulation",
          "[paper][resimulation]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    DYNAMIC_SECTION("rocket, uniform grid with 21 nodes, RK4 (" << mintime::to_string(backend) << ")") {
      auto p = mintime::plants::rocket_problem(20, Grid::Uniform);
      p.integrator = mintime::Integrator::RK4;
      p.substeps = 10;
      const auto sol = solve(p, options);
      REQUIRE(sol.status == Status::Solved);
      CHECK(sol.T > 7.5);
      check_resimulation(p, sol);
    }
    DYNAMIC_SECTION("Van der Pol, dynamic grid with 5 nodes, |x'| <= 0.8 checked at 9 interior points ("
                    << mintime::to_string(backend) << ")") {
      auto p = mintime::plants::van_der_pol_problem(4, Grid::Dynamic);
      p.interior_checks = 9;
      const auto sol = solve(p, options);
      REQUIRE(sol.status == Status::Solved);
      // From the paper's guess this grid has several local minima (about 1.837 and 2.26 s);
      // none can beat the 5-node optimum of 1.7957 s, which the multi-stage resizer reaches.
      CHECK(sol.T > 1.795);
      check_resimulation(p, sol);
    }
    DYNAMIC_SECTION("Van der Pol, uniform grid with 20 nodes, RK4 (" << mintime::to_string(backend) << ")") {
      auto p = mintime::plants::van_der_pol_problem(19, Grid::Uniform);
      p.substeps = 10;
      p.interior_checks = 1;
      const auto sol = solve(p, options);
      REQUIRE(sol.status == Status::Solved);
      check_resimulation(p, sol);
    }
    DYNAMIC_SECTION("servo, dynamic grid with 4 nodes, RK5 (" << mintime::to_string(backend) << ")") {
      const auto p = mintime::plants::servo_problem(0.0, 3.0, 3);
      const auto sol = solve(p, options);
      REQUIRE(sol.status == Status::Solved);
      check_resimulation(p, sol);
    }
  }
}

TEST_CASE("bad input is refused with a status and a message, never solved", "[paper][validation]") {
  for (SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    const mintime::SolverOptions options(backend);
    auto p = mintime::plants::rocket_problem();
    auto refused = [&](const mintime::Problem<Rocket>& q) {
      const auto sol = solve(q, options);
      INFO(sol.message);
      CHECK(sol.status == Status::InvalidProblem);
      CHECK(sol.message.find("invalid problem") != std::string::npos);
      CHECK(sol.u.empty());
    };
    {
      auto q = p;
      q.start(0) = std::numeric_limits<double>::quiet_NaN();
      refused(q);
    }
    {
      auto q = p;
      q.target(1) = 3.0;
      refused(q);
    }
    {
      auto q = p;
      q.state_lower(1) = 2.0;
      refused(q);
    }
    {
      auto q = p;
      q.intervals = 0;
      refused(q);
    }
    {
      auto q = p;
      q.substeps = 0;
      refused(q);
    }
    {
      auto q = p;
      q.interval_max = 0.0;
      refused(q);
    }
  }
}

}  // namespace test_paper_problems
