#pragma once
// mintime/solvers/ipopt/ipopt_tnlp.hpp — Ipopt's TNLP interface over a ShootingNlp.
//
//   Ipopt::SmartPtr<mintime::IpoptTnlp<Rocket>> tnlp = new mintime::IpoptTnlp<Rocket>(nlp);
//   tnlp->start_point().x = x0;  tnlp->begin(deadline);
//   app->OptimizeTNLP(GetRawPtr(tnlp));
//
// Internal to the Ipopt adapter: it forwards Ipopt's callbacks to the NLP (which caches one
// integration per point) and keeps the final primal-dual point for warm starts. Infinite
// bounds are translated to Ipopt's ±1e19 convention.

#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "../../grids/shooting_nlp.hpp"
#include "../../support/foreign_code.hpp"

namespace mintime {

/// The starting point handed to Ipopt; multipliers are used only when non-empty.
struct IpoptStartPoint {
  std::vector<double> x, z_lower, z_upper, lambda;
  bool has_multipliers() const { return !lambda.empty() || !z_lower.empty(); }
};

template <class Plant>
class IpoptTnlp final : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  explicit IpoptTnlp(ShootingNlp<Plant>& nlp) : nlp_(nlp) {}

  /// Prepares the next solve: its starting point and its wall-clock deadline.
  IpoptStartPoint& start_point() { return start_; }
  void begin(std::chrono::steady_clock::time_point deadline) {
    deadline_ = deadline;
    finalized_ = false;
    deadline_hit_ = false;
  }
  bool deadline_hit() const { return deadline_hit_; }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    const OwnCodeScope own;  // back in the library's code
    if (std::chrono::steady_clock::now() < deadline_) return true;
    deadline_hit_ = true;
    return false;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    const OwnCodeScope own;  // back in the library's code
    n = nlp_.variables();
    m = nlp_.constraints();
    nnz_jac_g = nlp_.jacobian_pattern().nonzeros();
    nnz_h_lag = nlp_.hessian_pattern().nonzeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    const OwnCodeScope own;  // back in the library's code
    nlp_.variable_bounds(x_l, x_u);
    nlp_.constraint_bounds(g_l, g_u);
    to_ipopt_infinity(x_l, x_u, n);
    to_ipopt_infinity(g_l, g_u, m);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override {
    const OwnCodeScope own;  // back in the library's code
    if (init_x) std::copy(start_.x.begin(), start_.x.end(), x);
    if (init_z) {
      if (static_cast<Index>(start_.z_lower.size()) != n || static_cast<Index>(start_.z_upper.size()) != n)
        return false;
      std::copy(start_.z_lower.begin(), start_.z_lower.end(), z_L);
      std::copy(start_.z_upper.begin(), start_.z_upper.end(), z_U);
    }
    if (init_lambda) {
      if (static_cast<Index>(start_.lambda.size()) != m) return false;
      std::copy(start_.lambda.begin(), start_.lambda.end(), lambda);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool new_x, Number& obj_value) override {
    const OwnCodeScope own;  // back in the library's code
    update(x, new_x);
    obj_value = nlp_.objective();
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index, const Number* x, bool new_x, Number* grad_f) override {
    const OwnCodeScope own;  // back in the library's code
    update(x, new_x);
    nlp_.objective_gradient(grad_f);
    return true;
  }
  bool eval_g(Index, const Number* x, bool new_x, Index, Number* g) override {
    const OwnCodeScope own;  // back in the library's code
    update(x, new_x);
    return nlp_.constraints(g);
  }
  bool eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    const OwnCodeScope own;  // back in the library's code
    if (values == nullptr) {
      const auto& p = nlp_.jacobian_pattern();
      std::copy(p.rows.begin(), p.rows.end(), iRow);
      std::copy(p.cols.begin(), p.cols.end(), jCol);
      return true;
    }
    update(x, new_x);
    return nlp_.jacobian(values);
  }
  bool eval_h(Index, const Number* x, bool new_x, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    const OwnCodeScope own;  // back in the library's code
    if (values == nullptr) {
      const auto& p = nlp_.hessian_pattern();
      std::copy(p.rows.begin(), p.rows.end(), iRow);
      std::copy(p.cols.begin(), p.cols.end(), jCol);
      return true;
    }
    update(x, new_x);
    return nlp_.hessian(obj_factor, lambda, values);
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L, const Number* z_U,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    const OwnCodeScope own;  // back in the library's code
    // assign() reuses the capacity of earlier solves of the same structure.
    final_.x.assign(x, x + n);
    final_.z_lower.assign(z_L, z_L + n);
    final_.z_upper.assign(z_U, z_U + n);
    final_.lambda.assign(lambda, lambda + m);
    finalized_ = true;
  }

  bool finalized() const { return finalized_; }
  const IpoptStartPoint& final_point() const { return final_; }

 private:
  void update(const Number* x, bool new_x) {
    if (new_x) nlp_.set_point(x);
  }
  static void to_ipopt_infinity(Number* lo, Number* hi, Index count) {
    for (Index i = 0; i < count; ++i) {
      if (lo[i] == -std::numeric_limits<double>::infinity()) lo[i] = -2e19;
      if (hi[i] == std::numeric_limits<double>::infinity()) hi[i] = 2e19;
    }
  }

  ShootingNlp<Plant>& nlp_;
  IpoptStartPoint start_;
  IpoptStartPoint final_;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  bool finalized_ = false;
  bool deadline_hit_ = false;
};

}  // namespace mintime
