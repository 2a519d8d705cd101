#pragma once
// mintime/graph/time_cost_edge.hpp — the objective term weight · ΔT over one length vertex.
//
//   TimeCostEdge edge(&dT[k], 1.0);       // dynamic grid: one per interval, Σ ΔT_k
//   TimeCostEdge shared(&dT, intervals);  // uniform grid: K · ΔT
//
// Linear, so its gradient is constant and it adds nothing to the Lagrangian Hessian.

#include "vertex.hpp"

namespace mintime {

class TimeCostEdge {
 public:
  TimeCostEdge(const Vertex<1>* length, double weight) : length_(length), weight_(weight) {}
  double value() const { return weight_ * length_->value[0]; }
  void add_gradient(double* grad) const {
    if (length_->is_free(0)) grad[length_->index[0]] += weight_;
  }

 private:
  const Vertex<1>* length_;
  double weight_;
};

}  // namespace mintime
