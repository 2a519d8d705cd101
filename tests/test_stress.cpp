// A short, deterministic subset of benchmarks/stress: random problems from a seeded generator,
// each answer verified or refused with a documented status.
#include <mintime/mintime.hpp>
#include <mintime/plants/held_out_plants.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <random>
#include "backends.hpp"
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_stress {

namespace {

template <class Plant>
void check_answer(const mintime::Problem<Plant>& p, const mintime::Solution<Plant>& s) {
  INFO(mintime::to_string(s.status) << ": " << s.message);
  if (mintime::is_success(s.status)) {
    // A success must survive an independent fine re-simulation: no wrong successes.
    const auto check = mintime::resimulate(p, s);
    CHECK(check.finite);
    CHECK(check.target_error <= 1e-3);
    CHECK(check.bound_violation <= 1e-4);
  } else {
    CHECK_FALSE(s.message.empty());  // every failure says why
  }
  for (const auto& u : s.u) CHECK(u.allFinite());
}

/// 12 random rocket problems, every fourth made unreachable by a short ΔT_max.
void check_random_rockets(const mintime::SolverOptions& options) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  mintime::Solver<mintime::plants::Rocket> solver(options);
  int successes = 0, refused = 0;
  for (int i = 0; i < 12; ++i) {
    auto p = mintime::plants::rocket_controller_problem();
    p.interval_max = i % 4 == 3 ? 0.05 : 20.0;  // every fourth: 3 intervals of 0.05 s cannot reach the target
    p.start << 2 * unit(rng), -0.5 + 2.2 * unit(rng), 0.8 + 0.2 * unit(rng);
    p.target << 3 + 12 * unit(rng), i % 3 == 0 ? 1.7 : 0.0, 0.0;  // some targets on the velocity bound
    const auto s = solver.solve(p);
    check_answer(p, s);
    mintime::is_success(s.status) ? ++successes : ++refused;
    if (p.interval_max < 1.0) CHECK_FALSE(mintime::is_success(s.status));
  }
  CHECK(successes >= 6);
  CHECK(refused >= 3);
}

}  // namespace

TEST_CASE("held-out double integrator: random distances and velocity bounds give the closed-form optimum",
          "[stress][held-out]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> distance(-6.0, 6.0), speed(0.5, 2.0);
    mintime::Solver<mintime::plants::DoubleIntegrator> solver{mintime::SolverOptions(backend)};
    for (int i = 0; i < 12; ++i) {
      const double d = distance(rng), vmax = speed(rng);
      const auto p = mintime::plants::double_integrator_problem(d, vmax);
      const auto s = solver.solve(p);
      INFO("d = " << d << ", v_max = " << vmax);
      REQUIRE(mintime::is_success(s.status));
      CHECK(s.T == Approx(mintime::plants::double_integrator_optimal_time(d, vmax)).margin(1e-5));
      check_answer(p, s);
    }
  }
}

TEST_CASE("rocket: random starts and targets, some unreachable, are verified or refused",
          "[stress][rocket]") {
  for (mintime::SolverBackend backend : tests::backends()) {
    INFO("backend " << mintime::to_string(backend));
    check_random_rockets(mintime::SolverOptions(backend));
  }
}

}  // namespace test_stress
