#pragma once
// mintime/solvers/native/linear/eigen_ldlt.hpp — Eigen's SimplicialLDLT as a KKT backend.
//
//   mintime::EigenLdlt ldlt;
//   ldlt.analyze(kkt.matrix());                  // once per pattern
//   int negative = 0;
//   if (ldlt.factorize(kkt.matrix(), negative)) ldlt.solve(rhs, solution);
//
// LDLᵀ without pivoting on the pre-ordered upper triangle (KktMatrix chooses the order, so
// Eigen is told to keep it: NaturalOrdering, Upper storage). factorize() goes straight to
// Eigen's numeric phase on the given matrix: SimplicialLDLT::factorize() would first build
// an (empty) temporary matrix, one heap allocation per factorisation. The signs of D give
// the inertia. No allocation after analyze() for matrices up to Eigen's stack limit
// (128 kB of work vectors, ~16000 unknowns).

#include <Eigen/SparseCholesky>

namespace mintime {

class EigenLdlt {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static constexpr bool full_storage = false;  ///< wants the upper triangle only
  static constexpr bool reports_inertia = true;

  bool analyze(const Matrix& a) {
    ldlt_.analyzePattern(a);
    return ldlt_.info() == Eigen::Success;
  }
  /// False on a zero pivot; `negative` = number of negative eigenvalues.
  bool factorize(const Matrix& a, int& negative) {
    ldlt_.factorize_in_place(a);
    if (ldlt_.info() != Eigen::Success) return false;
    const auto& d = ldlt_.diagonal();
    negative = 0;
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (!(d[i] != 0.0) || !std::isfinite(d[i])) return false;
      if (d[i] < 0.0) ++negative;
    }
    return true;
  }
  void solve(const Matrix&, const Eigen::VectorXd& rhs, Eigen::VectorXd& x) { x = ldlt_.solve(rhs); }
  /// The last pivot of the factorisation (elimination order) after factorize().
  double last_pivot() const { return ldlt_.diagonal()[ldlt_.diagonal().size() - 1]; }

 private:
  struct Factorization : Eigen::SimplicialLDLT<Matrix, Eigen::Upper, Eigen::NaturalOrdering<int>> {
    void factorize_in_place(const Matrix& a) { this->template factorize_preordered<true>(a); }
    const Eigen::VectorXd& diagonal() const { return this->m_diag; }  // vectorD() returns a copy
  };
  Factorization ldlt_;
};

}  // namespace mintime
