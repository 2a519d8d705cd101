#pragma once
// mintime/solvers/native/linear/kkt_solver.hpp — one KKT matrix and the backend that factorises it.
//
//   mintime::KktSolver kkt(mintime::KktBackend::EigenLdlt);
//   kkt.build(n, m, nlp.hessian_pattern(), nlp.jacobian_pattern());  // pattern + symbolic analysis
//   kkt.matrix().assemble(hessian, jacobian, primal_diagonal, dual_diagonal);
//   int negative;  if (kkt.factorize(negative)) kkt.solve(rhs, step);  // rhs, step unpermuted
//
// The backends and what each offers: kkt_backend.hpp (their factorisation times are in the
// native_solver benchmark). The dispatch is a switch on the backend, not a virtual call; a
// backend left out of the build (kkt_backend_available) makes build() return false.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>

#include "eigen_ldlt.hpp"
#include "kkt_backend.hpp"
#include "kkt_matrix.hpp"
#include "klu_lu.hpp"
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
#include "cholmod_ldlt.hpp"
#include "umfpack_lu.hpp"
#endif

namespace mintime {

class KktSolver {
 public:
  explicit KktSolver(KktBackend backend = KktBackend::EigenLdlt) : backend_(backend) {}

  KktBackend backend() const { return backend_; }
  bool reports_inertia() const {
    return backend_ == KktBackend::EigenLdlt || backend_ == KktBackend::Cholmod;
  }

  /// Pattern, ordering and symbolic analysis; once per NLP structure. False if the backend
  /// refuses the pattern.
  bool build(int variables, int constraints, const SparsityPattern& hessian,
             const SparsityPattern& jacobian) {
    const bool full = backend_ == KktBackend::Klu || backend_ == KktBackend::Umfpack;
    matrix_.build(variables, constraints, hessian, jacobian, full);
    rhs_.setZero(matrix_.size());
    solution_.setZero(matrix_.size());
    residual_.setZero(matrix_.size());
    correction_.setZero(matrix_.size());
    full_storage_ = full;
    eigen_.reset();
    klu_.reset();
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
    cholmod_.reset();
    umfpack_.reset();
#endif
    switch (backend_) {
      case KktBackend::EigenLdlt:
        eigen_ = std::make_unique<EigenLdlt>();
        return eigen_->analyze(matrix_.matrix());
      case KktBackend::Klu: klu_ = std::make_unique<KluLu>(); return klu_->analyze(matrix_.matrix());
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
      case KktBackend::Cholmod:
        cholmod_ = std::make_unique<CholmodLdlt>();
        return cholmod_->analyze(matrix_.matrix());
      case KktBackend::Umfpack:
        umfpack_ = std::make_unique<UmfpackLu>();
        return umfpack_->analyze(matrix_.matrix());
#endif
      default: return false;
    }
  }

  KktMatrix& matrix() { return matrix_; }

  /// Numeric factorisation of the assembled matrix. `negative` = number of negative
  /// eigenvalues, or -1 when the backend cannot tell (LU). False on a singular matrix.
  bool factorize(int& negative) {
    negative = -1;
    // A local maximum: accumulating into the member would go through memory every entry.
    const double* values = matrix_.matrix().valuePtr();
    double norm = 0.0;
    for (Eigen::Index k = 0, nonzeros = matrix_.matrix().nonZeros(); k < nonzeros; ++k)
      norm = std::max(norm, std::abs(values[k]));
    matrix_norm_ = norm;
    switch (backend_) {
      case KktBackend::EigenLdlt: return eigen_->factorize(matrix_.matrix(), negative);
      case KktBackend::Klu: return klu_->factorize(matrix_.matrix(), negative);
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
      case KktBackend::Cholmod: return cholmod_->factorize(matrix_.matrix(), negative);
      case KktBackend::Umfpack: return umfpack_->factorize(matrix_.matrix(), negative);
#endif
      default: return false;
    }
  }

  /// After factorize() on an LDLᵀ backend: true if the last pivot is negative and belongs to
  /// a dense variable (the uniform grid's shared ΔT). Its Schur complement sums every
  /// interval's contribution, so on long grids rounding can flip its sign.
  bool dense_pivot_negative() const {
    if (!matrix_.last_is_dense_variable()) return false;
    switch (backend_) {
      case KktBackend::EigenLdlt: return eigen_->last_pivot() < 0.0;
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
      case KktBackend::Cholmod: return cholmod_->last_pivot() < 0.0;
#endif
      default: return false;
    }
  }

  /// Solves K·step = rhs after factorize(); both vectors in the unpermuted order
  /// (variables, then rows). `rhs` and `step` may not alias.
  ///
  /// Iterative refinement (up to max_refinements extra solves, until the residual is at
  /// rounding level): near convergence the barrier terms Σ = z / slack span many orders of
  /// magnitude and a factorisation without pivoting alone can lose most digits of the step.
  void solve(const double* rhs, double* step, int max_refinements = 3) {
    matrix_.permute(rhs, rhs_.data());
    backend_solve(rhs_, solution_);
    const double scale = rhs_.lpNorm<Eigen::Infinity>();
    for (int k = 0; k < max_refinements && scale > 0.0; ++k) {
      residual(solution_, residual_);  // rhs - K·solution
      if (!(residual_.lpNorm<Eigen::Infinity>() >
            1e-14 * (scale + matrix_norm_ * solution_.lpNorm<Eigen::Infinity>())))
        break;
      backend_solve(residual_, correction_);
      solution_ += correction_;
    }
    matrix_.unpermute(solution_.data(), step);
  }

 private:
  void backend_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    switch (backend_) {
      case KktBackend::EigenLdlt: eigen_->solve(matrix_.matrix(), b, x); break;
      case KktBackend::Klu: klu_->solve(matrix_.matrix(), b, x); break;
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
      case KktBackend::Cholmod: cholmod_->solve(matrix_.matrix(), b, x); break;
      case KktBackend::Umfpack: umfpack_->solve(matrix_.matrix(), b, x); break;
#endif
      default: break;
    }
  }

  /// out = rhs_ - K·x, K stored as its upper triangle or in full.
  void residual(const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
    out = rhs_;
    const auto& a = matrix_.matrix();
    const int* p = a.outerIndexPtr();
    const int* i = a.innerIndexPtr();
    const double* v = a.valuePtr();
    for (Eigen::Index col = 0; col < a.outerSize(); ++col)
      for (int k = p[col]; k < p[col + 1]; ++k) {
        const int row = i[k];
        out[row] -= v[k] * x[col];
        if (!full_storage_ && row != col) out[col] -= v[k] * x[row];
      }
  }

  KktBackend backend_;
  bool full_storage_ = false;
  double matrix_norm_ = 0.0;
  Eigen::VectorXd residual_, correction_;
  KktMatrix matrix_;
  Eigen::VectorXd rhs_, solution_;
  std::unique_ptr<EigenLdlt> eigen_;
  std::unique_ptr<KluLu> klu_;
#ifndef MINTIME_WITHOUT_GPL_SUITESPARSE
  std::unique_ptr<CholmodLdlt> cholmod_;
  std::unique_ptr<UmfpackLu> umfpack_;
#endif
};

}  // namespace mintime
