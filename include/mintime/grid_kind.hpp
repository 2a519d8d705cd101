#pragma once
// mintime/grid_kind.hpp — the two shooting grids of the paper.
//
//   problem.grid = mintime::Grid::Dynamic;   // one free ΔT_k per interval, minimise Σ ΔT_k
//   problem.grid = mintime::Grid::Uniform;   // one free ΔT shared by all intervals, minimise K·ΔT
//
// The dynamic grid (problem (6) of the paper) reaches the time-optimal sequence with as many
// intervals as the optimal control has arcs; the uniform grid is the reference method and
// needs a fine resolution to get close to the same T.

#include <string>

namespace mintime {

enum class Grid {
  Dynamic,  ///< each interval k has its own length ΔT_k (paper, problem (6))
  Uniform,  ///< all intervals share one length ΔT (the paper's reference method)
};

inline const char* to_string(Grid grid) { return grid == Grid::Dynamic ? "dynamic" : "uniform"; }

/// Parses "dynamic" or "uniform"; returns false (leaving `out` untouched) otherwise.
inline bool parse_grid(const std::string& name, Grid& out) {
  if (name == "dynamic") out = Grid::Dynamic;
  else if (name == "uniform") out = Grid::Uniform;
  else return false;
  return true;
}

}  // namespace mintime
