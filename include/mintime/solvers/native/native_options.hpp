#pragma once
// mintime/solvers/native/native_options.hpp — the native interior-point solver's settings.
//
//   mintime::NativeOptions options;                        // defaults: what the benchmarks use
//   options.linear_solver = mintime::KktBackend::Cholmod;  // or EigenLdlt (default), Klu, Umfpack
//   options.max_wall_seconds = 0.8e-3;                     // a 1 kHz loop's budget
//   mintime::NativeSolver<Rocket> solver(options);
//
// Names and meanings follow IpoptOptions where the two solvers share a concept, so a
// problem tuned for one behaves alike on the other.

#include <limits>

#include "../../derivatives/derivative_mode.hpp"
#include "../../simulation/verification.hpp"
#include "linear/kkt_solver.hpp"

namespace mintime {

struct NativeOptions {
  double tolerance = 1e-8;             ///< overall scaled NLP error (as Ipopt's `tol`)
  double constraint_tolerance = 1e-8;  ///< max constraint violation, in the problem's units
  /// Stop with Status::AcceptableLevel after `acceptable_iterations` consecutive iterates
  /// whose error is below this (as Ipopt's acceptable_tol / acceptable_iter).
  double acceptable_tolerance = 1e-6;
  int acceptable_iterations = 15;
  int max_iterations = 3000;
  /// Wall-clock budget per solve; infinite by default. Before each iteration the solver
  /// stops (Status::TimeLimit) if the longest iteration so far would end past the budget,
  /// so a solve normally ends inside it (tens of microseconds per iteration here).
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  /// Exact or FiniteDifference; the method needs second derivatives, so LimitedMemory is
  /// refused with Status::InvalidProblem.
  Derivatives derivatives = Derivatives::Exact;
  KktBackend linear_solver = KktBackend::EigenLdlt;  ///< see linear/kkt_solver.hpp
  /// Divide the objective by its value at the starting point (see IpoptOptions).
  bool normalize_objective = true;

  double mu_init = 0.1;                 ///< barrier parameter from the paper's guess
  double bound_push = 1e-2;             ///< relative distance from the bounds of the paper's guess
  double trajectory_mu_init = 1e-3;     ///< from a trajectory without multipliers (resized plan)
  double trajectory_bound_push = 1e-4;
  bool warm_start_multipliers = true;   ///< use a warm start's multipliers when the layout matches
  double warm_start_mu_init = 1e-6;     ///< primal-dual warm start (the controller's steps)
  double warm_start_bound_push = 1e-6;

  /// Threads that integrate the intervals, the solving thread included (see
  /// support/parallel_for.hpp), clamped to the CPUs the process may use. 1: none started. The results
  /// are the same bit for bit; 2 on a 2-core machine makes the 4-node rocket's cold solve
  /// ~30% faster (benchmarks/native_solver), while grids of short Euler intervals stay on
  /// one thread (too little work per interval to hand over). Leave it at 1 where solvers
  /// already run side by side or the other cores are busy: the helper spins for 200 µs
  /// after each job (MultiStageSolver gives its side-by-side solves one thread each). For a
  /// hard real-time loop, give the helper a core of its own: a step waits for a preempted
  /// helper's interval.
  int threads = 1;

  int print_level = 0;  ///< on stderr: 1 one line per iteration, 2 also step sizes, 3 also the error components

  /// The independent re-simulation after every converged solve (as for Ipopt).
  VerificationOptions verification{};
};

}  // namespace mintime
