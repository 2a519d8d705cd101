#pragma once
// mintime/solvers/native/barrier_problem.hpp — the NLP in the form the method solves: slacks
// for the inequality rows, every bound in a logarithmic barrier.
//
//   ipm::BarrierProblem problem;  problem.resize(n, m);
//   problem.read_bounds(nlp);                               // once per solve
//   const double theta = problem.theta(g, s);               // ‖c(x, s)‖₁
//   const double phi = problem.barrier(f, x, s, mu);        // φ_μ(x, s)
//
//   min f(x)  s.t.  g_L <= g(x) <= g_U,  x_L <= x <= x_U
// becomes, with c(x, s) = g(x) - s on inequality rows and g(x) - g_L on equality rows,
//   min φ_μ(x, s) = f(x) + barrier terms of x and s  s.t.  c(x, s) = 0.

#include <algorithm>
#include <cmath>

#include "iterate.hpp"

namespace mintime::ipm {

struct BarrierProblem {
  int n = 0, m = 0;
  BoundBlock x_bounds;  ///< x_L <= x <= x_U; outside the barrier: fixed variables
  BoundBlock
      s_bounds;  ///< g_L <= s <= g_U; in the barrier: the inequality rows (equality rows keep g_L = g_U)

  void resize(int variables, int constraints) {
    n = variables;
    m = constraints;
    x_bounds.resize(n);
    s_bounds.resize(m);
  }

  bool fixed(int i) const { return !x_bounds.in_barrier[idx(i)]; }
  bool inequality(int r) const { return s_bounds.in_barrier[idx(r)] != 0; }

  /// The NLP's bounds; rows with g_L != g_U get a slack. A variable whose bounds coincide is
  /// a parameter: it stays at its bound, outside the barrier (as Ipopt's
  /// fixed_variable_treatment = make_parameter), because the barrier of a zero-width
  /// interval is undefined.
  template <class Nlp>
  void read_bounds(Nlp& nlp) {
    auto& xl = x_bounds.lower;
    auto& xu = x_bounds.upper;
    nlp.variable_bounds(xl.data(), xu.data());
    nlp.constraint_bounds(s_bounds.lower.data(), s_bounds.upper.data());
    for (int r = 0; r < m; ++r)
      s_bounds.in_barrier[idx(r)] = s_bounds.lower[idx(r)] != s_bounds.upper[idx(r)];
    for (int i = 0; i < n; ++i) {
      const std::size_t k = idx(i);
      const bool fixed = finite_bound(xl[k]) && finite_bound(xu[k]) &&
                         xu[k] - xl[k] <= P::fixed_variable_tol * std::max(1.0, std::abs(xl[k]));
      x_bounds.in_barrier[k] = !fixed;
      if (fixed) xl[k] = xu[k] = 0.5 * (xl[k] + xu[k]);
    }
  }

  /// Row r of c(x, s): g_r - s_r on inequality rows, g_r - g_L,r on equality rows.
  double residual(int r, const double* g, const double* s) const {
    return g[r] - (inequality(r) ? s[r] : s_bounds.lower[idx(r)]);
  }
  /// θ = ‖c(x, s)‖₁, the filter's infeasibility measure.
  double theta(const double* g, const double* s) const {
    double t = 0.0;
    for (int r = 0; r < m; ++r) t += std::abs(residual(r, g, s));
    return t;
  }
  double max_violation(const double* g, const double* s) const {
    double v = 0.0;
    for (int r = 0; r < m; ++r) v = std::max(v, std::abs(residual(r, g, s)));
    return v;
  }

  /// φ_μ at (f, x, s): the x block's terms first, then the slacks'.
  double barrier(double f, const double* x, const double* s, double mu) const {
    return s_bounds.add_barrier(x_bounds.add_barrier(f, x, mu), s, mu);
  }

  /// Slacks for constraint values g: pushed inside their bounds on inequality rows, 0 on
  /// equality rows.
  void slacks_inside(const double* g, double push, double* s) const {
    for (int r = 0; r < m; ++r)
      s[r] = inequality(r) ? push_inside(g[r], s_bounds.lower[idx(r)], s_bounds.upper[idx(r)], push) : 0.0;
  }
};

}  // namespace mintime::ipm
