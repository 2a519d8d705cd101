#pragma once
// mintime/graph/control_cost_edge.hpp — the objective term Σ_i w_i (u_i - r_i)² over one control.
//
//   ControlCostEdge<1> edge(&u[k], weight, reference);   // declared once, weights may change
//   edge.declare(hessian_builder);
//   f += edge.value();  edge.add_gradient(grad);  edge.add_hessian(sigma, hess_values);
//
// The regularisation the closed-loop controller fades in near the target (the paper's
// Section II-C): with T close to zero the time cost no longer determines the controls, and
// this term makes them settle at the reference instead of taking arbitrary values.

#include <array>

#include "sparsity.hpp"
#include "vertex.hpp"

namespace mintime {

template <int Dim>
class ControlCostEdge {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  ControlCostEdge(const Vertex<Dim>* control, const Vector* weight, const Vector* reference)
      : control_(control), weight_(weight), reference_(reference) {}

  void declare(SparsityBuilder& hessian) {
    for (int i = 0; i < Dim; ++i)
      slots_[static_cast<std::size_t>(i)] = control_->is_free(i)
                                                ? hessian.add(control_->index[static_cast<std::size_t>(i)],
                                                              control_->index[static_cast<std::size_t>(i)])
                                                : -1;
  }
  double value() const { return (weight_->array() * (control_->value - *reference_).array().square()).sum(); }
  void add_gradient(double* grad) const {
    for (int i = 0; i < Dim; ++i)
      if (control_->is_free(i))
        grad[control_->index[static_cast<std::size_t>(i)]] +=
            2.0 * (*weight_)[i] * (control_->value[i] - (*reference_)[i]);
  }
  void add_hessian(double objective_factor, double* values) const {
    for (int i = 0; i < Dim; ++i)
      if (slots_[static_cast<std::size_t>(i)] >= 0)
        values[slots_[static_cast<std::size_t>(i)]] += objective_factor * 2.0 * (*weight_)[i];
  }

 private:
  const Vertex<Dim>* control_;
  const Vector* weight_;
  const Vector* reference_;
  std::array<int, Dim> slots_{};
};

}  // namespace mintime
