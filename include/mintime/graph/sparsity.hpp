#pragma once
// mintime/graph/sparsity.hpp — a sparse pattern built once from the edges of the graph.
//
//   mintime::SparsityBuilder jac;
//   int slot = jac.add(row, col);   // the same (row, col) always returns the same slot
//   mintime::SparsityPattern pattern = jac.pattern();
//   // evaluations then write value[slot] in place; the pattern never changes
//
// Edges ask for their slots at set-up and keep them, so assembling the Jacobian or Hessian
// is a loop of `values[slot] = ...` with no search and no allocation.

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace mintime {

/// Triplet pattern: non-zero number i sits at (rows[i], cols[i]).
struct SparsityPattern {
  std::vector<int> rows, cols;
  int nonzeros() const { return static_cast<int>(rows.size()); }
};

class SparsityBuilder {
 public:
  /// Returns the slot of (row, col), creating it on first use.
  int add(int row, int col) {
    const std::int64_t key = (static_cast<std::int64_t>(row) << 32) | static_cast<std::uint32_t>(col);
    auto [it, inserted] = slot_of_.try_emplace(key, static_cast<int>(pattern_.rows.size()));
    if (inserted) {
      pattern_.rows.push_back(row);
      pattern_.cols.push_back(col);
    }
    return it->second;
  }
  const SparsityPattern& pattern() const { return pattern_; }

 private:
  SparsityPattern pattern_;
  std::unordered_map<std::int64_t, int> slot_of_;
};

}  // namespace mintime
