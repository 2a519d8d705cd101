#pragma once
// mintime/plants/zoo_plants.hpp — the plants of the problem zoo (plants/zoo.hpp): small
// systems whose time-optimal transitions are known without this library, written exactly as a
// user writes a plant.
//
//   mintime::Problem<mintime::plants::Pendulum> p;   // x = [angle, rate], u = torque
//   p.start << 0, 0;  p.target << M_PI, 0;           // swing up with |u| <= 0.5
//   p.control_lower << -0.5;  p.control_upper << 0.5;

#include <cmath>

#include "../model.hpp"
#include "held_out_plants.hpp"

namespace mintime::plants {

/// x' = -x + u: a first-order lag, the one-state member of the zoo.
struct FirstOrderLag {
  static constexpr int nx = 1;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = -x(0) + u(0);
  }
};

/// x''' = u: position, velocity, acceleration; u = jerk.
struct TripleIntegrator {
  static constexpr int nx = 3;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = x(2);
    dx(2) = u(0);
  }
};

/// Undamped harmonic oscillator x'' = -x + u (unit natural frequency).
struct HarmonicOscillator {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = -x(0) + u(0);
  }
};

/// Pendulum, x = [angle from hanging, rate], u = torque: θ'' = -gravity · sin θ + u (unit
/// length and mass; gravity 1 in the zoo). With |u| < gravity it cannot lift itself up in one go.
struct Pendulum {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  double gravity = 1.0;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    using std::sin;
    dx(0) = x(1);
    dx(1) = -gravity * sin(x(0)) + u(0);
  }
};

/// Unit-speed car (Dubins): x = [x, y, heading], u = turn rate (|u| <= 1 is turning radius 1).
struct DubinsCar {
  static constexpr int nx = 3;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    using std::cos;
    using std::sin;
    dx(0) = cos(x(2));
    dx(1) = sin(x(2));
    dx(2) = u(0);
  }
};

/// Point mass in `Axes` dimensions, one force per axis: x = [positions, velocities].
template <int Axes>
struct PointMass {
  static constexpr int nx = 2 * Axes;
  static constexpr int nu = Axes;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    for (int i = 0; i < Axes; ++i) {
      dx(i) = x(Axes + i);
      dx(Axes + i) = u(i);
    }
  }
};

/// Double integrator driven through a fast first-order actuator lag (time constant `lag`):
/// x = [position, velocity, acceleration], u = commanded acceleration. Stiff for explicit
/// integrators when lag << the manoeuvre time: the step must stay below ~2.8·lag for RK4.
struct LaggedDoubleIntegrator {
  static constexpr int nx = 3;
  static constexpr int nu = 1;
  double lag = 0.02;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = x(2);
    dx(2) = (u(0) - x(2)) / lag;
  }
};

/// Two unit masses joined by a unit spring, the force on the first:
/// x = [p1, p2, v1, v2], p1'' = -(p1 - p2) + u, p2'' = p1 - p2.
struct TwoMassSpring {
  static constexpr int nx = 4;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(2);
    dx(1) = x(3);
    dx(2) = -(x(0) - x(1)) + u(0);
    dx(3) = x(0) - x(1);
  }
};

}  // namespace mintime::plants
