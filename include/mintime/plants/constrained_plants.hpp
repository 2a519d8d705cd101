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
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = u(0) / inertia;
  }
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
            Eigen::Matrix<T, nh, 1>& h) const {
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
  void operator()(const Eigen::Matrix<T, nx, 1>&, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx = u;
  }
  template <class T>
  void path(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
            Eigen::Matrix<T, nh, 1>& h) const {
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

/// `Base` with the bound of its state component `Component` moved into a path constraint
/// h = x_Component: the same feasible set, written the other way (tests and benchmarks compare
/// the two).
template <class Base, int Component>
struct StateBoundAsPath : Base {
  static constexpr int nh = 1;
  template <class T>
  void path(const Eigen::Matrix<T, Base::nx, 1>& x, const Eigen::Matrix<T, Base::nu, 1>&,
            Eigen::Matrix<T, nh, 1>& h) const {
    h(0) = x(Component);
  }
};

/// `box` with its bound on state `Component` as that path constraint; all else unchanged.
template <int Component, class Base>
Problem<StateBoundAsPath<Base, Component>> state_bound_as_path(const Problem<Base>& box) {
  Problem<StateBoundAsPath<Base, Component>> p;
  static_cast<Base&>(p.plant) = box.plant;
  p.start = box.start;
  p.target = box.target;
  p.target_free = box.target_free;
  p.target_tolerance = box.target_tolerance;
  p.state_lower = box.state_lower;
  p.state_upper = box.state_upper;
  p.state_lower[Component] = -infinity;
  p.state_upper[Component] = infinity;
  p.path_lower << box.state_lower[Component];
  p.path_upper << box.state_upper[Component];
  p.control_lower = box.control_lower;
  p.control_upper = box.control_upper;
  copy_grid_settings(box, p);
  p.final_state_weight = box.final_state_weight;
  p.control_weight = box.control_weight;
  p.control_reference = box.control_reference;
  return p;
}

/// The rocket of Section III-A with its velocity bound -0.5 <= v <= 1.7 as a path constraint.
using RocketWithSpeedPath = StateBoundAsPath<Rocket, 1>;
inline Problem<RocketWithSpeedPath> rocket_speed_path_problem(int intervals = 3) {
  return state_bound_as_path<1>(rocket_problem(intervals));
}

}  // namespace mintime::plants
