#pragma once
// mintime/solvers/native/linear/cholmod_ldlt.hpp — CHOLMOD's simplicial LDLᵀ as a KKT backend.
//
//   mintime::CholmodLdlt ldlt;
//   ldlt.analyze(kkt.matrix());        // symbolic analysis once per pattern
//   int negative = 0;
//   if (ldlt.factorize(kkt.matrix(), negative)) ldlt.solve(rhs, solution);
//
// CHOLMOD factorises the regularised quasi-definite KKT matrix as LDLᵀ without pivoting, in
// the order KktMatrix chose (CHOLMOD_NATURAL, no postordering). Its supernodal method is
// LLᵀ only and needs a positive definite matrix, so it cannot factorise a KKT matrix: the
// simplicial LDLᵀ is used at every size. The matrix is passed without copying (a
// cholmod_sparse header over the Eigen arrays) and the factor is refactorised in place. The
// triangular solves run directly on CHOLMOD's factor (unit L, D on its diagonal, natural
// order): cholmod_solve2 reallocates its work space on every call.
//
// Licence: CHOLMOD's Core and Cholesky modules used here are LGPL-2.1+ (SuiteSparse 5.x).

#include <cholmod.h>
#include <Eigen/SparseCore>
#include <cmath>

namespace mintime {

class CholmodLdlt {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static constexpr bool full_storage = false;
  static constexpr bool reports_inertia = true;

  CholmodLdlt() {
    cholmod_start(&common_);
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_NATURAL;
    common_.postorder = 0;
    common_.supernodal = CHOLMOD_SIMPLICIAL;
    common_.final_ll = 0;  // keep LDLᵀ
    common_.final_asis = 1;
    common_.quick_return_if_not_posdef = 0;
    common_.print = 0;
  }
  ~CholmodLdlt() {
    release();
    cholmod_finish(&common_);
  }
  CholmodLdlt(const CholmodLdlt&) = delete;
  CholmodLdlt& operator=(const CholmodLdlt&) = delete;

  bool analyze(const Matrix& a) {
    release();
    wrap(a);
    factor_ = cholmod_analyze(&view_, &common_);
    // solve() relies on the natural order (no permutation) and a simplicial LDLᵀ factor.
    return factor_ != nullptr && common_.status == CHOLMOD_OK && factor_->ordering == CHOLMOD_NATURAL &&
           !factor_->is_super;
  }
  bool factorize(const Matrix& a, int& negative) {
    if (factor_ == nullptr) return false;
    wrap(a);
    if (!cholmod_factorize(&view_, factor_, &common_)) return false;
    if (factor_->minor < factor_->n || factor_->is_ll) return false;  // zero pivot, or not LDLᵀ
    // Simplicial LDLᵀ keeps D on the diagonal of L (first entry of each column).
    const auto* p = static_cast<const int*>(factor_->p);
    const auto* x = static_cast<const double*>(factor_->x);
    negative = 0;
    for (std::size_t j = 0; j < factor_->n; ++j) {
      const double d = x[p[j]];
      if (!(d != 0.0) || !std::isfinite(d)) return false;
      if (d < 0.0) ++negative;
    }
    return true;
  }
  /// The last pivot of the factorisation (elimination order) after factorize().
  double last_pivot() const {
    const auto* p = static_cast<const int*>(factor_->p);
    return static_cast<const double*>(factor_->x)[p[factor_->n - 1]];
  }
  void solve(const Matrix&, const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
    const auto* p = static_cast<const int*>(factor_->p);
    const auto* i = static_cast<const int*>(factor_->i);
    const auto* nz = static_cast<const int*>(factor_->nz);
    const auto* x = static_cast<const double*>(factor_->x);
    const int n = static_cast<int>(factor_->n);
    out = rhs;
    for (int j = 0; j < n; ++j) {  // L y = b (unit diagonal; column j starts with D_j)
      const double yj = out[j];
      for (int k = p[j] + 1; k < p[j] + nz[j]; ++k) out[i[k]] -= x[k] * yj;
    }
    for (int j = 0; j < n; ++j) out[j] /= x[p[j]];  // D z = y
    for (int j = n - 1; j >= 0; --j) {              // Lᵀ x = z
      double xj = out[j];
      for (int k = p[j] + 1; k < p[j] + nz[j]; ++k) xj -= x[k] * out[i[k]];
      out[j] = xj;
    }
  }

 private:
  void wrap(const Matrix& a) {
    view_ = cholmod_sparse{};
    view_.nrow = view_.ncol = static_cast<std::size_t>(a.rows());
    view_.nzmax = static_cast<std::size_t>(a.nonZeros());
    view_.p = const_cast<int*>(a.outerIndexPtr());
    view_.i = const_cast<int*>(a.innerIndexPtr());
    view_.x = const_cast<double*>(a.valuePtr());
    view_.stype = 1;  // upper triangle
    view_.itype = CHOLMOD_INT;
    view_.xtype = CHOLMOD_REAL;
    view_.dtype = CHOLMOD_DOUBLE;
    view_.sorted = 1;
    view_.packed = 1;
  }
  void release() {
    if (factor_) cholmod_free_factor(&factor_, &common_);
  }

  cholmod_common common_{};
  cholmod_sparse view_{};
  cholmod_factor* factor_ = nullptr;
};

}  // namespace mintime
