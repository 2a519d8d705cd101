// Integrators against analytic solutions; problem validation.
#include <cmath>
#include <mintime/integrators/integrator.hpp>
#include <mintime/integrators/lockstep.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <mintime/problem.hpp>
#include <vector>
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_integrators {

namespace {

struct Decay {  // x' = -x + u: x(t) = u + (x0 - u) e^{-t}
  static constexpr int nx = 1;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, 1, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 1, 1>& dx) const {
    dx(0) = -x(0) + u(0);
  }
};

struct DoubleIntegrator {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 2, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = u(0);
  }
};

double decay_error(mintime::Integrator method, int substeps) {
  Eigen::Matrix<double, 1, 1> x0(2.0), u(0.5);
  const double dt = 1.3;
  const auto x = mintime::integrate_interval(Decay{}, method, x0, u, dt, substeps);
  return std::abs(x(0) - (0.5 + 1.5 * std::exp(-dt)));
}

}  // namespace

TEST_CASE("forward Euler matches its closed form (1-h)^m", "[integrators]") {
  Eigen::Matrix<double, 1, 1> x0(1.0), u(0.0);
  const auto x = mintime::integrate_interval(Decay{}, mintime::Integrator::Euler, x0, u, 1.0, 4);
  CHECK(x(0) == Approx(std::pow(0.75, 4)).epsilon(1e-14));
}

TEST_CASE("observed convergence order of Euler, RK4 and RK5", "[integrators]") {
  struct Case {
    mintime::Integrator method;
    double order;
  };
  for (auto c : {Case{mintime::Integrator::Euler, 1.0}, Case{mintime::Integrator::RK4, 4.0},
                 Case{mintime::Integrator::RK5, 5.0}}) {
    const double coarse = decay_error(c.method, 8), fine = decay_error(c.method, 16);
    const double observed = std::log2(coarse / fine);
    INFO(mintime::to_string(c.method) << " observed order " << observed);
    CHECK(observed == Approx(c.order).margin(0.35));
  }
  CHECK(decay_error(mintime::Integrator::RK5, 8) < decay_error(mintime::Integrator::RK4, 8));
}

TEST_CASE("RK4 and RK5 are exact on the double integrator; interior checks land at l*dt/(c+1)",
          "[integrators]") {
  for (auto method : {mintime::Integrator::RK4, mintime::Integrator::RK5}) {
    Eigen::Vector2d x0(0.3, -0.2);
    Eigen::Matrix<double, 1, 1> u(0.7);
    const double dt = 2.4;
    std::vector<double> positions;
    const Eigen::Vector2d x = mintime::integrate_interval(
        DoubleIntegrator{}, method, x0, u, dt, 6, 2, [&](int point, const Eigen::Vector2d& xi) {
          CHECK(point == static_cast<int>(positions.size()));
          positions.push_back(xi(0));
        });
    auto exact = [&](double t) { return 0.3 - 0.2 * t + 0.35 * t * t; };
    CHECK(x(0) == Approx(exact(dt)).epsilon(1e-13));
    CHECK(x(1) == Approx(-0.2 + 0.7 * dt).epsilon(1e-13));
    REQUIRE(positions.size() == 2);
    CHECK(positions[0] == Approx(exact(dt / 3)).epsilon(1e-13));
    CHECK(positions[1] == Approx(exact(2 * dt / 3)).epsilon(1e-13));
  }
}

TEST_CASE("the paper's rocket under full thrust follows its closed-form mass", "[integrators][plants]") {
  // m' = -0.01 u^2: with u = 1, m(t) = 1 - 0.01 t exactly (RK4 is exact on linear m).
  Eigen::Vector3d x0(0, 0, 1);
  Eigen::Matrix<double, 1, 1> u(1.0);
  const auto x =
      mintime::integrate_interval(mintime::plants::Rocket{}, mintime::Integrator::RK4, x0, u, 2.0, 20);
  CHECK(x(2) == Approx(0.98).epsilon(1e-13));
  CHECK(x(1) > 0.0);
}

TEST_CASE("problem validation names the offending field", "[validation]") {
  auto p = mintime::plants::rocket_problem();
  CHECK(mintime::validate(p).empty());
  auto expect = [](mintime::Problem<mintime::plants::Rocket> q, const char* fragment) {
    const std::string err = mintime::validate(q);
    INFO(err);
    CHECK(err.find(fragment) != std::string::npos);
  };
  {
    auto q = p;
    q.start(1) = std::nan("");
    expect(q, "start[1] is not finite");
  }
  {
    auto q = p;
    q.target(0) = mintime::infinity;
    expect(q, "target[0] is not finite");
  }
  {
    auto q = p;
    q.start(1) = 2.0;
    expect(q, "start[1] = 2 lies outside");
  }
  {
    auto q = p;
    q.target(1) = -0.6;
    expect(q, "target[1] = -0.6 lies outside");
  }
  {
    auto q = p;
    q.state_lower(1) = 2.0;
    expect(q, "state bound 1");
  }
  {
    auto q = p;
    q.control_lower(0) = 2.0;
    expect(q, "control bound 0");
  }
  {
    auto q = p;
    q.intervals = 0;
    expect(q, "intervals must be >= 1");
  }
  {
    auto q = p;
    q.substeps = 0;
    expect(q, "substeps must be >= 1");
  }
  {
    auto q = p;
    q.interval_max = 0.0;
    expect(q, "interval_max must be > 0");
  }
  {
    auto q = p;
    q.interval_max = -1.0;
    expect(q, "interval_max must be > 0");
  }
  {
    auto q = p;
    q.interval_min = 2.0;
    q.interval_max = 1.0;
    expect(q, "interval_min (2) > interval_max (1)");
  }
  {
    auto q = p;
    q.interior_checks = 3;
    q.substeps = 50;
    expect(q, "multiple of interior_checks + 1");
  }
  {
    auto q = p;
    q.time_guess = 0.0;
    expect(q, "time_guess");
  }
  {
    auto q = p;
    q.target(2) = std::nan("");
    CHECK(mintime::validate(q).empty());
  }  // free component: ignored
}

TEST_CASE("intervals integrated in lockstep equal one-by-one integration bit for bit", "[integrators]") {
  using Plant = mintime::plants::Servo;  // tanh: a latency-bound plant
  using State = mintime::StateOf<Plant>;
  using Control = mintime::ControlOf<Plant>;
  const Plant plant;
  for (const auto method : {mintime::Integrator::Euler, mintime::Integrator::RK4, mintime::Integrator::RK5}) {
    for (int lanes = 1; lanes <= mintime::kLockstepLanes; ++lanes) {
      State x[mintime::kLockstepLanes], start[mintime::kLockstepLanes];
      Control u[mintime::kLockstepLanes];
      double dt[mintime::kLockstepLanes];
      std::vector<State> checks[mintime::kLockstepLanes];
      for (int l = 0; l < lanes; ++l) {
        start[l] = x[l] = State(0.1 * l, -0.3 + 0.2 * l);
        u[l] = Control(0.5 - 0.4 * l);
        dt[l] = 0.2 + 0.05 * l;
      }
      mintime::integrate_in_lockstep(plant, method, lanes, x, u, dt, 12, 2,
                                     [&](int lane, int, const State& xs) { checks[lane].push_back(xs); });
      for (int l = 0; l < lanes; ++l) {
        std::vector<State> expected_checks;
        const State expected =
            mintime::integrate_interval(plant, method, start[l], u[l], dt[l], 12, 2,
                                        [&](int, const State& xs) { expected_checks.push_back(xs); });
        CHECK((x[l] - expected).cwiseAbs().maxCoeff() == 0.0);
        REQUIRE(checks[l].size() == 2);
        for (int p = 0; p < 2; ++p) CHECK((checks[l][p] - expected_checks[p]).cwiseAbs().maxCoeff() == 0.0);
      }
    }
  }
}

}  // namespace test_integrators
