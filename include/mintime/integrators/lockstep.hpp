#pragma once
// mintime/integrators/lockstep.hpp — several shooting intervals integrated side by side.
//
//   Eigen::Vector3d x[3] = {s0, s1, s2};                 // in: start states, out: end states
//   Eigen::Matrix<double, 1, 1> u[3] = {u0, u1, u2};
//   double dt[3] = {0.4, 0.6, 0.5};
//   mintime::integrate_in_lockstep(rocket, mintime::Integrator::RK4, 3, x, u, dt, 50, 0,
//       [](int lane, int point, const Eigen::Vector3d& x) { /* interior check points */ });
//
// Why: one interval's sub-steps form a single dependency chain (each stage needs the
// previous one, and a plant evaluation is mostly latency: a division, a tanh), so the CPU
// idles between dependent instructions. Advancing up to kLockstepLanes intervals stage by
// stage gives it independent work to overlap (docs/performance.md has the gain). Each lane performs exactly
// the operations of integrate_interval in the same order, so the results are bit-identical.
//
// Doubles only (values for the line search and the verification); derivative passes use
// integrate_interval, whose jet operations are long enough to keep the CPU busy alone.

#include <algorithm>
#include <cassert>

#include "integrator.hpp"

namespace mintime {

/// Intervals advanced together by integrate_in_lockstep (enough to hide the latency of a chain).
constexpr int kLockstepLanes = 4;

namespace detail {

template <class Method, class Plant>
void runge_kutta_lockstep(const Plant& plant, int lanes, StateOf<Plant>* x, const ControlOf<Plant>* u,
                          const double* h) {
  using State = StateOf<Plant>;
  State k[kLockstepLanes][Method::stages];
  for (int i = 0; i < Method::stages; ++i)
    for (int l = 0; l < lanes; ++l) {
      // Same expression as runge_kutta_step's double path, lane by lane.
      State xi = x[l];
      for (int j = 0; j < i; ++j)
        if (Method::a[i][j] != 0.0) xi += (h[l] * Method::a[i][j]) * k[l][j];
      plant(xi, u[l], k[l][i]);
    }
  for (int l = 0; l < lanes; ++l)
    for (int i = 0; i < Method::stages; ++i)
      if (Method::b[i] != 0.0) x[l] += (h[l] * Method::b[i]) * k[l][i];
}

template <class Method, class Plant, class OnCheck>
void lockstep_with(const Plant& plant, int lanes, StateOf<Plant>* x, const ControlOf<Plant>* u,
                   const double* dt, int substeps, int interior_checks, OnCheck& on_check) {
  double h[kLockstepLanes];
  for (int l = 0; l < lanes; ++l) h[l] = dt[l] / double(substeps);
  const int steps_per_segment = substeps / (interior_checks + 1);
  for (int step = 1; step <= substeps; ++step) {
    runge_kutta_lockstep<Method>(plant, lanes, x, u, h);
    if (step % steps_per_segment == 0 && step < substeps)
      for (int l = 0; l < lanes; ++l) on_check(l, step / steps_per_segment - 1, x[l]);
  }
}

}  // namespace detail

/// Integrates `lanes` (1 .. kLockstepLanes) intervals in place: x[l] goes from the start to
/// the end state of interval l (control u[l], length dt[l]). `on_check(lane, point, x)` as
/// in integrate_interval.
template <class Plant, class OnCheck>
void integrate_in_lockstep(const Plant& plant, Integrator method, int lanes, StateOf<Plant>* x,
                           const ControlOf<Plant>* u, const double* dt, int substeps, int interior_checks,
                           OnCheck&& on_check) {
  assert(lanes >= 1 && lanes <= kLockstepLanes);
  assert(substeps >= 1 && interior_checks >= 0 && substeps % (interior_checks + 1) == 0);
  with_tableau(method, [&](auto t) {
    detail::lockstep_with<decltype(t)>(plant, lanes, x, u, dt, substeps, interior_checks, on_check);
  });
}

}  // namespace mintime
