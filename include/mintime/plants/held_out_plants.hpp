#pragma once
// mintime/plants/held_out_plants.hpp — plants beyond the paper, with known optima, used by the
// stress suite to show the library is not tuned to the paper's three systems.
//
//   auto p = mintime::plants::double_integrator_problem(/*distance=*/4.0, /*v_max=*/1.5);
//   double T = mintime::plants::double_integrator_optimal_time(4.0, 1.5);   // 4/1.5 + 1.5

#include <cmath>

#include "../problem.hpp"

namespace mintime::plants {

/// x'' = u, |u| <= 1, |x'| <= v_max.
struct DoubleIntegrator {
  static constexpr int nx = 2;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, nx, 1>& x, const Eigen::Matrix<T, nu, 1>& u,
                  Eigen::Matrix<T, nx, 1>& dx) const {
    dx(0) = x(1);
    dx(1) = u(0);
  }
};

/// Rest to rest over `distance`: bang-bang (T = 2·sqrt(d)) if the velocity bound is never
/// reached (d <= v_max²), else bang-coast-bang (T = d / v_max + v_max).
inline double double_integrator_optimal_time(double distance, double v_max) {
  const double d = std::abs(distance);
  return d <= v_max * v_max ? 2.0 * std::sqrt(d) : d / v_max + v_max;
}

inline Problem<DoubleIntegrator> double_integrator_problem(double distance, double v_max, int intervals = 3) {
  Problem<DoubleIntegrator> p;
  p.start << 0.0, 0.0;
  p.target << distance, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.state_lower << -infinity, -v_max;
  p.state_upper << infinity, v_max;
  p.intervals = intervals;
  p.integrator = Integrator::RK4;
  p.substeps = 10;  // RK4 is exact on this plant: any sub-step count gives the true trajectory
  p.time_guess = std::max(0.5, double_integrator_optimal_time(distance, v_max));
  return p;
}

}  // namespace mintime::plants
