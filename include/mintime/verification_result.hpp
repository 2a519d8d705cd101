#pragma once
// mintime/verification_result.hpp — what the independent check of a plan measured.
//
//   if (!solution.verification.passed) std::cerr << solution.verification.describe() << "\n";

#include <cstdio>
#include <string>

namespace mintime {

struct Verification {
  bool performed = false;  ///< false when switched off or when the solve did not converge
  bool passed = false;
  double target_error =
      0.0;  ///< how far x(T) misses the target (beyond its tolerance) and the terminal constraints
  double bound_violation = 0.0;  ///< worst excess over a state, control or ΔT bound
  double node_error = 0.0;       ///< max |x(t_k) - s_k|: the NLP's nodes against the re-simulation
  double path_violation = 0.0;   ///< worst excess of the path constraints h(x, u) (0 without any)
  double ms = 0.0;               ///< cost of the check

  std::string describe() const {
    char text[240];
    std::snprintf(text, sizeof text,
                  "re-simulation: target error %.3g, bound violation %.3g, path constraint violation %.3g, "
                  "node error %.3g",
                  target_error, bound_violation, path_violation, node_error);
    return text;
  }
};

}  // namespace mintime
