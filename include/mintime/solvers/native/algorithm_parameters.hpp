#pragma once
// mintime/solvers/native/algorithm_parameters.hpp — every constant of the native interior point,
// named after its symbol in Wächter & Biegler (2006) or its Ipopt option where it has one.
//
//   using P = mintime::ipm::AlgorithmParameters;             // ipm::P inside the parts
//   const double tau = std::max(P::tau_min, 1.0 - mu);            // fraction to the boundary
//   mu = std::max(mu_floor, std::min(P::kappa_mu * mu, std::pow(mu, P::theta_mu)));
//
// Compile-time constants, so that the hot loops see literals. The options a user sets
// (tolerances, iteration limit, print level) are in SolverOptions, not here.

#include "../../problem.hpp"  // detail::kNoBound, shared with validate()

namespace mintime::ipm {

struct AlgorithmParameters {
  // --- Bounds and the starting point ---------------------------------------------------
  static constexpr double infinite_bound =
      detail::kNoBound;  ///< |bound| >= this is no bound (Ipopt's nlp_upper_bound_inf; validate() agrees)
  static constexpr double fixed_variable_tol =
      1e-12;  ///< x_U - x_L <= this·max(1, |x_L|): a fixed parameter, outside the barrier
  static constexpr double bound_frac_over_push =
      0.5;  ///< κ₂ / κ₁: Ipopt's bound_frac as a fraction of the bound push
  static constexpr double multiplier_floor = 1e-8;  ///< smallest warm-start bound multiplier z (scaled)
  static constexpr double tiny_slack = 1e-300;      ///< floor of a slack in mu / slack
  static constexpr double lambda_max =
      1e3;  ///< least-squares λ above this are dropped (Ipopt's constr_mult_init_max)
  static constexpr double least_squares_dual_reg =
      1e-12;  ///< -D of the least-squares system (nonsingular with dependent rows)

  // --- Barrier parameter (monotone Fiacco–McCormick update) ---------------------------
  static constexpr double kappa_epsilon = 10.0;    ///< κ_ε: barrier problem solved once E_μ <= κ_ε μ
  static constexpr double kappa_mu = 0.2;          ///< κ_μ: linear decrease μ <- κ_μ μ
  static constexpr double theta_mu = 1.5;          ///< θ_μ: superlinear decrease μ <- μ^θ_μ
  static constexpr double tol_over_mu_min = 10.0;  ///< μ never drops below tol / this (W&B eq. 7)

  // --- Optimality error ----------------------------------------------------------------
  static constexpr double s_max =
      100.0;  ///< s_max: multipliers above this average scale the dual and complementarity errors

  // --- Barrier function ----------------------------------------------------------------
  static constexpr double kappa_d = 1e-5;  ///< κ_d: linear damping κ_d μ (v - l) of one-sided bounds

  // --- Newton system and inertia correction (Ipopt's PD perturbation handler) ------------
  static constexpr double delta_w_0 = 1e-4;          ///< δ_w⁰: first primal regularisation of a solve
  static constexpr double delta_w_min = 1e-20;       ///< δ_w_min: smallest primal regularisation
  static constexpr double delta_w_max = 1e40;        ///< δ_w_max: beyond it the step is given up
  static constexpr double kappa_w_plus_bar = 100.0;  ///< κ̄_w⁺: growth of δ_w while no δ_w was ever needed
  static constexpr double kappa_w_plus = 8.0;        ///< κ_w⁺: growth of δ_w after an earlier success
  /// 1/κ_w⁻ (κ_w⁻ = 1/3): a new iteration starts from δ_w_last / this. Stored as the divisor,
  /// because δ_w/3 and δ_w·(1/3) round differently.
  static constexpr double inverse_kappa_w_minus = 3.0;
  static constexpr double delta_c_bar =
      1e-8;  ///< δ̄_c: dual regularisation δ_c = δ̄_c μ^κ_c of a singular system
  static constexpr double kappa_c = 0.25;          ///< κ_c
  static constexpr double delta_c_mu_min = 1e-20;  ///< μ in δ̄_c μ^κ_c is at least this
  static constexpr int max_degenerate_iterations =
      3;  ///< Ipopt's degen_iters_max: singular in a row, then start perturbed
  static constexpr int max_perturbation_trials = 60;  ///< factorisations per Newton step at most
  static constexpr double fixed_variable_diagonal =
      1e12;                                       ///< KKT diagonal of a fixed variable (its step is ~0)
  static constexpr double sigma_min = 1e-14;      ///< floor of Σ_s + δ_w before it is inverted
  static constexpr double curvature_min = 1e-10;  ///< inertia-free test: dxᵀ(W + Σ + δ_w)dx >= this·|dx|²
  static constexpr double restoration_zeta_min =
      1e-8;  ///< ζ = max(this, sqrt(μ)): metric of the Gauss–Newton restoration step

  // --- Step and line search ------------------------------------------------------------
  static constexpr double tau_min = 0.99;  ///< τ_min: fraction to the boundary τ = max(τ_min, 1 - μ)
  static constexpr double kappa_sigma = 1e10;  ///< κ_Σ: bound multipliers stay within [1/κ_Σ, κ_Σ]·μ/slack
  static constexpr double theta_max_fact =
      1e4;  ///< θ_max = this·max(1, θ(x₀)): the filter's upper bound on θ
  static constexpr double theta_min_fact = 1e-4;  ///< θ_min = this·max(1, θ(x₀)): "nearly feasible"
  static constexpr double gamma_theta = 1e-5;     ///< γ_θ: required decrease of θ
  static constexpr double gamma_phi = 1e-8;       ///< γ_φ: required decrease of φ, relative to θ
  static constexpr double delta = 1.0;     ///< δ: switching condition α (-∇φᵀd)^s_φ > δ θ^s_θ
  static constexpr double s_theta = 1.1;   ///< s_θ
  static constexpr double s_phi = 2.3;     ///< s_φ
  static constexpr double eta_phi = 1e-4;  ///< η_φ: Armijo constant
  static constexpr double alpha_min_frac =
      0.05;  ///< α_min is this fraction of W&B's estimate (Ipopt's alpha_min_frac)
  static constexpr double alpha_red_factor = 0.5;  ///< backtracking: α <- this·α (Ipopt's alpha_red_factor)
  static constexpr int max_soc = 4;                ///< p_max: second-order corrections per line search
  static constexpr double kappa_soc = 0.99;        ///< κ_soc: each correction must reduce θ by this factor
  static constexpr int filter_capacity = 64;       ///< filter entries kept (the oldest go first)
  static constexpr int filter_reset_trigger =
      5;  ///< iterations in a row whose last rejection was the filter's, then it is cleared (Ipopt's)
  static constexpr int max_filter_resets = 5;  ///< filter resets per solve at most (Ipopt's)
  static constexpr int watchdog_shortened_iterations =
      10;  ///< shortened steps in a row, then a watch (Ipopt's watchdog_shortened_iter_trigger)
  static constexpr int watchdog_trial_iterations =
      3;  ///< unchecked full steps per watch at most (Ipopt's watchdog_trial_iter_max)

  // --- Re-centring, crawling and restoration -------------------------------------------
  static constexpr int max_recentrings = 4;           ///< per solve, before restoration
  static constexpr double recentre_mu_factor = 10.0;  ///< re-centring raises μ at least this much ...
  static constexpr double recentre_mu_max = 0.1;      ///< ... or to the violation, at most this
  static constexpr double tiny_step = 0.05;  ///< an accepted primal step below this counts as crawling
  static constexpr int tiny_steps_before_restoration = 4;  ///< crawling steps in a row, then restoration
  static constexpr double kappa_resto = 0.9;  ///< κ_resto: restoration ends once θ <= this·θ at its start
                                              ///< (Ipopt's required_infeasibility_reduction)
  static constexpr int gauss_newton_max_steps = 100;       ///< Gauss–Newton restoration steps at most
  static constexpr double gauss_newton_alpha_min = 1e-10;  ///< shortest Gauss–Newton trial step
  static constexpr double gauss_newton_decrease =
      1e-4;                                         ///< a Gauss–Newton step must reduce θ by this fraction
  static constexpr double rho_resto = 1000.0;       ///< ρ: penalty of the elastic variables (Ipopt's)
  static constexpr double resto_bound_push = 1e-8;  ///< bound push of the elastic problem's start
  static constexpr double restored_slack_push = 1e-8;  ///< slacks after restoration, inside their bounds

  // --- Safeguards ----------------------------------------------------------------------
  static constexpr double acceptable_violation_min =
      1e-6;  ///< "acceptable" needs violation <= max(constraint_tolerance, this)
  static constexpr double diverging_iterates_tol =
      1e20;  ///< |x_i| beyond this: diverging (Ipopt's diverging_iterates_tol)
};

/// The short name the algorithm's parts use.
using P = AlgorithmParameters;

}  // namespace mintime::ipm
