#pragma once
// mintime/solvers/native/linear/kkt_matrix.hpp — the interior-point KKT matrix on a fixed pattern.
//
//   mintime::KktMatrix kkt;
//   kkt.build(nlp.variables(), nlp.constraints(), nlp.hessian_pattern(), nlp.jacobian_pattern(),
//             /*full_storage=*/false);                       // once per grid size
//   kkt.assemble(hessian, jacobian, primal_diagonal, dual_diagonal);   // every iteration
//   backend.factorize(kkt.matrix());
//
// The matrix is  [ W + Σ + δ_w·I    Jᵀ ]
//                [ J               −D  ]
// (D > 0: constraint regularisation plus the eliminated slacks), stored in compressed
// columns, either the upper triangle (the LDLᵀ backends) or both triangles (LU backends).
//
// Ordering: the unknowns are permuted once so that each constraint row comes right before
// the last variable it touches, and variables that touch very many rows (the shared interval
// length of the uniform grid) come last. On a shooting grid this is time order
// (u_k, ΔT_k, interior checks of k, then per state component: continuity row, s_{k+1,i}),
// the order of a Riccati recursion: the factor is banded, so fill and work grow linearly
// with the number of nodes, and the pivots keep their signs without numerical pivoting —
// a row is pivoted after the variables it shares with the past (negative pivot), the new
// node component right after its row (positive pivot, even where W and Σ vanish). The permuted matrix is
// assembled directly, through position maps computed at set-up, so assembly is a loop of additions with no
// search and no allocation.

#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

#include "../../../graph/sparsity.hpp"

namespace mintime {

class KktMatrix {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  void build(int variables, int constraints, const SparsityPattern& hessian, const SparsityPattern& jacobian,
             bool full_storage) {
    n_ = variables;
    m_ = constraints;
    const int size = n_ + m_;
    order(jacobian);

    // Every contribution as a (permuted row, permuted column) pair; positions resolved below.
    std::vector<Eigen::Triplet<double, int>> entries;
    auto add = [&](int a, int b) {
      const int i = position_[static_cast<std::size_t>(a)], j = position_[static_cast<std::size_t>(b)];
      if (full_storage) {
        entries.emplace_back(i, j, 0.0);
        entries.emplace_back(j, i, 0.0);
      } else {
        entries.emplace_back(std::min(i, j), std::max(i, j), 0.0);
      }
    };
    for (int k = 0; k < size; ++k) add(k, k);
    for (int k = 0; k < hessian.nonzeros(); ++k) add(hessian.rows[idx(k)], hessian.cols[idx(k)]);
    for (int k = 0; k < jacobian.nonzeros(); ++k) add(n_ + jacobian.rows[idx(k)], jacobian.cols[idx(k)]);
    matrix_.resize(size, size);
    matrix_.setFromTriplets(entries.begin(), entries.end());
    matrix_.makeCompressed();

    auto slot = [&](int a, int b) {
      const int i = position_[idx(a)], j = position_[idx(b)];
      const int row = full_storage ? i : std::min(i, j), col = full_storage ? j : std::max(i, j);
      const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col];
      const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - matrix_.innerIndexPtr());
    };
    auto mirror = [&](int a, int b) { return (full_storage && a != b) ? slot(b, a) : -1; };
    diagonal_.resize(idx(size));
    for (int k = 0; k < size; ++k) diagonal_[idx(k)] = slot(k, k);
    hessian_slot_.resize(idx(hessian.nonzeros()));
    hessian_mirror_.resize(idx(hessian.nonzeros()));
    for (int k = 0; k < hessian.nonzeros(); ++k) {
      hessian_slot_[idx(k)] = slot(hessian.rows[idx(k)], hessian.cols[idx(k)]);
      hessian_mirror_[idx(k)] = hessian.rows[idx(k)] == hessian.cols[idx(k)]
                                    ? -1
                                    : mirror(hessian.rows[idx(k)], hessian.cols[idx(k)]);
    }
    jacobian_slot_.resize(idx(jacobian.nonzeros()));
    jacobian_mirror_.resize(idx(jacobian.nonzeros()));
    for (int k = 0; k < jacobian.nonzeros(); ++k) {
      jacobian_slot_[idx(k)] = slot(n_ + jacobian.rows[idx(k)], jacobian.cols[idx(k)]);
      jacobian_mirror_[idx(k)] = mirror(n_ + jacobian.rows[idx(k)], jacobian.cols[idx(k)]);
    }
  }

  /// Writes the matrix: Hessian values (hessian_pattern order, lower triangle), Jacobian values,
  /// the primal diagonal (Σ + δ_w, one per variable) and the dual diagonal (−D, one per row).
  void assemble(const double* hessian, const double* jacobian, const double* primal_diagonal,
                const double* dual_diagonal) {
    double* v = matrix_.valuePtr();
    std::fill(v, v + matrix_.nonZeros(), 0.0);
    for (std::size_t k = 0; k < hessian_slot_.size(); ++k) {
      v[hessian_slot_[k]] += hessian[k];
      if (hessian_mirror_[k] >= 0) v[hessian_mirror_[k]] += hessian[k];
    }
    for (std::size_t k = 0; k < jacobian_slot_.size(); ++k) {
      v[jacobian_slot_[k]] += jacobian[k];
      if (jacobian_mirror_[k] >= 0) v[jacobian_mirror_[k]] += jacobian[k];
    }
    for (int i = 0; i < n_; ++i) v[diagonal_[idx(i)]] += primal_diagonal[i];
    for (int r = 0; r < m_; ++r) v[diagonal_[idx(n_ + r)]] += dual_diagonal[r];
  }

  const Matrix& matrix() const { return matrix_; }
  int size() const { return n_ + m_; }
  int variables() const { return n_; }
  int constraints() const { return m_; }

  /// True if the last unknown in elimination order is a dense variable (one coupling most
  /// rows, such as the uniform grid's shared ΔT; see order()).
  bool last_is_dense_variable() const { return last_dense_; }
  /// Unknown k (variables first, then rows) sits at position(k) of the permuted system.
  int position(int k) const { return position_[idx(k)]; }
  /// out[position(k)] = in[k]
  void permute(const double* in, double* out) const {
    for (int k = 0; k < n_ + m_; ++k) out[position_[idx(k)]] = in[k];
  }
  /// out[k] = in[position(k)]
  void unpermute(const double* in, double* out) const {
    for (int k = 0; k < n_ + m_; ++k) out[k] = in[position_[idx(k)]];
  }

 private:
  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }

  void order(const SparsityPattern& jacobian) {
    std::vector<int> column_count(idx(n_), 0), last_variable(idx(m_), -1);
    for (int k = 0; k < jacobian.nonzeros(); ++k) ++column_count[idx(jacobian.cols[idx(k)])];
    // "Dense" variables are eliminated last: one that couples every row would otherwise
    // connect all later rows and fill the factor completely.
    const int dense = std::max(16, m_ / 4);
    auto is_dense = [&](int c) { return column_count[idx(c)] > dense; };
    for (int k = 0; k < jacobian.nonzeros(); ++k) {
      const int r = jacobian.rows[idx(k)], c = jacobian.cols[idx(k)];
      if (!is_dense(c)) last_variable[idx(r)] = std::max(last_variable[idx(r)], c);
    }
    std::vector<std::vector<int>> rows_before(idx(n_));
    std::vector<int> trailing_rows;
    for (int r = 0; r < m_; ++r) {
      if (last_variable[idx(r)] >= 0) rows_before[idx(last_variable[idx(r)])].push_back(r);
      else trailing_rows.push_back(r);
    }
    position_.assign(idx(n_ + m_), -1);
    int next = 0;
    for (int c = 0; c < n_; ++c) {
      if (is_dense(c)) continue;
      for (int r : rows_before[idx(c)]) position_[idx(n_ + r)] = next++;
      position_[idx(c)] = next++;
    }
    last_dense_ = false;
    for (int c = 0; c < n_; ++c)
      if (is_dense(c)) {
        position_[idx(c)] = next++;
        last_dense_ = next == n_ + m_;
      }
    for (int r : trailing_rows) position_[idx(n_ + r)] = next++;
  }

  int n_ = 0, m_ = 0;
  Matrix matrix_;
  std::vector<int> position_;
  bool last_dense_ = false;
  std::vector<int> diagonal_, hessian_slot_, hessian_mirror_, jacobian_slot_, jacobian_mirror_;
};

}  // namespace mintime
