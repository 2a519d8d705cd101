#pragma once
// mintime/plants/paper_plants.hpp — the three systems of the paper and their problems,
// shared by examples, tests and benchmarks (and a template for your own plant).
//
//   auto problem = mintime::plants::rocket_problem();   // Section III-A, dynamic grid, 3 intervals
//   problem.intervals = 75;  problem.grid = mintime::Grid::Uniform;  // the 76-node reference
//   auto sol = mintime::IpoptSolver<mintime::plants::Rocket>().solve(problem);
//
// Defaults are the paper's bounds, start and target. The rocket's integration is the cheapest
// that passes the independent re-simulation with margin on all its grids; Van der Pol's
// (RK4 x 50) and the servo's (RK5 x 50) pass it at more cost than needed, and the servo
// controller's model trades some accuracy for speed (benchmarks/integrators,
// docs/performance.md). The paper integrated the rocket and Van
// der Pol with forward Euler at 0.1 s (`integrator = Integrator::Euler, substeps = 1` on the
// rocket's 76-node uniform grid) and the servo with RK5 at 0.1 s.

#include <cmath>

#include "../problem.hpp"

namespace mintime::plants {

/// Free-space rocket, eq. (7): x = [s, v, m], u = thrust.
struct Rocket {
  static constexpr int nx = 3;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = (u(0) - 0.02 * x(1) * x(1)) / x(2);
    dx(2) = -0.01 * u(0) * u(0);
  }
};

/// Van der Pol oscillator, eq. (8): x = [x, x'], u = forcing.
struct VanDerPol {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = -(x(0) * x(0) - 1.0) * x(1) - x(0) + u(0);
  }
};

/// Servo drive with nonlinear friction, eq. (9) with the friction read as
/// Fc·tanh(α·ẋ) + d·ẋ (the paper misplaces a parenthesis); parameters of Section III-C.
/// x = [angle, angular velocity], u = motor current.
struct Servo {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  double k = 9.5e-2, J = 3.39e-2, Fc = 9.39e-2, alpha = 5.37, d = 1.93e-2;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    using std::tanh;
    dx(0) = x(1);
    dx(1) = (4.0 * k * u(0) - (Fc * tanh(alpha * x(1)) + d * x(1))) / J;
  }
};

/// Section III-A: from [0, 0, 1] to s = 10, v = 0 (final mass free); |u| ≤ 1,
/// -0.5 ≤ v ≤ 1.7, m ≥ 0.
inline Problem<Rocket> rocket_problem(int intervals = 3, Grid grid = Grid::Dynamic) {
  Problem<Rocket> p;
  p.start << 0.0, 0.0, 1.0;
  p.target << 10.0, 0.0, 0.0;
  p.target_free = {false, false, true};
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.state_lower << -infinity, -0.5, 0.0;
  p.state_upper << infinity, 1.7, infinity;
  p.intervals = intervals;
  p.grid = grid;
  // RK5 with 4 sub-steps: T as with RK4 x 50 to 3e-8 relative on 2 to 19 intervals, at a
  // fifth of its cost; RK5 x 2 is cheaper, but 5e-6 s off on 2 intervals (the n_crit grid).
  p.integrator = Integrator::RK5;
  p.substeps = 4;
  p.time_guess = 10.0;
  return p;
}

/// The rocket as its closed loops (and the multi-stage tests and benchmark) model it: RK4 with
/// 20 sub-steps per interval, and ΔT_max = 20 s so a shifted plan that cannot reach the
/// target keeps bounded intervals.
inline Problem<Rocket> rocket_controller_problem(int intervals = 3) {
  Problem<Rocket> p = rocket_problem(intervals);
  p.integrator = Integrator::RK4;
  p.substeps = 20;
  p.interval_max = 20.0;
  return p;
}

/// Section III-B: from [0, 0] to [1, 0]; |u| ≤ 1, |x'| ≤ 0.8.
inline Problem<VanDerPol> van_der_pol_problem(int intervals = 4, Grid grid = Grid::Dynamic) {
  Problem<VanDerPol> p;
  p.start << 0.0, 0.0;
  p.target << 1.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.state_lower << -infinity, -0.8;
  p.state_upper << infinity, 0.8;
  p.intervals = intervals;
  p.grid = grid;
  p.integrator = Integrator::RK4;
  p.substeps = 50;
  p.time_guess = 2.0;
  return p;
}

/// Section III-C: angle `from` to `to` at standstill; |u| ≤ 1, |x'| ≤ 5.
inline Problem<Servo> servo_problem(double from = 0.0, double to = 1.0, int intervals = 3) {
  Problem<Servo> p;
  p.start << from, 0.0;
  p.target << to, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.state_lower << -infinity, -5.0;
  p.state_upper << infinity, 5.0;
  p.intervals = intervals;
  p.grid = Grid::Dynamic;
  p.integrator = Integrator::RK5;
  p.substeps = 50;
  p.time_guess = std::max(0.1, 2.0 * std::sqrt(std::abs(to - from) * 0.0339 / (4.0 * 0.095)));
  return p;
}

/// The closed loop of Section III-C as the controller sees it: 4 nodes, RK5 with 10 sub-steps
/// per interval (accurate enough for the loop, cheap enough for its period), ΔT_max = 2 s so a shifted plan
/// that cannot reach the target keeps bounded intervals. Start and target are replaced at
/// every controller step.
inline Problem<Servo> servo_controller_problem() {
  Problem<Servo> p = servo_problem(0.0, 1.0, 3);
  p.substeps = 10;
  p.interval_max = 2.0;
  return p;
}

/// The four set points at standstill of Section III-C (rad), commanded every 2.5 s.
inline std::array<double, 4> servo_set_points() { return {2.0, -1.0, 3.0, 0.5}; }

}  // namespace mintime::plants
