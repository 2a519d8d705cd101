#pragma once
// mintime/solvers/ipopt/ipopt_options.hpp — the Ipopt adapter's settings.
//
//   mintime::IpoptOptions options;          // defaults below are what the benchmarks use
//   options.max_cpu_seconds = 0.004;        // a 200 Hz loop's budget
//   options.derivatives = mintime::Derivatives::FiniteDifference;
//   mintime::IpoptSolver<Rocket> solver(options);
//
// The adapter never reads ./ipopt.opt and prints nothing (banner included) unless
// print_level > 0. `extra_string/integer/numeric` pass any other Ipopt option through.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../../derivatives/derivative_mode.hpp"
#include "../../simulation/verification.hpp"

namespace mintime {

struct IpoptOptions {
  double tolerance = 1e-8;              ///< Ipopt `tol`: overall NLP error
  double constraint_tolerance = 1e-8;   ///< Ipopt `constr_viol_tol`, in the problem's units
  double acceptable_tolerance = 1e-6;   ///< Ipopt `acceptable_tol`
  int max_iterations = 3000;            ///< Ipopt `max_iter`
  double max_cpu_seconds = 1e6;         ///< Ipopt `max_cpu_time`, per solve
  /// Wall-clock budget per solve, checked after every Ipopt iteration, so a solve can
  /// overrun it by one iteration (a real-time loop cares about wall time, which includes
  /// preemption); infinite by default.
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  int print_level = 0;                  ///< Ipopt `print_level` (0: silent, 5: Ipopt's default)
  std::string linear_solver = "mumps";  ///< Ipopt `linear_solver` (mumps on Debian; ma57 if you have HSL)
  /// Ipopt `mu_strategy`. "monotone" (Fiacco-McCormick) needs one linear solve per iteration;
  /// "adaptive" runs extra solves for its quality function and was ~2x slower per solve here.
  std::string mu_strategy = "monotone";
  Derivatives derivatives = Derivatives::Exact;  ///< exact, finite-difference or lbfgs Hessian
  /// Threads that integrate the intervals in the callbacks, the solving thread included
  /// (as NativeOptions::threads; the same NLP code). The helper sleeps between callbacks
  /// (Ipopt's own work between them is long); measured here it does not make Ipopt faster.
  int threads = 1;
  /// Divide the objective by its value at the starting point (Ipopt `obj_scaling_factor`), so
  /// Ipopt sees T / T_start ~ 1 whatever the time scale of the plant. Without it the first
  /// Newton steps of a uniform grid (objective K·ΔT) collapse ΔT and Ipopt spends many
  /// iterations in restoration (rocket, 76 nodes: 39 -> 16 iterations).
  bool normalize_objective = true;

  /// Use the multipliers of a warm-start Solution (primal-dual warm start) when the layout
  /// matches; otherwise only its trajectories are used as the primal starting point.
  bool warm_start_multipliers = true;
  double warm_start_bound_push = 1e-6;       ///< Ipopt `warm_start_bound_push`
  double warm_start_bound_frac = 1e-6;       ///< Ipopt `warm_start_bound_frac`
  double warm_start_mult_bound_push = 1e-6;  ///< Ipopt `warm_start_mult_bound_push`
  double warm_start_slack_bound_push = 1e-6; ///< Ipopt `warm_start_slack_bound_push`
  double warm_start_slack_bound_frac = 1e-6; ///< Ipopt `warm_start_slack_bound_frac`
  double warm_start_mu_init = 1e-6;          ///< Ipopt `mu_init` for warm starts
  /// Ipopt `bound_push` and `bound_frac` when starting from trajectories without multipliers
  /// (a resized or shifted plan); 1e-2 (Ipopt's default) for the paper's initial guess.
  double trajectory_bound_push = 1e-4;
  double trajectory_mu_init = 1e-3;  ///< Ipopt `mu_init` when starting from trajectories

  /// The independent re-simulation after every converged solve; a plan that fails it is
  /// reported as Status::SolvedInaccurate. `verification.enabled = false` skips it.
  VerificationOptions verification{};

  std::vector<std::pair<std::string, std::string>> extra_string;
  std::vector<std::pair<std::string, int>> extra_integer;
  std::vector<std::pair<std::string, double>> extra_numeric;
};

}  // namespace mintime
