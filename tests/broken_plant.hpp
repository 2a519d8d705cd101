#pragma once
// tests/broken_plant.hpp — a plant that returns NaN everywhere, for the solvers' failure tests.
//
//   const auto sol = solver.solve(broken_plant_problem());   // must end Status::EvaluationError
#include <limits>
#include <mintime/problem.hpp>

/// Like a model evaluated outside its domain: every derivative is NaN.
struct BrokenPlant {
  static constexpr int nx = 1;
  static constexpr int nu = 1;
  template <class T>
  void operator()(const Eigen::Matrix<T, 1, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 1, 1>& dx) const {
    dx(0) = x(0) * std::numeric_limits<double>::quiet_NaN() + u(0);
  }
};

/// From 0 to 1 with |u| <= 1 on 2 intervals: valid, so the solve reaches the plant.
inline mintime::Problem<BrokenPlant> broken_plant_problem() {
  mintime::Problem<BrokenPlant> q;
  q.start << 0;
  q.target << 1;
  q.control_lower << -1;
  q.control_upper << 1;
  q.intervals = 2;
  return q;
}
