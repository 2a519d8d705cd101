#pragma once
// mintime/graph/final_state_cost_edge.hpp — the objective term Σ_i c_i · x_i(T) over the last node.
//
//   FinalStateCostEdge<3> edge(&s[K], &problem.final_state_weight);
//   f += edge.value();  edge.add_gradient(grad);
//
// The hybrid objective's integral ∫L dt is a state of the wrapped plant
// (objective/running_cost.hpp), so its cost is this linear term on the last node: constant
// gradient, nothing in the Lagrangian Hessian, and every interval's derivatives unchanged.
// A fixed component contributes its constant value.

#include "vertex.hpp"

namespace mintime {

template <int nx>
class FinalStateCostEdge {
 public:
  using Weight = Eigen::Matrix<double, nx, 1>;
  FinalStateCostEdge(const Vertex<nx>* last, const Weight* weight) : last_(last), weight_(weight) {}

  double value() const { return weight_->dot(last_->value); }
  void add_gradient(double* grad) const {
    for (int i = 0; i < nx; ++i)
      if (last_->is_free(i)) grad[last_->index[static_cast<std::size_t>(i)]] += (*weight_)[i];
  }

 private:
  const Vertex<nx>* last_;
  const Weight* weight_;  ///< owned by the NLP's problem
};

}  // namespace mintime
