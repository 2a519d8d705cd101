#pragma once
// mintime/solvers/ipopt/ipopt_solver.hpp — solves a Problem with Ipopt.
//
//   mintime::IpoptSolver<Rocket> solver;                 // default SolverOptions
//   mintime::Solution<Rocket> cold = solver.solve(problem);
//   mintime::Solution<Rocket> warm = solver.solve(problem, cold);  // primal-dual warm start
//   std::cout << mintime::to_string(warm.status) << " T=" << warm.T << "\n";
//
// solve() never throws for bad input or solver failure: it validates the problem, maps
// Ipopt's return code to mintime::Status and fills Solution::message. A warm start is used
// primal-dual when its layout matches the problem (same grid, intervals and checks), as a
// primal guess when only its number of intervals matches, and ignored otherwise (the paper's
// guess is used instead).
//
// One IpoptSolver owns one IpoptApplication and keeps the NLP of its last solve: repeated
// solves of problems with the same structure (grid, intervals, checks, free target
// components, bounded states) reuse the sparsity patterns and Ipopt's algorithm objects.
// Use one solver object per thread.

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <string>

#include "../../solution.hpp"
#include "../../status.hpp"
#include "../../support/foreign_code.hpp"
#include "../solve_common.hpp"
#include "../solver_options.hpp"
#include "ipopt_tnlp.hpp"
#include "mumps_serialization.hpp"

namespace mintime {

/// Maps an Ipopt return code to the library's status; documented in status.hpp.
inline Status status_from_ipopt(Ipopt::ApplicationReturnStatus code) {
  switch (code) {
    case Ipopt::Solve_Succeeded: return Status::Solved;
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found: return Status::AcceptableLevel;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return Status::Infeasible;
    case Ipopt::Maximum_Iterations_Exceeded: return Status::MaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return Status::TimeLimit;
    case Ipopt::Invalid_Number_Detected: return Status::EvaluationError;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation: return Status::NumericalFailure;
    case Ipopt::Invalid_Problem_Definition: return Status::InvalidProblem;
    default: return Status::SolverError;
  }
}

inline const char* describe_ipopt(Ipopt::ApplicationReturnStatus code) {
  switch (code) {
    case Ipopt::Solve_Succeeded: return "Ipopt: optimal solution found";
    case Ipopt::Solved_To_Acceptable_Level: return "Ipopt: solved to acceptable level";
    case Ipopt::Feasible_Point_Found: return "Ipopt: feasible point found";
    case Ipopt::Infeasible_Problem_Detected:
      return "Ipopt: converged to a point of local infeasibility (target not reachable with these intervals "
             "and bounds?)";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Ipopt: not enough degrees of freedom (too few intervals for the fixed target components)";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Ipopt: search direction becomes too small";
    case Ipopt::Diverging_Iterates: return "Ipopt: iterates diverging";
    case Ipopt::User_Requested_Stop: return "Ipopt: stopped by user callback";
    case Ipopt::Maximum_Iterations_Exceeded: return "Ipopt: maximum number of iterations exceeded";
    case Ipopt::Restoration_Failed: return "Ipopt: restoration phase failed";
    case Ipopt::Error_In_Step_Computation: return "Ipopt: error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Ipopt: maximum CPU time exceeded";
    case Ipopt::Invalid_Option: return "Ipopt: invalid option";
    case Ipopt::Invalid_Number_Detected: return "Ipopt: the plant produced NaN or Inf at the current iterate";
    case Ipopt::Invalid_Problem_Definition: return "Ipopt: invalid problem definition";
    case Ipopt::Insufficient_Memory: return "Ipopt: insufficient memory";
    default: return "Ipopt: internal error or exception";
  }
}

template <class Plant>
class IpoptSolver : public SolveByValue<IpoptSolver<Plant>, Plant> {
 public:
  /// `options.backend` is ignored: this is the Ipopt backend.
  explicit IpoptSolver(SolverOptions options = {}) { set_options(std::move(options)); }

  const SolverOptions& options() const { return options_; }
  /// Takes effect at the next solve; the cached NLP is kept unless the derivative mode changes.
  void set_options(SolverOptions options) {
    options_ = std::move(options);
    options_.backend = SolverBackend::Ipopt;
  }
  /// Two Ipopt solves may overlap only while MUMPS's calls are serialised (MUMPS keeps
  /// process-wide state; see mumps_serialization.hpp).
  static bool concurrent_solves_safe() { return mumps_calls_serialized(); }
  /// The per-solve wall-clock budget and iteration cap (the controller's steps change them).
  void set_budget(double max_wall_seconds, int max_iterations) {
    options_.max_wall_seconds = max_wall_seconds;
    options_.max_iterations = max_iterations;
  }

  // solve(problem) and solve(problem, warm_start): see SolveByValue.

  /// The same solve, writing into `sol` and reusing its buffers: once `sol` has held a
  /// solution of this size, a successful solve of the same structure allocates nothing in
  /// the library's code (Ipopt still allocates internally). `warm` may be null and must not
  /// be `&sol`.
  void solve_into(const Problem<Plant>& problem, const Solution<Plant>* warm, Solution<Plant>& sol) {
    const auto t0 = std::chrono::steady_clock::now();
    auto finish = [&]() {
      sol.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    if (!begin_solve(problem, options_, sol)) return finish();
    try {
      const bool reuse = prepare_nlp(problem);
      const WarmStart kind = set_start_point(problem, warm);
      if (IsNull(app_)) {
        const ForeignCodeScope ipopt;
        create_application();
      }
      const double scale =
          objective_scale(*nlp_, tnlp_->start_point().x.data(), options_.normalize_objective);
      if (!configure(kind == WarmStart::PrimalDual, kind == WarmStart::Primal, scale, sol)) return finish();
      optimize(reuse, t0, sol);
      const OwnCodeScope own;
      if (tnlp_->finalized()) {
        const IpoptStartPoint& fin = tnlp_->final_point();
        sol.primal = fin.x;
        sol.constraint_multipliers = fin.lambda;
        sol.lower_bound_multipliers = fin.z_lower;
        sol.upper_bound_multipliers = fin.z_upper;
        finish_solution(*nlp_, fin.x.data(), problem, options_.verification, sol);
      }
    } catch (const std::exception& e) {
      sol.status = Status::SolverError;
      sol.message = std::string("exception during solve: ") + e.what();
      drop_cache();
    } catch (...) {
      sol.status = Status::SolverError;
      sol.message = "unknown exception during solve";
      drop_cache();
    }
    finish();
  }

 private:
  /// Reuses the NLP, its patterns and Ipopt's algorithm objects while the structure stays the
  /// same (the closed-loop case: only values change, and Ipopt re-optimises). True if reused.
  bool prepare_nlp(const Problem<Plant>& problem) {
    const bool reuse = nlp_ && nlp_->derivatives() == options_.derivatives && nlp_->same_structure(problem);
    if (reuse) {
      nlp_->update(problem);
    } else {
      tnlp_ = nullptr;
      nlp_ = std::make_unique<ShootingNlp<Plant>>(problem, options_.derivatives);
      tnlp_ = new IpoptTnlp<Plant>(*nlp_);
    }
    // Between callbacks Ipopt works for hundreds of microseconds, and MUMPS may start OpenMP
    // threads of its own: a spinning helper would only compete with them.
    nlp_->set_parallel(parallel_for(pool_, options_.threads, /*spin_microseconds=*/0));
    return reuse;
  }

  /// Ipopt's starting point: the warm start's trajectories (and multipliers, primal-dual) or
  /// the paper's guess.
  WarmStart set_start_point(const Problem<Plant>& problem, const Solution<Plant>* warm) {
    ShootingNlp<Plant>& nlp = *nlp_;
    IpoptStartPoint& start = tnlp_->start_point();
    start.x.resize(static_cast<std::size_t>(nlp.variables()));
    const WarmStart kind = warm_start_kind(warm, problem, nlp, options_.warm_start_multipliers);
    if (kind != WarmStart::None && warm != nullptr) {  // the second test for GCC 14's -Warray-bounds
      // The primal point comes from the trajectories, so a shifted plan (the controller's
      // warm start) keeps the multipliers of the previous solve but starts from its new nodes.
      nlp.from_trajectory(warm->s, warm->u, warm->dt, start.x.data());
    } else {
      nlp.initial_guess(start.x.data());
    }
    if (kind == WarmStart::PrimalDual && warm != nullptr) {
      start.lambda = warm->constraint_multipliers;
      start.z_lower = warm->lower_bound_multipliers;
      start.z_upper = warm->upper_bound_multipliers;
    }
    return kind;
  }

  /// Runs Ipopt (re-optimising a reused NLP) and maps its return code; the wall-clock budget
  /// ends it through the TNLP's intermediate callback.
  void optimize(bool reuse, std::chrono::steady_clock::time_point t0, Solution<Plant>& sol) {
    const ForeignCodeScope ipopt;  // until the end of the solve; the callbacks are marked as ours
    tnlp_->begin(deadline_after(t0, options_.max_wall_seconds));
    const Ipopt::SmartPtr<Ipopt::TNLP> as_tnlp(GetRawPtr(tnlp_));
    const Ipopt::ApplicationReturnStatus code =
        (reuse && optimized_once_) ? app_->ReOptimizeTNLP(as_tnlp) : app_->OptimizeTNLP(as_tnlp);
    optimized_once_ = true;
    if (code == Ipopt::User_Requested_Stop && tnlp_->deadline_hit()) {
      sol.status = Status::TimeLimit;
      sol.message = "wall-clock budget max_wall_seconds exhausted";
    } else {
      sol.status = status_from_ipopt(code);
      sol.message = describe_ipopt(code);
    }
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
    if (IsValid(stats)) sol.iterations = stats->IterationCount();
  }

  void drop_cache() {
    tnlp_ = nullptr;
    nlp_.reset();
    optimized_once_ = false;
  }

  void create_application() {
    app_ = IpoptApplicationFactory();
    app_->RethrowNonIpoptException(false);
    auto& o = *app_->Options();
    o.SetStringValue("sb", "yes");  // no banner
    o.SetIntegerValue("print_level", options_.ipopt.print_level);
    // Initialize(std::string) with an empty name reads no ipopt.opt from the working directory.
    initialized_ = app_->Initialize(std::string()) == Ipopt::Solve_Succeeded;
  }

  bool configure(bool primal_dual, bool primal_only, double objective_scale, Solution<Plant>& sol) {
    // Ipopt's option API takes std::string keys: building them is part of calling Ipopt.
    const ForeignCodeScope ipopt;
    if (!initialized_) {
      sol.status = Status::SolverError;
      sol.message = "Ipopt: initialisation failed";
      return false;
    }
    auto& o = *app_->Options();
    bool ok = true;
    ok &= o.SetNumericValue("tol", options_.tolerance);
    ok &= o.SetNumericValue("constr_viol_tol", options_.constraint_tolerance);
    ok &= o.SetNumericValue("acceptable_tol", options_.acceptable_tolerance);
    ok &= o.SetIntegerValue("acceptable_iter", options_.acceptable_iterations);
    ok &= o.SetIntegerValue("max_iter", options_.max_iterations);
    ok &= o.SetNumericValue("max_cpu_time", options_.ipopt.max_cpu_seconds);
    ok &= o.SetIntegerValue("print_level", options_.ipopt.print_level);
    ok &= o.SetStringValue("linear_solver", options_.ipopt.linear_solver);
    ok &= o.SetStringValue("mu_strategy", options_.ipopt.mu_strategy);
    ok &= o.SetStringValue("hessian_approximation",
                           options_.derivatives == Derivatives::LimitedMemory ? "limited-memory" : "exact");
    ok &= o.SetNumericValue("obj_scaling_factor", objective_scale);
    ok &= o.SetStringValue("warm_start_init_point", primal_dual ? "yes" : "no");
    if (primal_dual) {
      ok &= o.SetNumericValue("warm_start_bound_push", options_.warm_start_bound_push);
      ok &= o.SetNumericValue("warm_start_bound_frac", options_.ipopt.warm_start_bound_frac);
      ok &= o.SetNumericValue("warm_start_mult_bound_push", options_.ipopt.warm_start_mult_bound_push);
      ok &= o.SetNumericValue("warm_start_slack_bound_push", options_.ipopt.warm_start_slack_bound_push);
      ok &= o.SetNumericValue("warm_start_slack_bound_frac", options_.ipopt.warm_start_slack_bound_frac);
      ok &= o.SetNumericValue("mu_init", options_.warm_start_mu_init);
    } else {
      // A trajectory guess is near a solution, and a large barrier would first push it away
      // from its active bounds.
      ok &= o.SetNumericValue("mu_init", primal_only ? options_.trajectory_mu_init : options_.mu_init);
    }
    // A trajectory guess (a resized or shifted plan) is kept close: Ipopt's default push of
    // 1e-2 off the bounds would move zero-length intervals and saturated controls far enough
    // to land in another local minimum.
    ok &= o.SetNumericValue("bound_push", primal_only ? options_.trajectory_bound_push : options_.bound_push);
    ok &= o.SetNumericValue("bound_frac", primal_only ? options_.trajectory_bound_push : options_.bound_push);
    for (const auto& [k, v] : options_.ipopt.extra_string) ok &= o.SetStringValue(k, v);
    for (const auto& [k, v] : options_.ipopt.extra_integer) ok &= o.SetIntegerValue(k, v);
    for (const auto& [k, v] : options_.ipopt.extra_numeric) ok &= o.SetNumericValue(k, v);
    if (!ok) {
      sol.status = Status::SolverError;
      sol.message = "Ipopt: an option was rejected (see SolverOptions::ipopt)";
    }
    return ok;
  }

  SolverOptions options_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  std::unique_ptr<ShootingNlp<Plant>> nlp_;  // kept between solves of the same structure
  std::unique_ptr<ParallelFor> pool_;        // options_.threads > 1 only
  Ipopt::SmartPtr<IpoptTnlp<Plant>> tnlp_;
  bool initialized_ = false;
  bool optimized_once_ = false;
};

}  // namespace mintime
