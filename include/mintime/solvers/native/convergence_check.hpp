#pragma once
// mintime/solvers/native/convergence_check.hpp — the optimality error and the termination
// tests: converged, acceptable, iteration limit, deadline.
//
//   const ipm::OptimalityError e = ipm::optimality_error(data, /*mu=*/0.0);   // E_0: the NLP's
//   IpmOutcome outcome;
//   if (check.done(e.value(), data.max_violation(), data.iterations, settings, outcome)) return outcome;
//   if (clock.next_would_overrun(data.iterations, data.deadline)) return IpmOutcome::TimeLimit;

#include <algorithm>
#include <chrono>
#include <cmath>

#include "interior_point_types.hpp"
#include "ipm_data.hpp"

namespace mintime::ipm {

/// Ipopt's scaled optimality error of the barrier problem (W&B eq. 5):
/// E_μ = max(‖dual‖∞ / s_d, ‖c‖∞, ‖complementarity - μ‖∞ / s_c). Large multipliers scale
/// the dual and complementarity parts down, so that a degenerate problem (whose multipliers
/// grow without bound) can still converge.
struct OptimalityError {
  double dual = 0.0;             ///< ‖∇f + Jᵀλ - z_L + z_U‖∞ and ‖-λ - v_L + v_U‖∞
  double primal = 0.0;           ///< ‖c(x, s)‖∞
  double complementarity = 0.0;  ///< ‖Z·slack - μ‖∞ over every bound
  double s_d = 1.0, s_c = 1.0;   ///< the scaling factors

  double value() const { return std::max({dual / s_d, primal, complementarity / s_c}); }
};

/// E_μ at the current iterate (mu = 0: the NLP's own error).
inline OptimalityError optimality_error(const IpmData& data, double mu) {
  const Iterate& it = data.it;
  const BoundBlock& xb = data.problem.x_bounds;
  const BoundBlock& sb = data.problem.s_bounds;
  OptimalityError e;
  double multiplier_sum = 0.0, bound_sum = 0.0;  // summed in index order, x before s
  int bounds = 0;
  for (int i = 0; i < data.n(); ++i) {
    if (data.problem.fixed(i)) continue;
    e.dual =
        std::max(e.dual, std::abs(data.grad[idx(i)] + data.jtl[idx(i)] - it.z_L[idx(i)] + it.z_U[idx(i)]));
    xb.complementarity(i, it.x, it.z_L, it.z_U, mu, e.complementarity, bound_sum, bounds);
  }
  for (int r = 0; r < data.m(); ++r) {
    multiplier_sum += std::abs(it.lambda[idx(r)]);
    if (!data.problem.inequality(r)) continue;
    e.dual = std::max(e.dual, std::abs(-it.lambda[idx(r)] - it.v_L[idx(r)] + it.v_U[idx(r)]));
    sb.complementarity(r, it.s, it.v_L, it.v_U, mu, e.complementarity, bound_sum, bounds);
  }
  e.s_d = std::max(P::s_max, (multiplier_sum + bound_sum) / std::max(1, data.m() + bounds)) / P::s_max;
  e.s_c = std::max(P::s_max, bound_sum / std::max(1, bounds)) / P::s_max;
  e.primal = data.max_violation();
  return e;
}

/// Converged, acceptable (the acceptable level held for acceptable_iterations iterations in
/// a row) or out of iterations.
class ConvergenceCheck {
 public:
  void begin() { acceptable_count_ = 0; }

  /// True if the solve stops here, with `outcome`.
  bool done(double error, double violation, int iterations, const IpmSettings& s, IpmOutcome& outcome) {
    if (error <= s.tolerance && violation <= s.constraint_tolerance) {
      outcome = IpmOutcome::Converged;
      return true;
    }
    const double acceptable_violation =
        std::max(s.constraint_tolerance, AlgorithmParameters::acceptable_violation_min);
    acceptable_count_ =
        (error <= s.acceptable_tolerance && violation <= acceptable_violation) ? acceptable_count_ + 1 : 0;
    if (acceptable_count_ >= s.acceptable_iterations) {
      outcome = IpmOutcome::Acceptable;
      return true;
    }
    if (iterations >= s.max_iterations) {
      outcome = IpmOutcome::MaxIterations;
      return true;
    }
    return false;
  }

 private:
  int acceptable_count_ = 0;
};

/// The deadline test before each iteration: stop when the next iteration would probably end
/// past the deadline (the longest one so far as the estimate), not when it has passed, so
/// that a real-time step does not overrun.
class IterationClock {
  using Clock = std::chrono::steady_clock;

 public:
  void begin() {
    longest_ = Clock::duration{0};
    start_ = Clock::now();
  }
  bool next_would_overrun(int iterations, Clock::time_point deadline) {
    const auto now = Clock::now();
    if (now + longest_ >= deadline) return true;
    if (iterations > 0) longest_ = std::max(longest_, now - start_);
    start_ = now;
    return false;
  }

 private:
  Clock::duration longest_{0};
  Clock::time_point start_{};
};

}  // namespace mintime::ipm
