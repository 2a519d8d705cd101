#pragma once
// mintime/graph/terminal_edge.hpp — the plant's terminal constraints r(x(T)) over the last node.
//
//   TerminalEdge<Plant> edge(&s[K], /*first_row=*/rows_before);   // nr rows (model.hpp)
//   edge.declare(jacobian_builder, hessian_builder);
//   edge.evaluate(plant);  edge.constraints(g);  edge.jacobian(values);  edge.add_hessian(lambda, values);
//
// r depends on the final node alone, so its derivatives are one jet pass over nx inputs
// (jet2.hpp); fixed components of the node (a fixed target) drop out like everywhere else.
// A plant without terminal constraints (nr = 0) has no such edge.

#include <algorithm>
#include <array>
#include <cmath>

#include "../derivatives/jet2.hpp"
#include "../model.hpp"
#include "sparsity.hpp"
#include "vertex.hpp"

namespace mintime {

template <class Plant>
class TerminalEdge {
 public:
  static constexpr int nx = Plant::nx;
  static constexpr int nr = terminal_count<Plant>;

  TerminalEdge(const Vertex<nx>* last, int first_row) : last_(last), first_row_(first_row) {}

  int rows() const { return nr; }

  void declare(SparsityBuilder& jacobian, SparsityBuilder& hessian) {
    for (int r = 0; r < nr; ++r)
      for (int j = 0; j < nx; ++j)
        jac_[idx(r)][idx(j)] = last_->is_free(j) ? jacobian.add(first_row_ + r, col(j)) : -1;
    for (int a = 0; a < nx; ++a)
      for (int b = 0; b <= a; ++b)
        hess_[idx(a)][idx(b)] = last_->is_free(a) && last_->is_free(b)
                                    ? hessian.add(std::max(col(a), col(b)), std::min(col(a), col(b)))
                                    : -1;
  }

  /// r, its gradients and Hessians at the node's current value; false if not finite.
  bool evaluate(const Plant& plant) {
    if constexpr (nr > 0) {
      using J = Jet2<nx>;
      Eigen::Matrix<J, nx, 1> x;
      Eigen::Matrix<J, nr, 1> r;
      for (int i = 0; i < nx; ++i) x(i) = J::variable(last_->value[i], i);
      plant.terminal(x, r);
      bool finite = true;
      for (int q = 0; q < nr; ++q) {
        value_[q] = r(q).v;
        grad_.row(q) = r(q).g.transpose();
        hess_values_[idx(q)] = r(q).hessian();
        finite = finite && std::isfinite(r(q).v) && r(q).g.allFinite() && r(q).hp.allFinite();
      }
      return finite;
    }
    return true;
  }

  void constraints(double* g) const {
    for (int q = 0; q < nr; ++q) g[first_row_ + q] = value_[q];
  }
  template <class Bound>
  void constraint_bounds(const Bound& lower, const Bound& upper, double* lo, double* hi) const {
    for (int q = 0; q < nr; ++q) {
      lo[first_row_ + q] = lower[q];
      hi[first_row_ + q] = upper[q];
    }
  }
  void jacobian(double* values) const {
    for (int q = 0; q < nr; ++q)
      for (int j = 0; j < nx; ++j)
        if (jac_[idx(q)][idx(j)] >= 0) values[jac_[idx(q)][idx(j)]] = grad_(q, j);
  }
  void add_hessian(const double* lambda, double* values) const {
    for (int q = 0; q < nr; ++q) {
      const double l = lambda[first_row_ + q];
      if (l == 0.0) continue;
      for (int a = 0; a < nx; ++a)
        for (int b = 0; b <= a; ++b)
          if (hess_[idx(a)][idx(b)] >= 0) values[hess_[idx(a)][idx(b)]] += l * hess_values_[idx(q)](a, b);
    }
  }

 private:
  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  int col(int j) const { return last_->index[idx(j)]; }

  const Vertex<nx>* last_;
  int first_row_;
  Eigen::Matrix<double, nr, 1> value_ = Eigen::Matrix<double, nr, 1>::Zero();
  Eigen::Matrix<double, nr, nx> grad_ = Eigen::Matrix<double, nr, nx>::Zero();
  std::array<Eigen::Matrix<double, nx, nx>, nr> hess_values_{};
  std::array<std::array<int, nx>, nr> jac_{};
  std::array<std::array<int, nx>, nx> hess_{};
};

}  // namespace mintime
