#pragma once
// mintime/plants/time_energy.hpp — the hybrid objective's reference problem: a double
// integrator moved rest to rest over a unit distance, minimising T + w·∫u² dt, |u| <= 1.
//
//   auto p = mintime::plants::time_energy_problem(/*weight=*/0.5, /*intervals=*/20);
//   auto sol = mintime::Solver<decltype(p.plant)>().solve(p);
//   auto best = mintime::plants::time_energy_optimum(0.5);   // T and ∫u² of the true optimum
//   // sol.cost >= best.T + 0.5 * best.energy: a piecewise-constant control approaches it
//
// The optimum from Pontryagin's principle (derived in docs/examples.md#time_energy): the
// co-state of the velocity is linear in t, so u = -λ₂/(2w) is a line through zero at T/2,
// clipped at ±1, and the free end time makes the Hamiltonian vanish. For w >= 1 the line
// never reaches the bounds: u = (6/T²)(1 - 2t/T), ∫u² = 12/T³, and T = (36w)^{1/4} minimises
// T + 12w/T³. For w < 1 the control is 1, then a line from 1 to -1 over 2τ, then -1; with
// h = T/2, H = 0 at t = h gives h = τ(1 + w)/(2w), and x(h) = 1/2 gives τ. As w -> 0 this
// tends to bang-bang (T = 2, ∫u² = 2).

#include <algorithm>
#include <cmath>

#include "../objective/running_cost.hpp"
#include "../problem.hpp"
#include "held_out_plants.hpp"

namespace mintime::plants {

/// L(x, u) = u², the effort (an electric drive's copper loss for a current u).
struct ControlEffort {
  template <class T, int nx, int nu>
  T operator()(const Eigen::Matrix<T, nx, 1>&, const Eigen::Matrix<T, nu, 1>& u) const {
    return u.squaredNorm();
  }
};

using TimeEnergyPlant = WithRunningCost<DoubleIntegrator, ControlEffort>;

/// 0 -> 1 at rest, |u| <= 1, objective T + weight·∫u² dt, on `intervals` of a dynamic grid.
inline Problem<TimeEnergyPlant> time_energy_problem(double weight, int intervals = 20) {
  Problem<DoubleIntegrator> p;
  p.target << 1.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.intervals = intervals;
  p.substeps = 4;
  p.time_guess = 2.5;
  return with_running_cost(p, ControlEffort{}, weight);
}

struct TimeEnergyOptimum {
  double T = 0.0;       ///< the optimal final time
  double energy = 0.0;  ///< ∫u² dt along the optimum
  /// The optimal control is (T/2 - t)/ramp clipped to [-1, 1] (0: bang-bang).
  double ramp = 0.0;
  double cost(double weight) const { return T + weight * energy; }
  double control(double t) const {
    if (ramp == 0.0) return t < 0.5 * T ? 1.0 : -1.0;
    return std::clamp((0.5 * T - t) / ramp, -1.0, 1.0);
  }
};

/// The true optimum of time_energy_problem(weight), from the closed form above.
inline TimeEnergyOptimum time_energy_optimum(double weight) {
  TimeEnergyOptimum out;
  if (!(weight > 0.0)) return {2.0, 2.0, 0.0};  // time-optimal: bang-bang
  if (weight >= 1.0) {
    out.T = std::pow(36.0 * weight, 0.25);
    out.energy = 12.0 / (out.T * out.T * out.T);
    out.ramp = out.T * out.T * out.T / 12.0;  // u(0) = (T/2)/ramp = 6/T²
    return out;
  }
  const double w = weight;
  // x(h) = (h-τ)²/2 + (h-τ)τ + τ²/3 = 1/2 with h - τ = τ(1 - w)/(2w).
  const double c = (1.0 - w) * (1.0 - w) / (8.0 * w * w) + (1.0 - w) / (2.0 * w) + 1.0 / 3.0;
  const double tau = std::sqrt(0.5 / c);
  const double h = tau * (1.0 + w) / (2.0 * w);
  out.T = 2.0 * h;
  out.energy = 2.0 * ((h - tau) + tau / 3.0);
  out.ramp = tau;
  return out;
}

}  // namespace mintime::plants
