#pragma once
// mintime/solvers/native/linear/umfpack_lu.hpp — UMFPACK's multifrontal LU as a KKT backend.
//
//   mintime::UmfpackLu lu;
//   lu.analyze(kkt.matrix());          // both triangles stored; symbolic analysis once
//   int negative = -1;                 // LU reports no inertia
//   if (lu.factorize(kkt.matrix(), negative)) lu.solve(rhs, solution);
//
// Pivoting LU for comparison and as a second robust fallback. UMFPACK builds a new numeric
// object at every factorisation (it allocates: not for the real-time path); the solve uses
// preallocated work arrays (umfpack_di_wsolve).
//
// Licence: UMFPACK is GPL-2.0+ in SuiteSparse 5.x. A program that links it must be
// distributed under the GPL; the library links it only because the user asked for all
// SuiteSparse backends (see the README).

#include <umfpack.h>
#include <Eigen/SparseCore>
#include <vector>

namespace mintime {

class UmfpackLu {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static constexpr bool full_storage = true;
  static constexpr bool reports_inertia = false;

  UmfpackLu() { umfpack_di_defaults(control_); }
  ~UmfpackLu() { release(); }
  UmfpackLu(const UmfpackLu&) = delete;
  UmfpackLu& operator=(const UmfpackLu&) = delete;

  bool analyze(const Matrix& a) {
    release();
    const int n = static_cast<int>(a.rows());
    work_i_.assign(static_cast<std::size_t>(n), 0);
    work_.assign(static_cast<std::size_t>(5 * n), 0.0);
    return umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), &symbolic_, control_,
                               info_) == UMFPACK_OK;
  }
  bool factorize(const Matrix& a, int& negative) {
    negative = -1;
    if (symbolic_ == nullptr) return false;
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    return umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic_, &numeric_,
                              control_,
                              info_) == UMFPACK_OK;  // UMFPACK_WARNING_singular_matrix counts as failure
  }
  void solve(const Matrix& a, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
    x.resize(rhs.size());
    umfpack_di_wsolve(UMFPACK_A, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), x.data(), rhs.data(),
                      numeric_, control_, info_, work_i_.data(), work_.data());
  }

 private:
  void release() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }
  double control_[UMFPACK_CONTROL]{};
  double info_[UMFPACK_INFO]{};
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  std::vector<int> work_i_;
  std::vector<double> work_;
};

}  // namespace mintime
