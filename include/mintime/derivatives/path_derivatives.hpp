#pragma once
// mintime/derivatives/path_derivatives.hpp — a plant's path constraints h(x, u) at one point,
// with exact first and second derivatives over (x, u).
//
//   mintime::PathPoint<Motor> at;
//   bool ok = mintime::evaluate_path(motor, x, u, /*derivatives=*/true, at);
//   // at.h: h(x, u); at.grad.row(r): ∇h_r over [x, u]; at.hess[r]: ∇²h_r
//
// The same second-order jets as the intervals (jet2.hpp), seeded over the plant's nx + nu
// local inputs: the chain rule to the interval's z = [s_k, u_k, ΔT_k] happens in the edge,
// which knows how the point's state depends on z (graph/interval_edge.hpp).

#include <array>

#include "../model.hpp"
#include "jet2.hpp"

namespace mintime {

template <class Plant>
struct PathPoint {
  static constexpr int nh = path_count<Plant>;
  static constexpr int L = Plant::nx + Plant::nu;
  Eigen::Matrix<double, nh, 1> h = Eigen::Matrix<double, nh, 1>::Zero();
  Eigen::Matrix<double, nh, L> grad = Eigen::Matrix<double, nh, L>::Zero();
  std::array<Eigen::Matrix<double, L, L>, nh> hess{};
};

/// h(x, u), and with `derivatives` its gradients and Hessians over [x, u]; false if any of
/// them is not finite.
template <class Plant>
bool evaluate_path(const Plant& plant, const StateOf<Plant>& x, const ControlOf<Plant>& u, bool derivatives,
                   PathPoint<Plant>& out) {
  constexpr int nx = Plant::nx, nu = Plant::nu, nh = path_count<Plant>, L = nx + nu;
  if constexpr (nh == 0) {
    return true;
  } else {
    if (!derivatives) {
      Eigen::Matrix<double, nh, 1> h;
      plant.path(x, u, h);
      out.h = h;
      return h.allFinite();
    }
    using J = Jet2<L>;
    Eigen::Matrix<J, nx, 1> xj;
    Eigen::Matrix<J, nu, 1> uj;
    Eigen::Matrix<J, nh, 1> hj;
    for (int i = 0; i < nx; ++i) xj(i) = J::variable(x(i), i);
    for (int j = 0; j < nu; ++j) uj(j) = J::variable(u(j), nx + j);
    plant.path(xj, uj, hj);
    bool finite = true;
    for (int r = 0; r < nh; ++r) {
      out.h(r) = hj(r).v;
      out.grad.row(r) = hj(r).g.transpose();
      out.hess[static_cast<std::size_t>(r)] = hj(r).hessian();
      finite = finite && std::isfinite(out.h(r)) && hj(r).g.allFinite() && hj(r).hp.allFinite();
    }
    return finite;
  }
}

}  // namespace mintime
