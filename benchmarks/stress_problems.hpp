// benchmarks/stress_problems.hpp — the seeded random problems of the stress suite, shared by
// benchmarks/stress and benchmarks/digest.
//
//   std::mt19937 rng(2026);
//   mintime::Problem<mintime::plants::Rocket> p = stress_problems::random_rocket(rng);
//
// Starts and targets are drawn inside the paper's bounds, on a bound one time in five.
#pragma once

#include <mintime/plants/paper_plants.hpp>
#include <random>

namespace stress_problems {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// A random point inside [lo, hi], pushed onto a bound one time in five.
inline double draw(std::mt19937& rng, double lo, double hi) {
  const double r = uniform(rng, 0.0, 1.0);
  if (r < 0.1) return lo;
  if (r < 0.2) return hi;
  return uniform(rng, lo, hi);
}

/// The rocket as its controller poses it, between random states at rest or in motion.
inline mintime::Problem<mintime::plants::Rocket> random_rocket(std::mt19937& g) {
  auto p = mintime::plants::rocket_controller_problem();
  p.start << draw(g, 0, 2), draw(g, -0.5, 1.7), uniform(g, 0.8, 1.0);
  p.target << uniform(g, 3, 15), draw(g, -0.5, 1.7), 0.0;
  return p;
}

/// Van der Pol on 5 nodes with interior checks, to a random point on the x axis.
inline mintime::Problem<mintime::plants::VanDerPol> random_van_der_pol(std::mt19937& g) {
  auto p = mintime::plants::van_der_pol_problem(4);
  p.substeps = 20;
  p.interior_checks = 4;
  p.interval_max = 5.0;
  p.start << draw(g, -1.5, 1.5), draw(g, -0.8, 0.8);
  p.target << draw(g, -1.5, 1.5), 0.0;
  return p;
}

/// The servo on 4 nodes from a random state to a random angle at rest.
inline mintime::Problem<mintime::plants::Servo> random_servo(std::mt19937& g) {
  auto p = mintime::plants::servo_problem(0, 1, 3);
  p.substeps = 10;
  p.interval_max = 5.0;
  p.start << draw(g, -3, 3), draw(g, -5, 5);
  p.target << draw(g, -3, 3), 0.0;
  p.time_guess = 1.0;
  return p;
}

}  // namespace stress_problems
