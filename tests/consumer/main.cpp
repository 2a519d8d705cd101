// A downstream project's view of mintime: its own plant, find_package(mintime), one solve.
// Built against a staged install by the ctest test `package_consumer`.
#include <cmath>
#include <cstdio>
#include <mintime/mintime.hpp>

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

int main() {
  mintime::Problem<DoubleIntegrator> problem;
  problem.start << 0, 0;
  problem.target << 1, 0;
  problem.control_lower << -1;
  problem.control_upper << 1;
  problem.intervals = 2;
  problem.time_guess = 3;
  const auto solution = mintime::Solver<DoubleIntegrator>().solve(problem);  // Ipopt if built in, else native
  // Bang-bang from rest to rest over distance 1 with |u| <= 1 takes exactly 2 s.
  const bool ok = mintime::is_success(solution.status) && std::abs(solution.T - 2.0) < 1e-5;
  std::printf("consumer: %s T=%.6f (expected 2)\n", mintime::to_string(solution.status), solution.T);
  return ok ? 0 : 1;
}
