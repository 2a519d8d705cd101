#pragma once
// mintime/control/holding_control.hpp — the control that keeps a plant at rest at a state.
//
//   mintime::plants::FirstOrderLag lag;                  // x' = -x + u
//   mintime::StateOf<FirstOrderLag> x;  x << 0.8;
//   auto held = mintime::holding_control(lag, x, lower, upper);
//   // held.u = 0.8, held.residual = 0: the target is an equilibrium, held there by u = 0.8
//
// Near the target the controller regulates towards this control (ControllerOptions::
// regulation.target_control, when left unset; regulation.hpp): a plant held at its target by a non-zero
// control (a lag at a set point, Van der Pol at x = 1) otherwise settles where the regulation cost and the
// time cost balance, short of the target. A target that no admissible control holds (a car
// that cannot stop) gives the control with the smallest residual |f(x, u)|, clipped to the
// bounds, and says so by a residual above zero.
//
// The method is a projected Levenberg–Marquardt iteration on f(x, u) = 0 over u, with the
// Jacobian ∂f/∂u from forward-mode automatic differentiation; fixed-size, nothing allocates.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

#include "../model.hpp"
#include "../objective/running_cost.hpp"

namespace mintime {

template <class Plant>
struct HoldingControl {
  ControlOf<Plant> u = ControlOf<Plant>::Zero();
  /// max_i |f_i(x, u)|: 0 (to rounding) where x is an equilibrium, infinity if f is not finite.
  double residual = std::numeric_limits<double>::infinity();
};

/// The control within [lower, upper] that minimises |f(x, u)|² (a local minimiser, started
/// from the admissible control nearest zero). Non-finite bounds are allowed; a plant that
/// returns non-finite values gives that start control with residual = infinity.
template <class Plant>
HoldingControl<Plant> holding_control(const Plant& plant, const StateOf<Plant>& x,
                                      const ControlOf<Plant>& lower, const ControlOf<Plant>& upper,
                                      int max_iterations = 50) {
  check_plant<Plant>();
  constexpr int nx = Plant::nx, nu = Plant::nu;
  using Derivative = Eigen::Matrix<double, nu, 1>;
  using Scalar = Eigen::AutoDiffScalar<Derivative>;
  const auto clip = [&](ControlOf<Plant> u) { return u.cwiseMax(lower).cwiseMin(upper).eval(); };

  // Residual and Jacobian ∂f/∂u at u.
  const auto evaluate = [&](const ControlOf<Plant>& u, StateOf<Plant>& r, Eigen::Matrix<double, nx, nu>& J) {
    Eigen::Matrix<Scalar, nx, 1> xs;
    Eigen::Matrix<Scalar, nu, 1> us;
    Eigen::Matrix<Scalar, nx, 1> dx;
    for (int i = 0; i < nx; ++i) xs(i) = Scalar(x(i), Derivative::Zero());
    for (int j = 0; j < nu; ++j) us(j) = Scalar(u(j), Derivative::Unit(j));
    plant(xs, us, dx);
    for (int i = 0; i < nx; ++i) {
      r(i) = dx(i).value();
      J.row(i) = dx(i).derivatives().transpose();
    }
    return r.allFinite() && J.allFinite();
  };

  HoldingControl<Plant> best;
  best.u = clip(ControlOf<Plant>::Zero());
  if (!x.allFinite() || (lower.array() > upper.array()).any()) return best;
  StateOf<Plant> r;
  Eigen::Matrix<double, nx, nu> J;
  if (!evaluate(best.u, r, J)) return best;
  double cost = r.squaredNorm();
  double damping = 1e-6;
  for (int it = 0; it < max_iterations && cost > 0.0 && damping < 1e12; ++it) {
    const Eigen::Matrix<double, nu, nu> normal = J.transpose() * J;
    const double scale = std::max(1.0, normal.diagonal().maxCoeff());
    const Eigen::Matrix<double, nu, nu> damped =
        normal + damping * scale * Eigen::Matrix<double, nu, nu>::Identity();
    const ControlOf<Plant> step = damped.partialPivLu().solve(-(J.transpose() * r));
    if (!step.allFinite()) break;
    const ControlOf<Plant> trial = clip(best.u + step);
    StateOf<Plant> r_trial;
    Eigen::Matrix<double, nx, nu> J_trial;
    if (evaluate(trial, r_trial, J_trial) && r_trial.squaredNorm() < cost) {
      const bool stalled = (trial - best.u).template lpNorm<Eigen::Infinity>() <=
                           1e-15 * (1.0 + best.u.template lpNorm<Eigen::Infinity>());
      best.u = trial;
      r = r_trial;
      J = J_trial;
      cost = r.squaredNorm();
      damping = std::max(1e-12, damping * 0.1);
      if (stalled) break;
    } else {
      damping *= 10.0;
    }
  }
  best.residual = r.template lpNorm<Eigen::Infinity>();
  return best;
}

/// A running-cost plant is held where its plant is: the accrued cost q grows at rest by
/// L(x, u) and says nothing about which control holds the plant.
template <class Plant, class Cost>
HoldingControl<WithRunningCost<Plant, Cost>> holding_control(const WithRunningCost<Plant, Cost>& plant,
                                                             const StateOf<WithRunningCost<Plant, Cost>>& x,
                                                             const ControlOf<Plant>& lower,
                                                             const ControlOf<Plant>& upper,
                                                             int max_iterations = 50) {
  const StateOf<Plant> xp = x.template head<Plant::nx>();
  const HoldingControl<Plant> held = holding_control(plant.plant, xp, lower, upper, max_iterations);
  HoldingControl<WithRunningCost<Plant, Cost>> out;
  out.u = held.u;
  out.residual = held.residual;
  return out;
}

}  // namespace mintime
