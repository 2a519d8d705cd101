#pragma once
// mintime/plants/zoo.hpp — time-optimal problems whose optimum is known without this library:
// the yardstick for solver robustness (benchmarks/zoo) and a gallery of plants to copy from.
//
//   mintime::plants::for_each_zoo_problem([](const auto& entry) {
//     auto problem = entry.problem;           // the minimal grid: one interval per arc
//     problem.intervals = 10;                 // or an oversized one
//     auto sol = mintime::Solver<decltype(problem.plant)>().solve(problem);
//     bool at_optimum = std::abs(sol.T - entry.optimal_time) <= entry.tolerance * entry.optimal_time;
//   });
//
// Each entry's `optimal_time` comes from a closed form (derived in docs/zoo.md) or from the
// indirect (Pontryagin) solution of tools/zoo_optima, a separate program that shares no code
// with the library. Every optimal control here is piecewise constant with `arcs` pieces, so the
// minimal grid has `arcs` intervals (arcs + 1 nodes) and reaches T* exactly; more intervals
// cannot do better. `problem` is what a user would write: the default start (linear states,
// zero controls) and a rough `time_guess`, not the answer.

#include <cmath>
#include <string>

#include "../problem.hpp"
#include "paper_plants.hpp"
#include "zoo_plants.hpp"

namespace mintime::plants {

template <class Plant>
struct ZooProblem {
  std::string name;
  Problem<Plant> problem;     ///< intervals = arcs (the minimal grid)
  double optimal_time = 0.0;  ///< T*, independent of mintime
  int arcs = 0;               ///< pieces of the optimal piecewise-constant control
  double tolerance = 1e-4;    ///< relative tolerance on T the solvers must meet
  bool settles = true;        ///< the target is an equilibrium: a closed loop can rest there
  std::string features;       ///< what makes it hard, for reports
  /// The controller's regulation near the target where its defaults do not settle the plant
  /// under noise (ControllerOptions::regulation: weight, radius, min_interval, state_scale);
  /// radius zero: the defaults.
  struct Regulation {
    double weight = 0.0, radius = 0.0, min_interval = 0.0;
    StateOf<Plant> state_scale = StateOf<Plant>::Ones();
    /// Writes these fields into a ControllerOptions<Plant>; with radius zero it keeps its defaults.
    template <class ControllerOptions>
    void apply_to(ControllerOptions& o) const {
      if (!(radius > 0.0)) return;
      o.regulation.weight.setConstant(weight);
      o.regulation.radius = radius;
      o.regulation.min_interval = min_interval;
      o.regulation.state_scale = state_scale;
    }
  } regulation;
};

namespace zoo_detail {
template <class Plant>
ZooProblem<Plant> entry(std::string name, Problem<Plant> p, double optimal_time, int arcs,
                        std::string features) {
  ZooProblem<Plant> z;
  z.name = std::move(name);
  p.intervals = arcs;
  z.problem = p;
  z.optimal_time = optimal_time;
  z.arcs = arcs;
  z.features = std::move(features);
  return z;
}
inline constexpr double pi = 3.14159265358979323846;
}  // namespace zoo_detail

/// Rest to rest over 4 with |u| <= 1: bang-bang, T* = 2·sqrt(4) = 4.
inline ZooProblem<DoubleIntegrator> zoo_double_integrator() {
  auto p = double_integrator_problem(4.0, infinity);
  p.time_guess = 3.0;
  return zoo_detail::entry("double_integrator", p, 4.0, 2, "bang-bang");
}

/// As above with |v| <= 1: bang, boundary arc v = 1, bang: T* = 4/1 + 1 = 5.
inline ZooProblem<DoubleIntegrator> zoo_double_integrator_speed_limit() {
  auto p = double_integrator_problem(4.0, 1.0);
  p.time_guess = 3.0;
  return zoo_detail::entry("double_integrator_speed_limit", p, 5.0, 3, "state-constrained arc");
}

/// From (0, 1) — moving away — to rest at -2: brake and reverse, then brake again.
/// T* = v0 + 2·sqrt(e0 + v0²/2) with e0 = 2, v0 = 1 (the standard synthesis).
inline ZooProblem<DoubleIntegrator> zoo_double_integrator_reversal() {
  auto p = double_integrator_problem(-2.0, infinity);
  p.start << 0.0, 1.0;
  p.time_guess = 3.0;
  return zoo_detail::entry("double_integrator_reversal", p, 1.0 + 2.0 * std::sqrt(2.5), 2,
                           "first move against the straight-line guess");
}

/// x''' = u, |u| <= 1, rest to rest over 1: +1, -1, +1 with switches at T/4 and 3T/4;
/// the distance is T³/32, so T* = 32^(1/3).
inline ZooProblem<TripleIntegrator> zoo_triple_integrator() {
  Problem<TripleIntegrator> p;
  p.target << 1.0, 0.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 10;  // RK4 is exact for a cubic: any step gives the true trajectory
  p.time_guess = 4.0;
  return zoo_detail::entry("triple_integrator", p, std::cbrt(32.0), 3, "two switches, nx = 3");
}

/// x'' = -x + u, |u| <= 1, from (8, 0) to rest at 0. In the rotating frame the state moves by
/// ∫ e^{is} u(s) ds, whose modulus gains at most 2 per half period: T* = 4π, four half-period
/// arcs (three switches).
inline ZooProblem<HarmonicOscillator> zoo_harmonic_oscillator() {
  Problem<HarmonicOscillator> p;
  p.start << 8.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 100;  // RK4 over half periods: the phase error must stay below the 1e-4 tolerance
  p.time_guess = 10.0;
  return zoo_detail::entry("harmonic_oscillator", p, 4.0 * zoo_detail::pi, 4, "three switches, undamped");
}

/// Two axes, |u_i| <= 1, rest to rest by (4, 1): the x axis needs 4 s, the y axis 2 s, so
/// T* = 4 and the y force is not unique (any profile that arrives in 4 s is optimal).
inline ZooProblem<PointMass<2>> zoo_point_mass_2d() {
  Problem<PointMass<2>> p;
  p.target << 4.0, 1.0, 0.0, 0.0;
  p.control_lower << -1.0, -1.0;
  p.control_upper << 1.0, 1.0;
  p.substeps = 10;
  p.time_guess = 5.0;
  return zoo_detail::entry("point_mass_2d", p, 4.0, 2, "nu = 2, non-unique optimal controls");
}

/// Three axes (nx = 6, nu = 3), rest to rest by (4, 2.25, 1) with |v_x| <= 1.5: the x axis
/// is bang / cruise / bang, T* = 4/1.5 + 1.5; y (3 s) and z (2 s) have slack.
inline ZooProblem<PointMass<3>> zoo_gantry_3d() {
  Problem<PointMass<3>> p;
  p.target << 4.0, 2.25, 1.0, 0.0, 0.0, 0.0;
  p.control_lower << -1.0, -1.0, -1.0;
  p.control_upper << 1.0, 1.0, 1.0;
  p.state_lower << -infinity, -infinity, -infinity, -1.5, -infinity, -infinity;
  p.state_upper << infinity, infinity, infinity, 1.5, infinity, infinity;
  p.substeps = 10;
  p.time_guess = 5.0;
  return zoo_detail::entry("gantry_3d", p, 4.0 / 1.5 + 1.5, 3,
                           "nx = 6, nu = 3, boundary arc, non-unique controls");
}

/// x' = -x + u, |u| <= 1, from rest at 0 to 0.9: full input all the way, x(t) = 1 - e^{-t},
/// T* = ln 10. One state, one arc.
inline ZooProblem<FirstOrderLag> zoo_first_order_lag() {
  Problem<FirstOrderLag> p;
  p.target << 0.9;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 50;
  p.time_guess = 1.0;
  return zoo_detail::entry("first_order_lag", p, std::log(10.0), 1, "nx = 1");
}

/// The double integrator behind a 0.02 s actuator lag, rest to rest over 1: +1, -1, +1 with
/// a last arc of 14 ms. T* from tools/zoo_optima (switching-time shooting on the exact
/// arc solutions, confirmed by costate shooting).
inline ZooProblem<LaggedDoubleIntegrator> zoo_stiff_lag() {
  Problem<LaggedDoubleIntegrator> p;
  p.target << 1.0, 0.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 100;  // h stays below the lag, where RK4 resolves the fast mode
  p.time_guess = 2.0;
  auto z = zoo_detail::entry("stiff_lag", p, 2.02791805919545, 3, "stiff (actuator lag 0.02 s), a 14 ms arc");
  // With the default 0.05 s floor the last pulses are shorter than the lag lets the
  // acceleration follow; the loop then settles in some runs only. The lagged acceleration
  // counts a fifth in the distance to the target: with a real lag up to 1.5 times the
  // model's, its swings near the target (up to ±0.8) left the regulation zone, and the
  // time-optimal steps outside it kept a bang-bang limit cycle going (docs/zoo.md).
  z.regulation = {0.1, 0.2, 0.1};
  z.regulation.state_scale << 1.0, 1.0, 5.0;
  return z;
}

/// Swing-up of the pendulum with |u| <= 0.5 from hanging at rest to upright at rest (θ = π).
/// The optimum first pushes the "wrong" way (u = -0.5) to pump energy: -, +, -.
/// T* from tools/zoo_optima: the best of 20 extremals found by costate shooting from 3,500
/// starts (the next best, 14.67, also starts with u = -0.5; pushing +0.5 first gives 17.51).
inline ZooProblem<Pendulum> zoo_pendulum_swing_up() {
  Problem<Pendulum> p;
  p.target << zoo_detail::pi, 0.0;
  p.control_lower << -0.5;
  p.control_upper << 0.5;
  p.substeps = 50;
  p.time_guess = 8.0;
  return zoo_detail::entry("pendulum_swing_up", p, 7.58669349282614, 3,
                           "trigonometric, first move away from the target, many local minima");
}

/// The paper's servo on a long move, 0 to 20 rad: full current to the speed limit 5 rad/s,
/// cruise on it with the current that balances friction, full braking. T* from
/// tools/zoo_optima (arc lengths by integration, cruise time = remaining angle / 5).
inline ZooProblem<Servo> zoo_servo_long_move() {
  auto p = servo_problem(0.0, 20.0, 3);
  return zoo_detail::entry("servo_long_move", p, 4.50219163761467, 3, "friction (tanh), speed limit");
}

/// Two masses on a spring, the first pushed, both moved by 1 to rest: +, -, +, - (three
/// switches, symmetric in time). T* from tools/zoo_optima: costate shooting from 3,000
/// starts (one extremal) and the exact moment conditions of the linear system.
inline ZooProblem<TwoMassSpring> zoo_two_mass_spring() {
  Problem<TwoMassSpring> p;
  p.target << 1.0, 1.0, 0.0, 0.0;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 20;
  p.time_guess = 5.0;
  auto z =
      zoo_detail::entry("two_mass_spring", p, 4.21786651045102, 4, "three switches, flexible mode, nx = 4");
  // The undamped flexible mode turns measurement noise into bang-bang corrections that the
  // weaker real actuator overshoots; a stronger, wider regulation damps it (docs/zoo.md).
  z.regulation = {0.3, 0.3, 0.1};
  return z;
}

/// The unit-speed car from the origin heading +x to (-3, 2) heading -x: a half turn left,
/// then 3 straight (u = 0, a singular arc): T* = π + 3, the shortest of the six Dubins words.
inline ZooProblem<DubinsCar> zoo_dubins_turn_around() {
  Problem<DubinsCar> p;
  p.target << -3.0, 2.0, zoo_detail::pi;
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 40;
  p.time_guess = 5.0;
  auto z = zoo_detail::entry("dubins_turn_around", p, zoo_detail::pi + 3.0, 2,
                             "singular arc, target behind the start, trigonometric");
  z.settles = false;  // the car cannot stop
  return z;
}

/// The car to the point (2, 3), final heading free: a left turn onto the tangent from the
/// point to the turning circle, then straight. Closed form: centre (0, 1), distance
/// d = sqrt(8), tangent sqrt(d² - 1) = sqrt(7), turn π/4 + atan(1/sqrt(7)).
inline ZooProblem<DubinsCar> zoo_dubins_free_heading() {
  Problem<DubinsCar> p;
  p.target << 2.0, 3.0, 0.0;
  p.target_free = {false, false, true};
  p.control_lower << -1.0;
  p.control_upper << 1.0;
  p.substeps = 40;
  p.time_guess = 4.0;
  const double turn = zoo_detail::pi / 4.0 + std::atan(1.0 / std::sqrt(7.0));
  auto z = zoo_detail::entry("dubins_free_heading", p, turn + std::sqrt(7.0), 2,
                             "free final heading, singular arc");
  z.settles = false;
  return z;
}

/// Calls `visit(entry)` for every zoo problem, in a fixed order.
template <class Visitor>
void for_each_zoo_problem(Visitor&& visit) {
  visit(zoo_first_order_lag());
  visit(zoo_double_integrator());
  visit(zoo_double_integrator_speed_limit());
  visit(zoo_double_integrator_reversal());
  visit(zoo_triple_integrator());
  visit(zoo_harmonic_oscillator());
  visit(zoo_point_mass_2d());
  visit(zoo_gantry_3d());
  visit(zoo_stiff_lag());
  visit(zoo_pendulum_swing_up());
  visit(zoo_servo_long_move());
  visit(zoo_two_mass_spring());
  visit(zoo_dubins_turn_around());
  visit(zoo_dubins_free_heading());
}

}  // namespace mintime::plants
