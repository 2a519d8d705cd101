#include <cmath>
#include <cstdio>
#include <mintime/mintime.hpp>

struct DoubleIntegrator {  // your plant: x' = f(x, u)
  static constexpr int nx = 2, nu = 1;
  template <class T>  // T = double or a dual number (exact derivatives)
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
  problem.intervals = 2;  // 3 shooting nodes
  problem.time_guess = 3;
  mintime::Solver<DoubleIntegrator> solver;  // Ipopt where built in, else the native solver
  auto sol = solver.solve(problem);          // never throws: check sol.status
  if (!mintime::is_success(sol.status)) {
    std::printf("%s: %s\n", mintime::to_string(sol.status), sol.message.c_str());
    return 1;
  }
  // T = 2 s: u = +1 for 1 s, then -1 for 1 s
  std::printf("T = %.4f s, u0 = %.2f for %.3f s\n", sol.T, sol.u[0](0), sol.dt[0]);
  auto again = solver.solve(problem, sol);  // primal-dual warm start
  return mintime::is_success(again.status) && std::abs(again.T - 2.0) < 1e-6 ? 0 : 1;
}
