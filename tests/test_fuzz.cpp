// Seeded fuzzing of everything a user hands the library: Problem fields, solver options and
// controller inputs drawn from NaN, ±inf, huge, tiny, zero, negative and ordinary values,
// inconsistent bounds and zero-length intervals. Every answer must be a documented status
// (never a crash, an exception or a hang), every success must survive the independent
// re-simulation, and every returned control must be finite. CI runs this under ASan/UBSan.
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/zoo.hpp>
#include <random>
#include "backends.hpp"
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_fuzz {

using mintime::SolverBackend;
using mintime::Status;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// A value from the hostile set one time in `rate`, otherwise `ordinary`.
class Hostile {
 public:
  explicit Hostile(unsigned seed, int rate = 3) : rng_(seed), rate_(rate) {}
  double value(double ordinary) {
    static constexpr double special[] = {nan, inf, -inf, 1e300, -1e300, 1e-300, 0.0, -1.0, 1e-12, 1e12};
    if (std::uniform_int_distribution<int>(0, rate_ - 1)(rng_) != 0) return ordinary;
    return special[std::uniform_int_distribution<std::size_t>(0, std::size(special) - 1)(rng_)];
  }
  int integer(int ordinary, int lo, int hi) {
    if (std::uniform_int_distribution<int>(0, 3)(rng_) != 0) return ordinary;
    return std::uniform_int_distribution<int>(lo, hi)(rng_);
  }
  bool coin() { return std::uniform_int_distribution<int>(0, 1)(rng_) == 1; }

 private:
  std::mt19937 rng_;
  int rate_;
};

template <class Plant>
void check_documented(const mintime::Problem<Plant>& p, const mintime::Solution<Plant>& s) {
  INFO(mintime::to_string(s.status) << ": " << s.message);
  CHECK(std::string(mintime::to_string(s.status)) != "unknown");
  if (mintime::is_success(s.status)) {
    const auto check = mintime::resimulate(p, s);
    CHECK(check.finite);
    CHECK(check.target_error <= 1e-3);
    CHECK(check.bound_violation <= 1e-4);
    CHECK(std::isfinite(s.T));
  } else {
    CHECK_FALSE(s.message.empty());
  }
  for (const auto& u : s.u) CHECK(u.allFinite());
}

/// The pendulum swing-up with hostile fields.
mintime::Problem<mintime::plants::Pendulum> hostile_pendulum(Hostile& h) {
  auto p = mintime::plants::zoo_pendulum_swing_up().problem;
  p.start << h.value(0.0), h.value(0.0);
  p.target << h.value(3.14159), h.value(0.0);
  p.target_free = {h.coin() && h.coin(), h.coin() && h.coin()};
  p.control_lower << h.value(-0.5);
  p.control_upper << h.value(0.5);
  p.state_lower << h.value(-mintime::infinity), h.value(-mintime::infinity);
  p.state_upper << h.value(mintime::infinity), h.value(mintime::infinity);
  p.interval_min = h.value(0.0);
  p.interval_max = h.value(mintime::infinity);
  p.first_interval_min = h.value(0.0);
  p.time_guess = h.value(8.0);
  p.control_weight << h.value(0.0);
  p.control_reference << h.value(0.0);
  p.intervals = h.integer(3, -2, 30);
  p.substeps = h.integer(20, -1, 60);
  p.interior_checks = h.integer(0, -1, 4);
  if (h.coin() && h.coin()) p.grid = mintime::Grid::Uniform;
  return p;
}

}  // namespace

TEST_CASE("fuzz: hostile problem fields give a documented status on every backend", "[fuzz]") {
  for (SolverBackend backend : tests::backends()) {
    DYNAMIC_SECTION(mintime::to_string(backend)) {
      Hostile h(2026, /*rate=*/8);  // ~17 fields: one in eight keeps some problems valid
      mintime::SolverOptions options(backend);
      options.max_wall_seconds = 0.3;  // a hostile problem may be slow, never endless
      options.max_iterations = 300;
      mintime::Solver<mintime::plants::Pendulum> solver(options);
      int invalid = 0;
      const int cases = 80;
      for (int i = 0; i < cases; ++i) {
        const auto p = hostile_pendulum(h);
        const auto s = solver.solve(p);
        INFO("case " << i << ": " << mintime::to_string(s.status) << ", " << s.message
                     << " | validate: " << mintime::validate(p));
        INFO("start " << p.start.transpose() << " target " << p.target.transpose() << " u ["
                      << p.control_lower[0] << ", " << p.control_upper[0] << "] x_lo "
                      << p.state_lower.transpose() << " x_hi " << p.state_upper.transpose() << " dt ["
                      << p.interval_min << ", " << p.interval_max << "] first " << p.first_interval_min
                      << " guess " << p.time_guess << " w " << p.control_weight[0] << " ref "
                      << p.control_reference[0] << " K " << p.intervals << " sub " << p.substeps << " checks "
                      << p.interior_checks << " free " << p.target_free[0] << p.target_free[1]);
        check_documented(p, s);
        invalid += s.status == Status::InvalidProblem;
        // validate() is the gate: whatever it accepts reaches the solver, whatever it refuses does not.
        CHECK((s.status == Status::InvalidProblem) == !mintime::validate(p).empty());
      }
      INFO(invalid << " of " << cases << " refused");
      CHECK(invalid > 10);          // the generator does produce refusals
      CHECK(invalid < cases - 15);  // and problems that reach the solver
    }
  }
}

TEST_CASE("fuzz: hostile solver options are refused or solve", "[fuzz]") {
  for (SolverBackend backend : tests::backends()) {
    DYNAMIC_SECTION(mintime::to_string(backend)) {
      Hostile h(7);
      const auto p = mintime::plants::zoo_double_integrator().problem;
      for (int i = 0; i < 40; ++i) {
        mintime::SolverOptions o(backend);
        o.tolerance = h.value(1e-8);
        o.constraint_tolerance = h.value(1e-8);
        o.acceptable_tolerance = h.value(1e-6);
        o.acceptable_iterations = h.integer(15, -1, 3);
        o.max_iterations = h.integer(3000, -1, 5);
        o.max_wall_seconds = h.value(0.3);
        if (!(o.max_wall_seconds < 1.0))
          o.max_wall_seconds = o.max_wall_seconds >= 0 ? 0.3 : o.max_wall_seconds;
        o.mu_init = h.value(0.1);
        o.bound_push = h.value(1e-2);
        o.trajectory_mu_init = h.value(1e-3);
        o.warm_start_bound_push = h.value(1e-6);
        o.threads = h.integer(1, -1, 3);
        o.verification.substeps_factor = h.integer(20, -1, 2);
        o.verification.target_tolerance = h.value(1e-4);
        const auto s = mintime::Solver<mintime::plants::DoubleIntegrator>(o).solve(p);
        check_documented(p, s);
        CHECK((s.status == Status::InvalidOptions) == !mintime::validate(o).empty());
      }
    }
  }
}

TEST_CASE("fuzz: hostile controller inputs keep the control finite and within bounds", "[fuzz][control]") {
  for (SolverBackend backend : tests::backends()) {
    DYNAMIC_SECTION(mintime::to_string(backend)) {
      Hostile h(99);
      auto problem = mintime::plants::zoo_double_integrator().problem;
      problem.intervals = 3;
      mintime::ControllerOptions<mintime::plants::DoubleIntegrator> options(backend);
      options.sample_time = 0.02;
      options.budgets.step_seconds = 5e-3;
      options.budgets.cold_seconds = 0.2;
      mintime::Controller<mintime::plants::DoubleIntegrator> controller(problem, options);
      double now = 0.0;
      for (int i = 0; i < 120; ++i) {
        const Eigen::Vector2d measured(h.value(4.0 * i / 120.0), h.value(0.5));
        const Eigen::Vector2d target(h.value(4.0), h.value(0.0));
        now += h.coin() ? 0.02 : h.value(0.02);  // NaN, ±inf, huge and backwards times too
        const auto step = controller.step(measured, target, now);
        INFO("step " << i << ": " << mintime::to_string(step.status));
        REQUIRE(step.u.allFinite());
        CHECK(step.u[0] >= problem.control_lower[0]);
        CHECK(step.u[0] <= problem.control_upper[0]);
        CHECK(std::string(mintime::to_string(step.status)) != "unknown");
        if (!std::isfinite(now) || std::abs(now) > 1e6) now = 0.02 * i;  // a clock that recovers
      }
    }
  }
}

TEST_CASE("fuzz: a controller built on a problem with inconsistent bounds never returns a non-finite control",
          "[fuzz][control]") {
  for (SolverBackend backend : tests::backends()) {
    DYNAMIC_SECTION(mintime::to_string(backend)) {
      Hostile h(5);
      for (int i = 0; i < 20; ++i) {
        auto problem = hostile_pendulum(h);
        mintime::ControllerOptions<mintime::plants::Pendulum> options(backend);
        options.sample_time = 0.05;
        options.budgets.step_seconds = 5e-3;
        options.budgets.cold_seconds = 0.1;
        mintime::Controller<mintime::plants::Pendulum> controller(problem, options);
        for (int k = 0; k < 3; ++k) {
          const auto step =
              controller.step(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(3.14159, 0.0), 0.05 * k);
          INFO("case " << i << " step " << k << ": " << mintime::to_string(step.status) << ", "
                       << mintime::validate(problem));
          CHECK(step.u.allFinite());
        }
      }
    }
  }
}

}  // namespace test_fuzz
