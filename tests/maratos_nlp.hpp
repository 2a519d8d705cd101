#pragma once
// tests/maratos_nlp.hpp — Powell's Maratos example as an NLP the interior point can solve
// directly (test_native.cpp, test_interior_point_parts.cpp).
//
//   MaratosNlp nlp;
//   mintime::InteriorPoint<MaratosNlp> ipm;
//   ipm.setup(nlp, mintime::KktBackend::EigenLdlt);

#include <mintime/graph/sparsity.hpp>

// Powell's example of the Maratos effect: min 2(x² + y² − 1) − x  s.t.  x² + y² = 1, optimum
// (1, 0) with λ = −3/2. From a point on the circle the Newton step is tangent to it, so θ
// grows quadratically while the objective falls only to second order: the full step is
// rejected however close to the optimum the start is, unless a second-order correction pulls
// it back onto the circle.
struct MaratosNlp {
  mintime::SparsityPattern jacobian_{{0, 0}, {0, 1}}, hessian_{{0, 1}, {0, 1}};  // Hessian: the diagonal
  double x = 0.0, y = 0.0;
  int variables() const { return 2; }
  int constraints() const { return 1; }
  const mintime::SparsityPattern& jacobian_pattern() const { return jacobian_; }
  const mintime::SparsityPattern& hessian_pattern() const { return hessian_; }
  void variable_bounds(double* lo, double* hi) const {
    lo[0] = lo[1] = -1e20;
    hi[0] = hi[1] = 1e20;
  }
  void constraint_bounds(double* lo, double* hi) const { lo[0] = hi[0] = 1.0; }
  void set_point(const double* v) {
    x = v[0];
    y = v[1];
  }
  double objective() const { return 2.0 * (x * x + y * y - 1.0) - x; }
  void objective_gradient(double* g) const {
    g[0] = 4.0 * x - 1.0;
    g[1] = 4.0 * y;
  }
  bool constraints(double* g) {
    g[0] = x * x + y * y;
    return true;
  }
  bool jacobian(double* v) {
    v[0] = 2.0 * x;
    v[1] = 2.0 * y;
    return true;
  }
  bool hessian(double objective_factor, const double* lambda, double* v) {
    v[0] = v[1] = 4.0 * objective_factor + 2.0 * lambda[0];
    return true;
  }
  void set_defer_hessians(bool) {}
  bool has_values() const { return false; }  // closed forms: nothing to share between passes
};
