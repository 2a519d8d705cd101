#pragma once
// mintime/derivatives/interval_derivatives.hpp — one shooting interval and its derivatives.
//
//   using Eval = mintime::IntervalEvaluation<Rocket>;
//   Eval eval(/*interior_checks=*/0);
//   Eval::Z z;  z << s0, v0, m0, u, dT;          // [s_k, u_k, ΔT_k]
//   mintime::evaluate_interval(rocket, mintime::Integrator::RK4, 50, z,
//                              mintime::DerivativeOrder::Second, mintime::Derivatives::Exact, eval);
//   // eval.end.x = Φ(z), eval.end.jac = ∂Φ/∂z, eval.end.hess[i] = ∂²Φ_i/∂z²
//
// The interval map z = [s_k, u_k, ΔT_k] -> (Φ(z), interior states) is the only nonlinear
// piece of the NLP, so it is the only thing differentiated. One integration at the highest
// requested order yields values, Jacobian and Hessians together; the NLP caches the result so
// constraint values, Jacobian and Hessian of the same point never re-integrate.
//
// Exact mode: second derivatives with the hand-written Jet2 (value, gradient and Hessian in
// one forward pass), first derivatives alone with Eigen's AutoDiffScalar; both fixed-size
// and allocation-free. benchmarks/derivatives compares Jet2 with Eigen's nested AutoDiff.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "../integrators/integrator.hpp"
#include "derivative_mode.hpp"
#include "jet2.hpp"

namespace mintime {

enum class DerivativeOrder { Values = 0, First = 1, Second = 2 };

template <class Plant>
struct IntervalEvaluation {
  static constexpr int nx = Plant::nx;
  static constexpr int nu = Plant::nu;
  static constexpr int nz = nx + nu + 1;  ///< [s_k, u_k, ΔT_k]
  using Z = Eigen::Matrix<double, nz, 1>;
  using State = Eigen::Matrix<double, nx, 1>;
  using Jacobian = Eigen::Matrix<double, nx, nz>;
  using Hessian = Eigen::Matrix<double, nz, nz>;

  /// A state reached inside or at the end of the interval, with its derivatives w.r.t. z.
  struct Point {
    State x = State::Zero();
    Jacobian jac = Jacobian::Zero();
    std::array<Hessian, nx> hess{};  ///< hess[i] = ∂²x_i/∂z², full symmetric matrix
  };

  explicit IntervalEvaluation(int interior_checks = 0)
      : checks(static_cast<std::size_t>(interior_checks)),
        fd_base(nx * (interior_checks + 1)),
        fd_plus(fd_base.size()),
        fd_minus(fd_base.size()),
        fd_pp(fd_base.size()),
        fd_pm(fd_base.size()),
        fd_mp(fd_base.size()),
        fd_mm(fd_base.size()) {
    for (auto& h : end.hess) h.setZero();
    for (auto& c : checks)
      for (auto& h : c.hess) h.setZero();
  }

  int interior_checks() const { return static_cast<int>(checks.size()); }
  Point& point(int p) { return p == 0 ? end : checks[static_cast<std::size_t>(p - 1)]; }

  Point end;                  ///< Φ(z), the state at the end of the interval
  std::vector<Point> checks;  ///< interior check points in time order

  // Scratch for finite differences, stacked [end, checks...]; sized once.
  Eigen::VectorXd fd_base, fd_plus, fd_minus, fd_pp, fd_pm, fd_mp, fd_mm;
};

namespace detail {

template <class Plant, class T, int nz>
void split_z(const Eigen::Matrix<T, nz, 1>& z, Eigen::Matrix<T, Plant::nx, 1>& s,
             Eigen::Matrix<T, Plant::nu, 1>& u, T& dt) {
  s = z.template head<Plant::nx>();
  u = z.template segment<Plant::nu>(Plant::nx);
  dt = z(nz - 1);
}

/// Values only, stacked as [end, checks...] into `out`.
template <class Plant>
void stacked_values(const Plant& plant, Integrator method, int substeps, int checks,
                    const typename IntervalEvaluation<Plant>::Z& z, Eigen::VectorXd& out) {
  constexpr int nx = Plant::nx;
  Eigen::Matrix<double, nx, 1> s;
  Eigen::Matrix<double, Plant::nu, 1> u;
  double dt;
  split_z<Plant>(z, s, u, dt);
  out.template head<nx>() = integrate_interval(
      plant, method, s, u, dt, substeps, checks,
      [&](int p, const Eigen::Matrix<double, nx, 1>& x) { out.template segment<nx>(nx * (p + 1)) = x; });
}

}  // namespace detail

namespace detail {

/// Exact second order with Jet2 seeded on the last D components of z only. D = nz: every
/// component; D = nu + 1: the start node is fixed (every first interval: s_0 is the
/// measured or given start), so its columns of the Jacobian and Hessian are zero and a
/// jet over [u, ΔT] alone carries them (rocket: 6 instead of 21 numbers per jet).
template <int D, class Plant>
bool second_order_jet_tail(const Plant& plant, Integrator method, int substeps,
                           const typename IntervalEvaluation<Plant>::Z& z, IntervalEvaluation<Plant>& eval) {
  using Eval = IntervalEvaluation<Plant>;
  constexpr int nx = Eval::nx, nu = Eval::nu, nz = Eval::nz, offset = nz - D;
  using J = Jet2<D>;
  auto seed = [&](int j) { return j < offset ? J(z(j)) : J::variable(z(j), j - offset); };
  Eigen::Matrix<J, nx, 1> s;
  Eigen::Matrix<J, nu, 1> u;
  for (int j = 0; j < nx; ++j) s(j) = seed(j);
  for (int j = 0; j < nu; ++j) u(j) = seed(nx + j);
  const J dt = seed(nz - 1);
  bool ok = true;
  auto store = [&](typename Eval::Point& pt, const Eigen::Matrix<J, nx, 1>& x) {
    for (int i = 0; i < nx; ++i) {
      pt.x(i) = x(i).v;
      auto& hess = pt.hess[static_cast<std::size_t>(i)];
      if constexpr (offset == 0) {
        pt.jac.row(i) = x(i).g.transpose();
        hess = x(i).hessian();
      } else {
        pt.jac.row(i).template head<offset>().setZero();
        pt.jac.row(i).template tail<D>() = x(i).g.transpose();
        hess.setZero();
        hess.template bottomRightCorner<D, D>() = x(i).hessian();
      }
      ok = ok && isfinite(x(i));
    }
  };
  const Eigen::Matrix<J, nx, 1> x_end = integrate_interval(
      plant, method, s, u, dt, substeps, eval.interior_checks(),
      [&](int p, const Eigen::Matrix<J, nx, 1>& x) { store(eval.checks[static_cast<std::size_t>(p)], x); });
  store(eval.end, x_end);
  return ok;
}

/// First order with Eigen's AutoDiffScalar over the D entries of z from `First` on (the
/// other entries are constants): the Jacobian's columns First .. First + D - 1, the rest zero.
template <int First, int D, class Plant>
bool first_order_block(const Plant& plant, Integrator method, int substeps,
                       const typename IntervalEvaluation<Plant>::Z& z, IntervalEvaluation<Plant>& eval) {
  using Eval = IntervalEvaluation<Plant>;
  constexpr int nx = Eval::nx, nu = Eval::nu, nz = Eval::nz;
  static_assert(First >= 0 && D >= 1 && First + D <= nz, "the seeded block lies inside z");
  using D1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, D, 1>>;
  auto seed = [&](int j) {
    return j < First || j >= First + D ? D1(z(j), Eigen::Matrix<double, D, 1>::Zero())
                                       : D1(z(j), D, j - First);
  };
  Eigen::Matrix<D1, nx, 1> s;
  Eigen::Matrix<D1, nu, 1> u;
  for (int j = 0; j < nx; ++j) s(j) = seed(j);
  for (int j = 0; j < nu; ++j) u(j) = seed(nx + j);
  const D1 dt = seed(nz - 1);
  bool ok = true;
  auto store = [&](typename Eval::Point& pt, const Eigen::Matrix<D1, nx, 1>& x) {
    for (int i = 0; i < nx; ++i) {
      pt.x(i) = x(i).value();
      if constexpr (D < nz) pt.jac.row(i).setZero();
      pt.jac.row(i).template segment<D>(First) = x(i).derivatives().transpose();
    }
    ok = ok && pt.x.allFinite() && pt.jac.allFinite();
  };
  const Eigen::Matrix<D1, nx, 1> x_end = integrate_interval(
      plant, method, s, u, dt, substeps, eval.interior_checks(),
      [&](int p, const Eigen::Matrix<D1, nx, 1>& x) { store(eval.checks[static_cast<std::size_t>(p)], x); });
  store(eval.end, x_end);
  return ok;
}

/// First order over the last D entries of z, seeded like second_order_jet_tail.
template <int D, class Plant>
bool first_order_tail(const Plant& plant, Integrator method, int substeps,
                      const typename IntervalEvaluation<Plant>::Z& z, IntervalEvaluation<Plant>& eval) {
  return first_order_block<IntervalEvaluation<Plant>::nz - D, D>(plant, method, substeps, z, eval);
}

}  // namespace detail

/// Exact second order with the hand-written Jet2 (the default; see jet2.hpp for why).
/// `fixed_start`: the start node s_k is not a decision variable, so its derivative
/// columns are left zero and the jets carry [u, ΔT] only (about 4x cheaper for the rocket).
template <class Plant>
bool second_order_jet(const Plant& plant, Integrator method, int substeps,
                      const typename IntervalEvaluation<Plant>::Z& z, IntervalEvaluation<Plant>& eval,
                      bool fixed_start = false) {
  using Eval = IntervalEvaluation<Plant>;
  if (fixed_start) return detail::second_order_jet_tail<Eval::nu + 1>(plant, method, substeps, z, eval);
  return detail::second_order_jet_tail<Eval::nz>(plant, method, substeps, z, eval);
}

/// Exact second order with Eigen's AutoDiffScalar nested once (forward over forward). Same
/// numbers as second_order_jet; kept for comparison in benchmarks/derivatives and the tests.
template <class Plant>
bool second_order_eigen_autodiff(const Plant& plant, Integrator method, int substeps,
                                 const typename IntervalEvaluation<Plant>::Z& z,
                                 IntervalEvaluation<Plant>& eval) {
  using Eval = IntervalEvaluation<Plant>;
  constexpr int nx = Eval::nx, nu = Eval::nu, nz = Eval::nz;
  using D1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, nz, 1>>;
  using D2 = Eigen::AutoDiffScalar<Eigen::Matrix<D1, nz, 1>>;
  auto seed = [&](int j) {
    D2 v;
    v.value() = D1(z(j), nz, j);
    v.derivatives().setZero();
    v.derivatives()(j) = D1(1.0);
    return v;
  };
  Eigen::Matrix<D2, nx, 1> s;
  Eigen::Matrix<D2, nu, 1> u;
  for (int j = 0; j < nx; ++j) s(j) = seed(j);
  for (int j = 0; j < nu; ++j) u(j) = seed(nx + j);
  const D2 dt = seed(nz - 1);
  bool ok = true;
  auto store = [&](typename Eval::Point& pt, const Eigen::Matrix<D2, nx, 1>& x) {
    for (int i = 0; i < nx; ++i) {
      pt.x(i) = x(i).value().value();
      pt.jac.row(i) = x(i).value().derivatives().transpose();
      for (int a = 0; a < nz; ++a)
        pt.hess[static_cast<std::size_t>(i)].row(a) = x(i).derivatives()(a).derivatives().transpose();
      ok = ok && pt.hess[static_cast<std::size_t>(i)].allFinite();
    }
    ok = ok && pt.x.allFinite() && pt.jac.allFinite();
  };
  const Eigen::Matrix<D2, nx, 1> x_end = integrate_interval(
      plant, method, s, u, dt, substeps, eval.interior_checks(),
      [&](int p, const Eigen::Matrix<D2, nx, 1>& x) { store(eval.checks[static_cast<std::size_t>(p)], x); });
  store(eval.end, x_end);
  return ok;
}

/// Evaluates the interval at z up to `order`; returns false if any value or derivative is
/// NaN or Inf (the plant left its domain), so the caller can reject the point.
/// `fixed_start`: the derivatives with respect to the start node are not needed (exact
/// mode leaves them zero and skips their work).
template <class Plant>
bool evaluate_interval(const Plant& plant, Integrator method, int substeps,
                       const typename IntervalEvaluation<Plant>::Z& z, DerivativeOrder order,
                       Derivatives mode, IntervalEvaluation<Plant>& eval, bool fixed_start = false) {
  using Eval = IntervalEvaluation<Plant>;
  constexpr int nx = Eval::nx;
  constexpr int nu = Eval::nu;
  constexpr int nz = Eval::nz;
  const int checks = eval.interior_checks();
  const int points = checks + 1;
  bool ok = true;

  if (order == DerivativeOrder::Values) {
    detail::stacked_values(plant, method, substeps, checks, z, eval.fd_base);
    for (int p = 0; p < points; ++p) eval.point(p).x = eval.fd_base.template segment<nx>(nx * p);
    return eval.fd_base.allFinite();
  }

  if (mode == Derivatives::FiniteDifference) {
    // Central differences; steps balance truncation and rounding error for each order.
    detail::stacked_values(plant, method, substeps, checks, z, eval.fd_base);
    for (int p = 0; p < points; ++p) eval.point(p).x = eval.fd_base.template segment<nx>(nx * p);
    ok = eval.fd_base.allFinite();
    for (int j = 0; j < nz; ++j) {
      const double h = 6e-6 * std::max(1.0, std::abs(z(j)));
      typename Eval::Z zp = z, zm = z;
      zp(j) += h;
      zm(j) -= h;
      detail::stacked_values(plant, method, substeps, checks, zp, eval.fd_plus);
      detail::stacked_values(plant, method, substeps, checks, zm, eval.fd_minus);
      for (int p = 0; p < points; ++p)
        eval.point(p).jac.col(j) =
            (eval.fd_plus.template segment<nx>(nx * p) - eval.fd_minus.template segment<nx>(nx * p)) /
            (2 * h);
    }
    if (order == DerivativeOrder::Second) {
      for (int a = 0; a < nz; ++a) {
        const double ha = 1.2e-4 * std::max(1.0, std::abs(z(a)));
        for (int b = 0; b <= a; ++b) {
          const double hb = 1.2e-4 * std::max(1.0, std::abs(z(b)));
          typename Eval::Z zpp = z, zpm = z, zmp = z, zmm = z;
          zpp(a) += ha;
          zpp(b) += hb;
          zpm(a) += ha;
          zpm(b) -= hb;
          zmp(a) -= ha;
          zmp(b) += hb;
          zmm(a) -= ha;
          zmm(b) -= hb;
          detail::stacked_values(plant, method, substeps, checks, zpp, eval.fd_pp);
          detail::stacked_values(plant, method, substeps, checks, zpm, eval.fd_pm);
          detail::stacked_values(plant, method, substeps, checks, zmp, eval.fd_mp);
          detail::stacked_values(plant, method, substeps, checks, zmm, eval.fd_mm);
          for (int p = 0; p < points; ++p)
            for (int i = 0; i < nx; ++i) {
              const int r = nx * p + i;
              const double v =
                  (eval.fd_pp(r) - eval.fd_pm(r) - eval.fd_mp(r) + eval.fd_mm(r)) / (4 * ha * hb);
              eval.point(p).hess[i](a, b) = v;
              eval.point(p).hess[i](b, a) = v;
            }
        }
      }
    }
    for (int p = 0; p < points && ok; ++p) {
      ok = eval.point(p).jac.allFinite();
      for (int i = 0; i < nx && ok && order == DerivativeOrder::Second; ++i)
        ok = eval.point(p).hess[i].allFinite();
    }
    return ok;
  }

  if (order == DerivativeOrder::First) {
    if (fixed_start) return detail::first_order_tail<nu + 1>(plant, method, substeps, z, eval);
    return detail::first_order_tail<nz>(plant, method, substeps, z, eval);
  }

  return second_order_jet(plant, method, substeps, z, eval, fixed_start);
}

}  // namespace mintime
