#pragma once
// mintime/plants/constrained_plants.hpp — plants with path constraints h(x, u) (model.hpp).
//
//   auto p = mintime::plants::dc_motor_problem(4);    // the current and the voltage limit
//   auto sol = mintime::Solver<mintime::plants::DcMotor>().solve(p);
//
// A path constraint is declared on the plant (nh and a templated path()), its bounds on the
// problem (path_lower, path_upper); both solvers get its exact derivatives from the same jets
// as the dynamics.

#include "../problem.hpp"
#include "paper_plants.hpp"

namespace mintime::plants {

/// A DC motor, normalised: x = [angle, speed], u = current (unit inertia, torque = current).
/// Path constraint: the supply voltage R·i + k·ω with R = 1, k = 0.5, |u + 0.5·x₂| ≤ 1.5, which
/// couples the current to the speed (the back-EMF); the current limit |u| ≤ 1 is a box.
struct DcMotor {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  static constexpr int nh = 1;
  double back_emf = 0.5;
  double inertia = 1.0;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u, Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = u(0) / inertia;
  }
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u, Eigen::Matrix<T, nh, 1>& h) const {
    h(0) = u(0) + back_emf * x(1);
  }
};

/// Rest to rest over `distance` with |u| ≤ 1 and |u + 0.5 x₂| ≤ 1.5. The voltage grows with
/// the speed inside an interval, so it is also checked at 4 interior points of each.
inline Problem<DcMotor> dc_motor_problem(int intervals = 3, double distance = 10.0) {
  Problem<DcMotor> p;
  p.target << distance, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.path_lower << -1.5;
  p.path_upper << 1.5;
  p.intervals = intervals;
  p.substeps = 20;
  p.interior_checks = 4;
  p.time_guess = 8.0;
  return p;
}

/// A planar vehicle that sets its velocity directly (x' = u), at most unit speed in any
/// direction (|u| <= 1, a path constraint in u), keeping clear of a disc (a path constraint
/// in x): the time-optimal path is the Euclidean shortest path around the disc, tangent, arc,
/// tangent, travelled at full speed.
struct PlanarVehicle {
  static constexpr int nx = 2;
  static constexpr int nu = 2;
  static constexpr int nh = 2;
  double obstacle_x = 0.0, obstacle_y = -0.2;  ///< centre of the disc
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>&, const Eigen::Matrix<T, nu, 1>& u, Eigen::Matrix<T, nx, 1>& dx) const {
    dx = u;
  }
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u, Eigen::Matrix<T, nh, 1>& h) const {
    h(0) = u(0) * u(0) + u(1) * u(1);  // squared speed, <= 1
    const T dx = x(0) - obstacle_x, dy = x(1) - obstacle_y;
    h(1) = dx * dx + dy * dy;  // squared distance to the centre, >= radius²
  }
};

/// From (-3, 0) to (3, 0) past the unit disc centred at (0, -0.2): the path goes over the top.
inline Problem<PlanarVehicle> obstacle_problem(int intervals = 8) {
  Problem<PlanarVehicle> p;
  p.start << -3.0, 0.0;
  p.target << 3.0, 0.0;
  p.control_lower << -1.0, -1.0;
  p.control_upper << 1.0, 1.0;
  p.path_lower << -infinity, 1.0;
  p.path_upper << 1.0, infinity;
  p.intervals = intervals;
  p.substeps = 10;
  p.interior_checks = 9;
  p.time_guess = 7.0;
  return p;
}

/// The rocket of Section III-A with its velocity bound written as a path constraint
/// h = v in [-0.5, 1.7] instead of a state bound: the same problem, so the same T.
struct RocketWithSpeedPath : Rocket {
  static constexpr int nh = 1;
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>&, Eigen::Matrix<T, nh, 1>& h) const {
    h(0) = x(1);
  }
};

inline Problem<RocketWithSpeedPath> rocket_speed_path_problem(int intervals = 3) {
  const Problem<Rocket> box = rocket_problem(intervals);
  Problem<RocketWithSpeedPath> p;
  p.start = box.start;
  p.target = box.target;
  p.target_free = box.target_free;
  p.control_lower = box.control_lower;
  p.control_upper = box.control_upper;
  p.state_lower << -infinity, -infinity, 0.0;  // the mass stays a box
  p.state_upper << infinity, infinity, infinity;
  p.path_lower << box.state_lower[1];
  p.path_upper << box.state_upper[1];
  p.intervals = box.intervals;
  p.grid = box.grid;
  p.integrator = box.integrator;
  p.substeps = box.substeps;
  p.time_guess = box.time_guess;
  return p;
}

}  // namespace mintime::plants
