#pragma once
// mintime/solvers/native/barrier_update.hpp — the monotone (Fiacco–McCormick) update of the
// barrier parameter (Wächter & Biegler 2006, eq. 7; Ipopt's IpMonotoneMuUpdate):
//   once E_μ(x, s, λ, z) <= κ_ε μ:   μ <- max(tol/10, min(κ_μ μ, μ^θ_μ)).
//
//   ipm::MonotoneMuUpdate update;  update.begin(/*primal_dual_warm_start=*/false);
//   if (update.update(mu, tolerance, [&](double m) { return barrier_error(m); })) filter.reset();
//
// A primal-dual warm start lowers μ one step per iteration: its pushed-off active bounds sit
// at z·slack ~ bound push, and jumping straight to tol/10 would ask the first Newton step to
// move them by orders of magnitude (many more iterations instead of one).

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithm_parameters.hpp"

namespace mintime::ipm {

class MonotoneMuUpdate {
 public:
  void begin(bool primal_dual_warm_start) {
    max_updates_ = primal_dual_warm_start ? 1 : std::numeric_limits<int>::max();
  }

  /// Lowers mu while the barrier problem counts as solved (`barrier_error(mu)`: E_μ at the
  /// current iterate). True if mu changed: a new barrier problem, whose filter starts empty.
  template <class BarrierError>
  bool update(double& mu, double tolerance, BarrierError&& barrier_error) const {
    const double mu_floor = tolerance / P::tol_over_mu_min;
    bool changed = false;
    for (int updates = 0;
         updates < max_updates_ && mu > mu_floor && barrier_error(mu) <= P::kappa_epsilon * mu; ++updates) {
      const double next = std::max(mu_floor, std::min(P::kappa_mu * mu, std::pow(mu, P::theta_mu)));
      if (next >= mu) break;
      mu = next;
      changed = true;
    }
    return changed;
  }

 private:
  int max_updates_ = 1;
};

}  // namespace mintime::ipm
