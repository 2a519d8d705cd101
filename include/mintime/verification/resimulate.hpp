#pragma once
// mintime/verification/resimulate.hpp — independent check of a returned plan.
//
//   auto report = mintime::resimulate(problem, solution);   // fine RK4, 1000 steps/interval
//   if (report.target_error > 1e-3 || report.bound_violation > 1e-6) reject(solution);
//
// The controls u_k are applied for dt_k from the start state with an integrator finer than
// the NLP's, independent of the shooting nodes the solver returned. The states are checked
// against the state bounds at every node and at the problem's interior check points, the
// controls and interval lengths against theirs, the plant's path constraints h(x, u) at the
// same points, and the final state against the fixed target components.

#include <algorithm>
#include <cmath>
#include <limits>

#include "../derivatives/path_derivatives.hpp"
#include "../integrators/integrator.hpp"
#include "../problem.hpp"
#include "../solution.hpp"

namespace mintime {

struct ResimulationReport {
  /// How far x(T) misses its terminal conditions: max over fixed i of |x_i(T) - target_i| beyond
  /// target_tolerance_i, and the excess of the terminal constraints r(x(T)) over their bounds.
  double target_error = std::numeric_limits<double>::infinity();
  double bound_violation = std::numeric_limits<double>::infinity();  ///< worst state/control/dt bound excess
  double node_error = std::numeric_limits<double>::infinity();       ///< max |x(t_k) - s_k| over nodes
  /// Worst excess of the path constraints h(x, u) over their bounds (0 without any), at both
  /// ends and the interior check points of every interval with its control, as the NLP
  /// imposes them.
  double path_violation = std::numeric_limits<double>::infinity();
  bool finite = false;  ///< everything finite
};

template <class Plant>
ResimulationReport resimulate(const Problem<Plant>& problem, const Solution<Plant>& sol,
                              Integrator method = Integrator::RK4, int min_substeps_per_interval = 1000) {
  ResimulationReport rep;
  using State = StateOf<Plant>;
  const int K = sol.intervals();
  if (K < 1 || static_cast<int>(sol.dt.size()) != K || sol.nodes() != K + 1) return rep;
  const int segments = problem.interior_checks + 1;
  const int substeps = segments * ((min_substeps_per_interval + segments - 1) / segments);
  double violation = 0.0, node_error = 0.0, path_violation = 0.0;
  bool path_finite = true;
  const ControlOf<Plant>* held = nullptr;  // the control applied where the state is checked
  PathPoint<Plant> at;
  auto check_state = [&](const State& x) {
    for (int i = 0; i < Plant::nx; ++i)
      violation = std::max({violation, problem.state_lower[i] - x[i], x[i] - problem.state_upper[i]});
    if constexpr (path_count<Plant> != 0) {
      if (!held) return;
      path_finite = evaluate_path(problem.plant, x, *held, false, at) && path_finite;
      for (int r = 0; r < path_count<Plant>; ++r)
        path_violation =
            std::max({path_violation, problem.path_lower[r] - at.h[r], at.h[r] - problem.path_upper[r]});
    }
  };
  bool finite = true;
  State x = problem.start;
  for (int k = 0; k < K; ++k) {
    const auto& u = sol.u[static_cast<std::size_t>(k)];
    const double dt = sol.dt[static_cast<std::size_t>(k)];
    finite = finite && u.allFinite() && std::isfinite(dt);
    for (int i = 0; i < Plant::nu; ++i)
      violation = std::max({violation, problem.control_lower[i] - u[i], u[i] - problem.control_upper[i]});
    violation = std::max({violation, problem.interval_min - dt, dt - problem.interval_max});
    held = &u;
    check_state(x);
    node_error = std::max(node_error, (x - sol.s[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff());
    x = integrate_interval(problem.plant, method, x, u, dt, substeps, problem.interior_checks,
                           [&](int, const State& xi) { check_state(xi); });
    finite = finite && x.allFinite();
    if (path_count<Plant> != 0 && k + 1 < K) check_state(x);  // the interval's end, still with u_k
  }
  check_state(x);
  node_error = std::max(node_error, (x - sol.s.back()).cwiseAbs().maxCoeff());
  double target_error = 0.0;
  for (int i = 0; i < Plant::nx; ++i)
    if (!problem.target_free[static_cast<std::size_t>(i)])
      target_error = std::max(target_error, std::abs(x[i] - problem.target[i]) - problem.target_tolerance[i]);
  if constexpr (terminal_count<Plant> != 0) {
    Eigen::Matrix<double, terminal_count<Plant>, 1> r;
    problem.plant.terminal(x, r);
    finite = finite && r.allFinite();
    for (int q = 0; q < terminal_count<Plant>; ++q)
      target_error =
          std::max({target_error, problem.terminal_lower[q] - r[q], r[q] - problem.terminal_upper[q]});
  }
  rep.finite = finite && path_finite;
  if (rep.finite) {
    rep.target_error = target_error;
    rep.bound_violation = violation;
    rep.node_error = node_error;
    rep.path_violation = path_violation;
  }
  return rep;
}

}  // namespace mintime
