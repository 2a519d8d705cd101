#pragma once
// mintime/graph/vertex.hpp — parameter blocks of the hypergraph NLP.
//
//   mintime::Vertex<3> node;             // a shooting node of a 3-state plant
//   node.value << 0, 0, 1;
//   node.index = {-1, 7, 8};             // component 0 fixed, 1 and 2 are decision variables 7, 8
//   node.read(x);                        // pull the free components from a decision vector
//
// A vertex has a compile-time size; components with index -1 are fixed at `value` and drop
// out of the decision vector (the start node, the fixed components of the target node).

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace mintime {

template <int Dim>
struct Vertex {
  static constexpr int dim = Dim;
  Eigen::Matrix<double, Dim, 1> value = Eigen::Matrix<double, Dim, 1>::Zero();
  std::array<int, Dim> index = filled(-1);  ///< decision-vector index per component, -1 = fixed

  bool is_free(int i) const { return index[static_cast<std::size_t>(i)] >= 0; }
  /// True if any free component changed.
  bool read(const double* x) {
    bool changed = false;
    for (int i = 0; i < Dim; ++i)
      if (is_free(i)) {
        const double v = x[index[static_cast<std::size_t>(i)]];
        // Bitwise, not ==: -0.0 and 0.0 are not the same point for the cache, NaN is never kept.
        changed = changed || !(v == value[i]) || std::signbit(v) != std::signbit(value[i]);
        value[i] = v;
      }
    return changed;
  }
  void write(double* x) const {
    for (int i = 0; i < Dim; ++i)
      if (is_free(i)) x[index[static_cast<std::size_t>(i)]] = value[i];
  }

 private:
  static std::array<int, Dim> filled(int v) {
    std::array<int, Dim> a{};
    a.fill(v);
    return a;
  }
};

}  // namespace mintime
