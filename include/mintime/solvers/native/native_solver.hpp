#pragma once
// mintime/solvers/native/native_solver.hpp — solves a Problem with the library's own interior-point method.
//
//   mintime::NativeSolver<Rocket> solver;                  // SolverOptions{}: Eigen LDLᵀ backend
//   mintime::Solution<Rocket> cold = solver.solve(problem);
//   mintime::Solution<Rocket> warm = solver.solve(problem, cold);  // primal-dual warm start
//
// The same contract as IpoptSolver (same Problem, Solution, Status, warm-start rules and
// verification; plans from one warm-start the other), with the interior-point method of
// interior_point.hpp on the KKT backends of linear/. The NLP, the KKT pattern and its
// symbolic analysis are kept while the problem's structure stays the same, so a closed-loop
// step only assembles, factorises and solves; with solve_into() and the default LDLᵀ
// backends a warm solve performs no heap allocation at all.

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "../../solution.hpp"
#include "../../status.hpp"
#include "../solve_common.hpp"
#include "../solver_options.hpp"
#include "interior_point.hpp"

namespace mintime {

inline Status status_from_native(IpmOutcome outcome) {
  switch (outcome) {
    case IpmOutcome::Converged: return Status::Solved;
    case IpmOutcome::Acceptable: return Status::AcceptableLevel;
    case IpmOutcome::MaxIterations: return Status::MaxIterations;
    case IpmOutcome::TimeLimit: return Status::TimeLimit;
    case IpmOutcome::Infeasible: return Status::Infeasible;
    case IpmOutcome::EvaluationError: return Status::EvaluationError;
    case IpmOutcome::NumericalFailure: return Status::NumericalFailure;
  }
  return Status::SolverError;
}

inline const char* describe_native(IpmOutcome outcome) {
  switch (outcome) {
    case IpmOutcome::Converged: return "native: optimal solution found";
    case IpmOutcome::Acceptable: return "native: solved to acceptable level";
    case IpmOutcome::MaxIterations: return "native: maximum number of iterations exceeded";
    case IpmOutcome::TimeLimit: return "wall-clock budget max_wall_seconds exhausted";
    case IpmOutcome::Infeasible:
      return "native: converged to a point of local infeasibility (target not reachable with these intervals "
             "and bounds?)";
    case IpmOutcome::EvaluationError: return "native: the plant produced NaN or Inf at the current iterate";
    case IpmOutcome::NumericalFailure:
      return "native: KKT system singular beyond regularisation, or iterates diverging";
  }
  return "native: internal error";
}

template <class Plant>
class NativeSolver : public SolveByValue<NativeSolver<Plant>, Plant> {
 public:
  /// `options.backend` is ignored: this is the native backend.
  explicit NativeSolver(SolverOptions options = {}) { set_options(std::move(options)); }

  const SolverOptions& options() const { return options_; }
  /// Takes effect at the next solve; the cached NLP is kept unless the derivative mode or
  /// the KKT backend changes.
  void set_options(SolverOptions options) {
    options_ = std::move(options);
    options_.backend = SolverBackend::Native;
  }
  /// Native solvers share no state: any number may solve at once on separate threads.
  static bool concurrent_solves_safe() { return true; }
  /// The per-solve wall-clock budget and iteration cap (the controller's steps change them).
  void set_budget(double max_wall_seconds, int max_iterations) {
    options_.max_wall_seconds = max_wall_seconds;
    options_.max_iterations = max_iterations;
  }

  // solve(problem) and solve(problem, warm_start): see SolveByValue.

  /// The same solve into `sol`, reusing its buffers (see IpoptSolver::solve_into). `warm`
  /// may be null and must not be `&sol`.
  void solve_into(const Problem<Plant>& problem, const Solution<Plant>* warm, Solution<Plant>& sol) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!begin_solve(problem, options_, sol)) return finish(t0, sol);
    try {
      if (!ensure_nlp(problem, sol)) return finish(t0, sol);
      const IpmStart start = make_start(problem, warm);
      const double scale = objective_scale(*nlp_, x0_.data(), options_.normalize_objective);
      const IpmOutcome outcome =
          ipm_.solve(*nlp_, start, options_, scale, deadline_after(t0, options_.max_wall_seconds));
      write_solution(problem, outcome, options_.verification, sol);
    } catch (const std::exception& e) {
      fail_with(e, sol);
    }
    finish(t0, sol);
  }

  // ---- real-time iteration -----------------------------------------------------------------
  //
  //   solver.prepare_into(predicted, plan, /*iterations=*/0, prepared);  // before the sample
  //   solver.feedback_into(measured, next_plan);                         // at the sample: u = next_plan.u[0]
  //
  // The preparation poses `predicted` (its start: where the plant is expected to be at the
  // next sample), runs up to `iterations` warm iterations from `warm` (0: none, acados' RTI;
  // more: closer to the optimum at the predicted start), then linearises and factorises the
  // Newton system there and computes how the first interval's rows move with the start.
  // The feedback moves the constraint values to the measured start (to first order: ∂g/∂s_0
  // times the prediction error), back-substitutes, and takes the step cut to the fraction to
  // the boundary, without a line search: no integration, one triangular solve. Its plan is
  // not verified (there is no time); the next preparation evaluates it, and `prepared`
  // reports that point's status, violation and verification.

  /// The preparation; `prepared` is the point linearised at (status: the capped solve's, or
  /// MaxIterations for 0 iterations; verification as after any solve). Returns true if a
  /// feedback can follow.
  /// `verify` false skips the re-simulation of `prepared` (the dominant cost of a preparation
  /// without iterations on short grids).
  bool prepare_into(const Problem<Plant>& predicted, const Solution<Plant>* warm, int iterations,
                    Solution<Plant>& prepared, bool verify = true) {
    const auto t0 = std::chrono::steady_clock::now();
    ready_ = false;
    if (!begin_solve(predicted, options_, prepared)) {
      finish(t0, prepared);
      return false;
    }
    try {
      if (!ensure_nlp(predicted, prepared)) {
        finish(t0, prepared);
        return false;
      }
      const IpmStart start = make_start(predicted, warm);
      const double scale = objective_scale(*nlp_, x0_.data(), options_.normalize_objective);
      IpmSettings settings = InteriorPoint<ShootingNlp<Plant>>::settings_of(options_);
      settings.max_iterations = std::max(0, iterations);
      const IpmOutcome outcome =
          ipm_.prepare(*nlp_, start, settings, scale, deadline_after(t0, options_.max_wall_seconds));
      ready_ = ipm_.prepared() && nlp_->start_sensitivity(start_sensitivity_);
      predicted_start_ = predicted.start;
      VerificationOptions verification = options_.verification;
      verification.enabled = verification.enabled && verify;
      write_solution(predicted, outcome, verification, prepared);
      if (outcome == IpmOutcome::MaxIterations)
        prepared.message = "native: real-time iteration prepared (iterations capped)";
    } catch (const std::exception& e) {
      fail_with(e, prepared);
      ready_ = false;
    }
    finish(t0, prepared);
    return ready_;
  }

  /// True while a preparation waits for its feedback.
  bool prepared() const { return ready_; }

  /// The interior point of the last solve or preparation, for diagnostics (its iterations,
  /// second-order corrections, watchdog steps, μ).
  const InteriorPoint<ShootingNlp<Plant>>& interior_point() const { return ipm_; }

  /// The feedback for the start `measured` (clipped to the state bounds): the plan after one
  /// Newton step, status MaxIterations ("one real-time iteration"), max_violation NaN (not
  /// evaluated), no verification. Returns the step length α in (0, 1], below 1 where the
  /// fraction to the boundary cut it (an active set changing); 0 without a preparation
  /// (status SolverError).
  double feedback_into(const StateOf<Plant>& measured, Solution<Plant>& sol) {
    const auto t0 = std::chrono::steady_clock::now();
    clear_keeping_capacity(sol);
    if (!ready_ || !nlp_) {
      sol.message = "native: feedback without a preparation";
      finish(t0, sol);
      return 0.0;
    }
    ready_ = false;
    const Problem<Plant>& problem = nlp_->problem();
    sol.grid = problem.grid;
    const StateOf<Plant> start = measured.cwiseMax(problem.state_lower).cwiseMin(problem.state_upper);
    const StateOf<Plant> change = start - predicted_start_;
    for (int r = 0, rows = nlp_->start_rows(); r < rows; ++r)
      constraint_shift_[static_cast<std::size_t>(r)] = start_sensitivity_.row(r).dot(change);
    sol.status = Status::MaxIterations;
    sol.message = "native: one real-time iteration";
    sol.iterations = 1;
    const double alpha = ipm_.feedback(constraint_shift_.data());
    copy_iterate(sol);
    nlp_->to_trajectory(ipm_.x().data(), sol.s, sol.u, sol.dt);
    sol.s.front() = start;
    set_time_and_cost(problem, sol);
    finish(t0, sol);
    return alpha;
  }

 private:
  static void finish(std::chrono::steady_clock::time_point t0, Solution<Plant>& sol) {
    sol.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  void fail_with(const std::exception& e, Solution<Plant>& sol) {
    sol.status = Status::SolverError;
    sol.message = std::string("exception during solve: ") + e.what();
    nlp_.reset();
  }

  /// The NLP for `problem`: the kept one updated in place when the structure allows, else
  /// built anew with the KKT analysis. False (status set) if the backend refuses the pattern.
  bool ensure_nlp(const Problem<Plant>& problem, Solution<Plant>& sol) {
    const bool reuse = nlp_ && nlp_->derivatives() == options_.derivatives &&
                       backend_ == options_.native.linear_solver && nlp_->same_structure(problem);
    if (reuse) {
      nlp_->update(problem);
    } else {
      nlp_ = std::make_unique<ShootingNlp<Plant>>(problem, options_.derivatives);
      backend_ = options_.native.linear_solver;
      if (!ipm_.setup(*nlp_, backend_)) {
        nlp_.reset();
        sol.status = Status::SolverError;
        sol.message = "native: the KKT backend rejected the pattern";
        return false;
      }
      x0_.assign(static_cast<std::size_t>(nlp_->variables()), 0.0);
      constraint_shift_.assign(static_cast<std::size_t>(nlp_->constraints()), 0.0);
      start_sensitivity_.setZero(nlp_->start_rows(), Plant::nx);
    }
    nlp_->set_parallel(parallel_for(pool_, options_.threads, /*spin_microseconds=*/200));
    return true;
  }

  /// The starting point in x0_: the paper's guess, the warm start's trajectory, and its
  /// multipliers where the layout matches.
  IpmStart make_start(const Problem<Plant>& problem, const Solution<Plant>* warm) {
    ShootingNlp<Plant>& nlp = *nlp_;
    const WarmStart kind = warm == nullptr
                               ? WarmStart::None
                               : warm_start_kind(warm, problem, nlp, options_.warm_start_multipliers);
    IpmStart start;
    start.x = x0_.data();
    if (kind == WarmStart::None || warm == nullptr) {  // the second test for GCC 12's -Warray-bounds
      nlp.initial_guess(x0_.data());
      start.mu = options_.mu_init;
      start.bound_push = options_.bound_push;
    } else {
      nlp.from_trajectory(warm->s, warm->u, warm->dt, x0_.data());
      start.mu = options_.trajectory_mu_init;
      start.bound_push = options_.trajectory_bound_push;
      start.centred_bound_multipliers = true;
    }
    if (kind == WarmStart::PrimalDual && warm != nullptr) {
      start.lambda = warm->constraint_multipliers.data();
      start.z_lower = warm->lower_bound_multipliers.data();
      start.z_upper = warm->upper_bound_multipliers.data();
      // An interrupted solve resumes at its own barrier parameter (at most the cold start's).
      // Restarted at the warm start's tiny μ, a far-from-optimal iterate (a cold solve's, or
      // one re-centred off its bounds) is asked for the last digits first and crawls: the
      // controller's continuations then never converge.
      const double mu_max = std::max(options_.warm_start_mu_init, options_.mu_init);
      start.mu = is_interrupted(warm->status)
                     ? std::clamp(warm->barrier_parameter, options_.warm_start_mu_init, mu_max)
                     : options_.warm_start_mu_init;
      start.bound_push = options_.warm_start_bound_push;
    }
    return start;
  }

  /// The iterate, its multipliers (in the problem's objective units) and μ into sol.
  void copy_iterate(Solution<Plant>& sol) const {
    const int n = nlp_->variables(), m = nlp_->constraints();
    sol.barrier_parameter = ipm_.mu();
    sol.primal.assign(ipm_.x().begin(), ipm_.x().end());
    sol.constraint_multipliers.resize(static_cast<std::size_t>(m));
    sol.lower_bound_multipliers.resize(static_cast<std::size_t>(n));
    sol.upper_bound_multipliers.resize(static_cast<std::size_t>(n));
    for (int r = 0; r < m; ++r) sol.constraint_multipliers[static_cast<std::size_t>(r)] = ipm_.lambda(r);
    for (int i = 0; i < n; ++i) {
      sol.lower_bound_multipliers[static_cast<std::size_t>(i)] = ipm_.z_lower(i);
      sol.upper_bound_multipliers[static_cast<std::size_t>(i)] = ipm_.z_upper(i);
    }
  }

  void write_solution(const Problem<Plant>& problem, IpmOutcome outcome,
                      const VerificationOptions& verification, Solution<Plant>& sol) {
    sol.status = status_from_native(outcome);
    sol.message = describe_native(outcome);
    sol.iterations = ipm_.iterations();
    copy_iterate(sol);
    finish_solution(*nlp_, ipm_.x().data(), problem, verification, sol);
  }

  SolverOptions options_;
  std::unique_ptr<ShootingNlp<Plant>> nlp_;  // kept between solves of the same structure
  std::unique_ptr<ParallelFor> pool_;        // options_.threads > 1 only
  InteriorPoint<ShootingNlp<Plant>> ipm_;
  KktBackend backend_ = KktBackend::EigenLdlt;
  std::vector<double> x0_;
  // Real-time iteration (prepare_into / feedback_into).
  bool ready_ = false;
  StateOf<Plant> predicted_start_ = StateOf<Plant>::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, Plant::nx> start_sensitivity_;  ///< ∂g/∂s_0, first interval's rows
  std::vector<double> constraint_shift_;  ///< its product with the prediction error
};

}  // namespace mintime
