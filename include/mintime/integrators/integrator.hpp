#pragma once
// mintime/integrators/integrator.hpp — fixed-step integration of one shooting interval.
//
//   mintime::plants::Rocket rocket;
//   Eigen::Vector3d x0(0, 0, 1);
//   Eigen::Matrix<double, 1, 1> u(1.0);
//   // 0.5 s with RK4 in 10 equal sub-steps, recording the state after sub-steps 5 (one
//   // interior check point splits the interval in two halves):
//   Eigen::Vector3d x1 = mintime::integrate_interval(rocket, mintime::Integrator::RK4, x0, u,
//       0.5, /*substeps=*/10, /*interior_checks=*/1,
//       [](int point, const Eigen::Vector3d& x) { /* point == 0, x = x(0.25) */ });
//
// The sub-step is h = dt / substeps, so the result is a smooth function of dt: that is what
// lets every interval length of the dynamic grid be a decision variable. All functions are
// templated on the scalar so the same code runs with doubles and with dual numbers.
//
// Common mistake: interior_checks + 1 must divide substeps (check points sit on sub-step
// boundaries); Problem validation reports it, this low-level function asserts it.

#include <cassert>
#include <string>
#include <type_traits>

#include "../integrator_kind.hpp"
#include "../model.hpp"
#include "../support/inlining.hpp"
#include "butcher_tableau.hpp"

namespace mintime {

/// Calls `f` with the tableau of `method` as a value (`f(tableau::RK4{})`) and returns its
/// result: the one place where the run-time choice becomes a compile-time type.
///   int stages = with_tableau(method, [](auto t) { return decltype(t)::stages; });
template <class F>
decltype(auto) with_tableau(Integrator method, F&& f) {
  switch (method) {
    case Integrator::Euler: return f(tableau::Euler{});
    case Integrator::RK4: return f(tableau::RK4{});
    case Integrator::RK5: break;
  }
  return f(tableau::DormandPrince5{});
}

/// Plant evaluations per sub-step of `method`.
inline int stages_of(Integrator method) {
  return with_tableau(method, [](auto t) { return decltype(t)::stages; });
}

/// The factor the stages multiply by h. Number types with a cheaper product by a sub-step
/// (mintime::Jet2: h = ΔT/N has one gradient entry and no curvature) overload this.
template <class T>
T step_factor(const T& h) {
  return h;
}

/// y += a·x for the stage inputs of the dual-number path. A function of its own on purpose:
/// inlined, it changes how GCC schedules the whole jet stage, for the worse.
template <class T>
void add_scaled(T& y, double a, const T& x) {
  y += a * x;
}

template <int N>
struct Jet2;

namespace detail {
/// Number types whose stage is flattened (support/inlining.hpp): the solver's hot paths, plain
/// values and Jet2. Eigen's AutoDiffScalar is left alone: it runs only in first-order passes
/// near convergence and in comparisons, so flattening it buys nothing, and its nested,
/// flattened stage would be the largest function of the tests' builds.
template <class T>
struct flattened_stage : std::false_type {};
template <>
struct flattened_stage<double> : std::true_type {};
template <int N>
struct flattened_stage<Jet2<N>> : std::true_type {};

/// The stages of one Runge-Kutta step (runge_kutta_step below chooses whether to flatten).
template <class Method, class Plant, class T>
void runge_kutta_stages(const Plant& plant, Eigen::Matrix<T, Plant::nx, 1>& x,
                        const Eigen::Matrix<T, Plant::nu, 1>& u, const T& h) {
  using State = Eigen::Matrix<T, Plant::nx, 1>;
  State k[Method::stages];
  if constexpr (std::is_same_v<T, double>) {
    for (int i = 0; i < Method::stages; ++i) {
      State xi = x;
      for (int j = 0; j < i; ++j)
        if (Method::a[i][j] != 0.0) xi += (h * Method::a[i][j]) * k[j];
      plant(xi, u, k[i]);
    }
    for (int i = 0; i < Method::stages; ++i)
      if (Method::b[i] != 0.0) x += (h * Method::b[i]) * k[i];
  } else {
    // Dual numbers: h depends on ΔT, so a product with h is a dual product. k[i] holds
    // h·f(stage i), one such product per stage and state; the tableau weights then only
    // scale. The loops are per component because Eigen would turn `weight * k` into a dual
    // product too (it converts the double to T).
    const auto h_times = step_factor(h);
    for (int i = 0; i < Method::stages; ++i) {
      State xi = x;
      for (int j = 0; j < i; ++j)
        if (Method::a[i][j] != 0.0)
          for (int c = 0; c < Plant::nx; ++c) add_scaled(xi(c), Method::a[i][j], k[j](c));
      plant(xi, u, k[i]);
      for (int c = 0; c < Plant::nx; ++c) k[i](c) = h_times * k[i](c);
    }
    for (int i = 0; i < Method::stages; ++i)
      if (Method::b[i] != 0.0)
        for (int c = 0; c < Plant::nx; ++c) x(c) += Method::b[i] * k[i](c);
  }
}

template <class Method, class Plant, class T>
MINTIME_FLATTEN void runge_kutta_stages_flattened(const Plant& plant, Eigen::Matrix<T, Plant::nx, 1>& x,
                                                  const Eigen::Matrix<T, Plant::nu, 1>& u, const T& h) {
  runge_kutta_stages<Method>(plant, x, u, h);
}
}  // namespace detail

/// One explicit Runge-Kutta step of size h with the tableau `Method`, in place.
template <class Method, class Plant, class T>
void runge_kutta_step(const Plant& plant, Eigen::Matrix<T, Plant::nx, 1>& x,
                      const Eigen::Matrix<T, Plant::nu, 1>& u, const T& h) {
  if constexpr (detail::flattened_stage<T>::value)
    detail::runge_kutta_stages_flattened<Method>(plant, x, u, h);
  else detail::runge_kutta_stages<Method>(plant, x, u, h);
}

namespace detail {
template <class Method, class Plant, class T, class OnCheck>
Eigen::Matrix<T, Plant::nx, 1> integrate_with(const Plant& plant, Eigen::Matrix<T, Plant::nx, 1> x,
                                              const Eigen::Matrix<T, Plant::nu, 1>& u, const T& dt,
                                              int substeps, int interior_checks, OnCheck& on_check) {
  const T h = dt / double(substeps);
  const int steps_per_segment = substeps / (interior_checks + 1);
  for (int step = 1; step <= substeps; ++step) {
    runge_kutta_step<Method>(plant, x, u, h);
    if (step % steps_per_segment == 0 && step < substeps) on_check(step / steps_per_segment - 1, x);
  }
  return x;
}
}  // namespace detail

/// Integrates x' = plant(x, u) over [0, dt] from x0 with `substeps` equal steps.
/// `on_check(point, x)` is called at the `interior_checks` equally spaced interior points
/// (point = 0 .. interior_checks-1, at times (point+1) * dt / (interior_checks+1)).
template <class Plant, class T, class OnCheck>
Eigen::Matrix<T, Plant::nx, 1> integrate_interval(const Plant& plant, Integrator method,
                                                  const Eigen::Matrix<T, Plant::nx, 1>& x0,
                                                  const Eigen::Matrix<T, Plant::nu, 1>& u, const T& dt,
                                                  int substeps, int interior_checks, OnCheck&& on_check) {
  assert(substeps >= 1 && interior_checks >= 0 && substeps % (interior_checks + 1) == 0);
  return with_tableau(method, [&](auto t) {
    return detail::integrate_with<decltype(t)>(plant, x0, u, dt, substeps, interior_checks, on_check);
  });
}

/// Same without interior check points.
template <class Plant, class T>
Eigen::Matrix<T, Plant::nx, 1> integrate_interval(const Plant& plant, Integrator method,
                                                  const Eigen::Matrix<T, Plant::nx, 1>& x0,
                                                  const Eigen::Matrix<T, Plant::nu, 1>& u, const T& dt,
                                                  int substeps) {
  return integrate_interval(plant, method, x0, u, dt, substeps, 0, [](int, const auto&) {});
}

}  // namespace mintime
