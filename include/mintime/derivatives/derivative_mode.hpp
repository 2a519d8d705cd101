#pragma once
// mintime/derivatives/derivative_mode.hpp — how the NLP's derivatives are obtained.
//
//   options.derivatives = mintime::Derivatives::Exact;            // default
//   options.derivatives = mintime::Derivatives::FiniteDifference; // as in the paper
//   options.derivatives = mintime::Derivatives::LimitedMemory;    // exact Jacobian, L-BFGS Hessian
//
// Exact derivatives need no tuning and cost the fewest solver iterations; finite differences
// are there to compare with the paper; the limited-memory Hessian avoids second derivatives
// for plants whose second derivatives are expensive.

#include <string>

namespace mintime {

enum class Derivatives {
  Exact,             ///< Jacobian and Lagrangian Hessian by forward automatic differentiation
  FiniteDifference,  ///< central differences of the interval integration (Jacobian and Hessian)
  LimitedMemory,     ///< exact Jacobian, Hessian approximated by the solver's limited-memory BFGS
};

inline const char* to_string(Derivatives mode) {
  switch (mode) {
    case Derivatives::Exact: return "exact";
    case Derivatives::FiniteDifference: return "finite-difference";
    case Derivatives::LimitedMemory: return "lbfgs";
  }
  return "unknown";
}

/// Parses "exact", "finite-difference" or "lbfgs"; returns false (leaving `out` untouched) otherwise.
inline bool parse_derivatives(const std::string& name, Derivatives& out) {
  if (name == "exact") out = Derivatives::Exact;
  else if (name == "finite-difference") out = Derivatives::FiniteDifference;
  else if (name == "lbfgs") out = Derivatives::LimitedMemory;
  else return false;
  return true;
}

}  // namespace mintime
