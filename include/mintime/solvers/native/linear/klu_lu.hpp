#pragma once
// mintime/solvers/native/linear/klu_lu.hpp — KLU's sparse LU with partial pivoting as a KKT backend.
//
//   mintime::KluLu lu;
//   lu.analyze(kkt.matrix());          // both triangles stored; symbolic analysis once
//   int negative = -1;                 // LU reports no inertia
//   if (lu.factorize(kkt.matrix(), negative)) lu.solve(rhs, solution);
//
// The robust fallback: KLU pivots, so it factorises KKT matrices on which LDLᵀ without
// pivoting breaks down. It gives no inertia; the interior-point method then uses the
// inertia-free curvature test instead. The first factorisation chooses the pivots
// (klu_factor); later ones reuse them in place (klu_refactor, no allocation) unless the
// reciprocal pivot growth says they went bad, in which case KLU pivots afresh.
//
// Licence: KLU is LGPL-2.1+ (SuiteSparse 5.x).

#include <klu.h>
#include <Eigen/SparseCore>

namespace mintime {

class KluLu {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static constexpr bool full_storage = true;
  static constexpr bool reports_inertia = false;

  KluLu() { klu_defaults(&common_); }
  ~KluLu() { release(); }
  KluLu(const KluLu&) = delete;
  KluLu& operator=(const KluLu&) = delete;

  bool analyze(const Matrix& a) {
    release();
    n_ = static_cast<int>(a.rows());
    symbolic_ =
        klu_analyze(n_, const_cast<int*>(a.outerIndexPtr()), const_cast<int*>(a.innerIndexPtr()), &common_);
    return symbolic_ != nullptr;
  }
  bool factorize(const Matrix& a, int& negative) {
    negative = -1;
    if (symbolic_ == nullptr) return false;
    int* p = const_cast<int*>(a.outerIndexPtr());
    int* i = const_cast<int*>(a.innerIndexPtr());
    double* x = const_cast<double*>(a.valuePtr());
    if (numeric_ != nullptr && klu_refactor(p, i, x, symbolic_, numeric_, &common_) &&
        klu_rgrowth(p, i, x, symbolic_, numeric_, &common_) && common_.rgrowth > 1e-10 &&
        klu_rcond(symbolic_, numeric_, &common_) && common_.rcond > 1e-14)
      return true;
    if (numeric_ != nullptr) klu_free_numeric(&numeric_, &common_);
    numeric_ = klu_factor(p, i, x, symbolic_, &common_);
    return numeric_ != nullptr && common_.status == KLU_OK && klu_rcond(symbolic_, numeric_, &common_) &&
           common_.rcond > 1e-16;
  }
  void solve(const Matrix&, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
    x = rhs;
    klu_solve(symbolic_, numeric_, n_, 1, x.data(), &common_);
  }

 private:
  void release() {
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
  }
  klu_common common_{};
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  int n_ = 0;
};

}  // namespace mintime
