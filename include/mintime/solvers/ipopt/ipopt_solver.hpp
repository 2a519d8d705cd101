#pragma once
// mintime/solvers/ipopt/ipopt_solver.hpp — solves a Problem with Ipopt.
//
//   mintime::IpoptSolver<Rocket> solver;                 // default SolverOptions
//   mintime::Solution<Rocket> cold = solver.solve(problem);
//   mintime::Solution<Rocket> warm = solver.solve(problem, cold);  // primal-dual warm start
//   std::cout << mintime::to_string(warm.status) << " T=" << warm.T << "\n";
//
// solve() never throws for bad input or solver failure: the solve is SolveFrame's
// (solve_frame.hpp), which validates the problem; this backend's run maps Ipopt's return
// code to mintime::Status and fills Solution::message. A warm start is used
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
#include "../solve_frame.hpp"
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
class IpoptSolver : public SolveFrame<IpoptSolver<Plant>, Plant> {
  using Frame = SolveFrame<IpoptSolver<Plant>, Plant>;
  friend Frame;

 public:
  static constexpr SolverBackend kBackend = SolverBackend::Ipopt;

  /// `options.backend` is ignored: this is the Ipopt backend. The kept NLP is dropped when
  /// the derivative mode changes.
  explicit IpoptSolver(SolverOptions options = {}) : Frame(std::move(options)) {}

  /// Two Ipopt solves may overlap only while MUMPS's calls are serialised (MUMPS keeps
  /// process-wide state; see mumps_serialization.hpp).
  static bool concurrent_solves_safe() { return mumps_calls_serialized(); }

  // solve(problem), solve(problem, warm_start) and solve_into(): see SolveFrame. Once `sol`
  // has held a solution of this size, a successful solve of the same structure allocates
  // nothing in the library's code (Ipopt still allocates internally).

 private:
  // ---- the frame's backend interface (solve_frame.hpp) ---------------------------------------
  // Between callbacks Ipopt works for hundreds of microseconds, and MUMPS may start OpenMP
  // threads of its own: a spinning helper would only compete with them.
  static constexpr int kPoolSpinMicroseconds = 0;

  bool keeps_setup() const { return true; }

  /// A new NLP: the TNLP that shows it to Ipopt. A reused NLP keeps its TNLP, the sparsity
  /// patterns and Ipopt's algorithm objects (the closed-loop case: only values change).
  bool bind(ShootingNlp<Plant>& nlp, Solution<Plant>&) {
    tnlp_ = new IpoptTnlp<Plant>(nlp);
    return true;
  }

  void unbind(bool after_failure) {
    tnlp_ = nullptr;
    if (after_failure) optimized_once_ = false;
  }

  /// Ipopt from the frame's start: the point (and multipliers, primal-dual) into the TNLP,
  /// the options, the optimisation; the final point into `sol` if Ipopt reached one.
  bool run(const Problem<Plant>&, const RunStart<Plant>& from, std::chrono::steady_clock::time_point deadline,
           Solution<Plant>& sol) {
    IpoptStartPoint& start = tnlp_->start_point();
    start.x.assign(from.x, from.x + this->nlp().variables());
    if (from.kind == WarmStart::PrimalDual && from.warm != nullptr) {
      start.lambda = from.warm->constraint_multipliers;
      start.z_lower = from.warm->lower_bound_multipliers;
      start.z_upper = from.warm->upper_bound_multipliers;
    }
    if (IsNull(app_)) {
      const ForeignCodeScope ipopt;
      create_application();
    }
    if (!configure(from.kind == WarmStart::PrimalDual, from.kind == WarmStart::Primal, from.objective_scale,
                   sol))
      return false;
    optimize(from.nlp_reused, deadline, sol);
    const OwnCodeScope own;
    if (!tnlp_->finalized()) return false;
    const IpoptStartPoint& fin = tnlp_->final_point();
    sol.primal = fin.x;
    sol.constraint_multipliers = fin.lambda;
    sol.lower_bound_multipliers = fin.z_lower;
    sol.upper_bound_multipliers = fin.z_upper;
    return true;
  }

  /// Runs Ipopt (re-optimising a reused NLP) and maps its return code; the wall-clock budget
  /// ends it through the TNLP's intermediate callback.
  void optimize(bool reuse, std::chrono::steady_clock::time_point deadline, Solution<Plant>& sol) {
    const ForeignCodeScope ipopt;  // until the end of the solve; the callbacks are marked as ours
    tnlp_->begin(deadline);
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

  void create_application() {
    app_ = IpoptApplicationFactory();
    app_->RethrowNonIpoptException(false);
    auto& o = *app_->Options();
    o.SetStringValue("sb", "yes");  // no banner
    o.SetIntegerValue("print_level", this->options_.ipopt.print_level);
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
    ok &= o.SetNumericValue("tol", this->options_.tolerance);
    ok &= o.SetNumericValue("constr_viol_tol", this->options_.constraint_tolerance);
    ok &= o.SetNumericValue("acceptable_tol", this->options_.acceptable_tolerance);
    ok &= o.SetIntegerValue("acceptable_iter", this->options_.acceptable_iterations);
    ok &= o.SetIntegerValue("max_iter", this->options_.max_iterations);
    ok &= o.SetNumericValue("max_cpu_time", this->options_.ipopt.max_cpu_seconds);
    ok &= o.SetIntegerValue("print_level", this->options_.ipopt.print_level);
    ok &= o.SetStringValue("linear_solver", this->options_.ipopt.linear_solver);
    ok &= o.SetStringValue("mu_strategy", this->options_.ipopt.mu_strategy);
    ok &= o.SetStringValue("hessian_approximation", this->options_.derivatives == Derivatives::LimitedMemory
                                                        ? "limited-memory"
                                                        : "exact");
    ok &= o.SetNumericValue("obj_scaling_factor", objective_scale);
    ok &= o.SetStringValue("warm_start_init_point", primal_dual ? "yes" : "no");
    if (primal_dual) {
      ok &= o.SetNumericValue("warm_start_bound_push", this->options_.warm_start_bound_push);
      ok &= o.SetNumericValue("warm_start_bound_frac", this->options_.ipopt.warm_start_bound_frac);
      ok &= o.SetNumericValue("warm_start_mult_bound_push", this->options_.ipopt.warm_start_mult_bound_push);
      ok &=
          o.SetNumericValue("warm_start_slack_bound_push", this->options_.ipopt.warm_start_slack_bound_push);
      ok &=
          o.SetNumericValue("warm_start_slack_bound_frac", this->options_.ipopt.warm_start_slack_bound_frac);
      ok &= o.SetNumericValue("mu_init", this->options_.warm_start_mu_init);
    } else {
      // A trajectory guess is near a solution, and a large barrier would first push it away
      // from its active bounds.
      ok &= o.SetNumericValue("mu_init",
                              primal_only ? this->options_.trajectory_mu_init : this->options_.mu_init);
    }
    // A trajectory guess (a resized or shifted plan) is kept close: Ipopt's default push of
    // 1e-2 off the bounds would move zero-length intervals and saturated controls far enough
    // to land in another local minimum.
    ok &= o.SetNumericValue("bound_push",
                            primal_only ? this->options_.trajectory_bound_push : this->options_.bound_push);
    ok &= o.SetNumericValue("bound_frac",
                            primal_only ? this->options_.trajectory_bound_push : this->options_.bound_push);
    for (const auto& [k, v] : this->options_.ipopt.extra_string) ok &= o.SetStringValue(k, v);
    for (const auto& [k, v] : this->options_.ipopt.extra_integer) ok &= o.SetIntegerValue(k, v);
    for (const auto& [k, v] : this->options_.ipopt.extra_numeric) ok &= o.SetNumericValue(k, v);
    if (!ok) {
      sol.status = Status::SolverError;
      sol.message = "Ipopt: an option was rejected (see SolverOptions::ipopt)";
    }
    return ok;
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<IpoptTnlp<Plant>> tnlp_;
  bool initialized_ = false;
  bool optimized_once_ = false;
};

}  // namespace mintime
