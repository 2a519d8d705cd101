#pragma once
// mintime/solvers/native/inertia_correction.hpp — the primal-dual perturbation handler: which
// δ_w (on the Hessian block) and δ_c (on the constraint block) the next factorisation of the
// Newton system gets (Wächter & Biegler 2006, Algorithm IC; Ipopt's IpPDPerturbationHandler).
//
//   ipm::Perturbation p = inertia.first_trial(/*objective=*/true, mu);
//   for (;;) {
//     bool factored = /* factorise with p */;  if (first) inertia.first_factorisation(factored);
//     if (/* inertia right */) { inertia.accept(p); break; }
//     if (!inertia.next_trial(p, factored)) return false;   // δ_w beyond δ_w_max
//   }
//
// δ_w starts at 0; when it must grow it starts from δ_w⁰ (no earlier success in this solve)
// or from δ_w_last / 3, and grows by κ̄_w⁺ = 100 or κ_w⁺ = 8. A singular matrix adds
// δ_c = δ̄_c μ^κ_c. After max_degenerate_iterations iterations in a row whose unperturbed
// system was singular, the problem is judged degenerate and each step starts perturbed at
// δ_w_last / 3 and δ_c, as Ipopt does: the same steps, one factorisation fewer per iteration.
// (The uniform grid is such a problem: the first interval's position rows meet only later
// columns and the shared ΔT, and nothing regularises the nodes they couple.)

#include <algorithm>
#include <cmath>

#include "algorithm_parameters.hpp"

namespace mintime::ipm {

struct Perturbation {
  double delta_w = 0.0;  ///< added to the Hessian block's diagonal
  double delta_c = 0.0;  ///< subtracted from the constraint block's diagonal
};

class InertiaCorrection {
 public:
  /// A new solve: no perturbation remembered, no degeneracy seen.
  void reset() {
    delta_w_last_ = 0.0;
    singular_iterations_ = 0;
  }

  /// The first perturbation of a Newton step. `objective` false: a restoration step, which
  /// neither starts perturbed nor counts towards degeneracy or δ_w_last.
  Perturbation first_trial(bool objective, double mu) {
    objective_ = objective;
    delta_c_singular_ = P::delta_c_bar * std::pow(std::max(mu, P::delta_c_mu_min), P::kappa_c);
    start_perturbed_ =
        objective && singular_iterations_ >= P::max_degenerate_iterations && delta_w_last_ > 0.0;
    if (!start_perturbed_) return Perturbation{};
    return Perturbation{std::max(P::delta_w_min, delta_w_last_ / P::inverse_kappa_w_minus),
                        delta_c_singular_};
  }

  /// Whether the first factorisation of a step succeeded: counts the singular iterations in a row.
  void first_factorisation(bool factored) {
    if (objective_ && !start_perturbed_) singular_iterations_ = factored ? 0 : singular_iterations_ + 1;
  }

  /// The next perturbation after a rejected factorisation (`factored` false: singular). False
  /// once δ_w exceeds δ_w_max: no step.
  bool next_trial(Perturbation& p, bool factored) const {
    if (!factored && p.delta_c == 0.0) p.delta_c = delta_c_singular_;
    if (p.delta_w == 0.0)
      p.delta_w = delta_w_last_ == 0.0 ? P::delta_w_0
                                       : std::max(P::delta_w_min, delta_w_last_ / P::inverse_kappa_w_minus);
    else p.delta_w *= delta_w_last_ == 0.0 ? P::kappa_w_plus_bar : P::kappa_w_plus;
    return !(p.delta_w > P::delta_w_max);
  }

  /// The perturbation that gave the step; its δ_w is where the next step's search starts.
  void accept(const Perturbation& p) {
    if (objective_) delta_w_last_ = p.delta_w;
  }

  double last_delta_w() const { return delta_w_last_; }
  int singular_iterations() const { return singular_iterations_; }

 private:
  double delta_w_last_ = 0.0;
  double delta_c_singular_ = 0.0;
  int singular_iterations_ = 0;  ///< consecutive iterations whose unperturbed system was singular
  bool objective_ = true, start_perturbed_ = false;
};

}  // namespace mintime::ipm
