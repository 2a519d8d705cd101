#pragma once
// mintime/solvers/native/native_solver.hpp — solves a Problem with the library's own interior-point method.
//
//   mintime::NativeSolver<Rocket> solver;                  // SolverOptions{}: Eigen LDLᵀ backend
//   mintime::Solution<Rocket> cold = solver.solve(problem);
//   mintime::Solution<Rocket> warm = solver.solve(problem, cold);  // primal-dual warm start
//
// The same contract as IpoptSolver (same Problem, Solution, Status, warm-start rules and
// verification; plans from one warm-start the other): the solve is SolveFrame's
// (solve_frame.hpp), and this backend's run is the interior-point method of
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
#include "../finish_solution.hpp"
#include "../solve_frame.hpp"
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
class NativeSolver : public SolveFrame<NativeSolver<Plant>, Plant> {
  using Frame = SolveFrame<NativeSolver<Plant>, Plant>;
  friend Frame;

 public:
  static constexpr SolverBackend kBackend = SolverBackend::Native;

  /// `options.backend` is ignored: this is the native backend. The kept NLP is dropped when
  /// the derivative mode or the KKT backend changes.
  explicit NativeSolver(SolverOptions options = {}) : Frame(std::move(options)) {}

  /// Native solvers share no state: any number may solve at once on separate threads.
  static bool concurrent_solves_safe() { return true; }

  // solve(problem), solve(problem, warm_start) and solve_into(): see SolveFrame.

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
    if (begin_solve(predicted, this->options_, prepared)) {
      try {
        RunStart<Plant> start;
        if (this->ensure_nlp(predicted, start.nlp_reused, prepared)) {
          this->choose_start(predicted, warm, start);
          IpmSettings settings = InteriorPoint<ShootingNlp<Plant>>::settings_of(this->options_);
          settings.max_iterations = std::max(0, iterations);
          const IpmOutcome outcome =
              ipm_.prepare(this->nlp(), ipm_start(start), settings, start.objective_scale,
                           deadline_after(t0, this->options_.max_wall_seconds));
          ready_ = ipm_.prepared() && this->nlp().start_sensitivity(start_sensitivity_);
          predicted_start_ = predicted.start;
          VerificationOptions verification = this->options_.verification;
          verification.enabled = verification.enabled && verify;
          write_outcome(outcome, prepared);
          finish_solution(this->nlp(), prepared.primal.data(), predicted, verification, prepared);
          if (outcome == IpmOutcome::MaxIterations)
            prepared.message = "native: real-time iteration prepared (iterations capped)";
        }
      } catch (const std::exception& e) {
        this->fail(std::string("exception during solve: ") + e.what(), prepared);
      }
    }
    prepared.solve_ms = milliseconds_since(t0);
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
    if (!ready_ || !this->has_nlp()) {
      sol.message = "native: feedback without a preparation";
      sol.solve_ms = milliseconds_since(t0);
      return 0.0;
    }
    ready_ = false;
    ShootingNlp<Plant>& nlp = this->nlp();
    const Problem<Plant>& problem = nlp.problem();
    sol.grid = problem.grid;
    sol.interior_checks = problem.interior_checks;
    sol.substeps = problem.substeps;
    const StateOf<Plant> start = measured.cwiseMax(problem.state_lower).cwiseMin(problem.state_upper);
    const StateOf<Plant> change = start - predicted_start_;
    for (int r = 0, rows = nlp.start_rows(); r < rows; ++r)
      constraint_shift_[static_cast<std::size_t>(r)] = start_sensitivity_.row(r).dot(change);
    sol.status = Status::MaxIterations;
    sol.message = "native: one real-time iteration";
    sol.iterations = 1;
    const double alpha = ipm_.feedback(constraint_shift_.data());
    copy_iterate(sol);
    nlp.to_trajectory(ipm_.x().data(), sol.s, sol.u, sol.dt);
    sol.s.front() = start;
    set_time_and_cost(problem, sol);
    sol.solve_ms = milliseconds_since(t0);
    return alpha;
  }

 private:
  // ---- the frame's backend interface (solve_frame.hpp) ---------------------------------------
  static constexpr int kPoolSpinMicroseconds = 200;

  /// The KKT analysis belongs to one linear solver: another one needs a new NLP and analysis.
  bool keeps_setup() const { return backend_ == this->options_.native.linear_solver; }

  /// A new NLP: the KKT pattern's symbolic analysis and the real-time iteration's buffers.
  bool bind(ShootingNlp<Plant>& nlp, Solution<Plant>& sol) {
    backend_ = this->options_.native.linear_solver;
    if (!ipm_.setup(nlp, backend_)) {
      sol.status = Status::SolverError;
      sol.message = "native: the KKT backend rejected the pattern";
      return false;
    }
    constraint_shift_.assign(static_cast<std::size_t>(nlp.constraints()), 0.0);
    start_sensitivity_.setZero(nlp.start_rows(), Plant::nx);
    return true;
  }

  void unbind(bool after_failure) {
    if (after_failure) ready_ = false;
  }

  /// The interior point from the frame's start, to convergence, a cap or the deadline.
  bool run(const Problem<Plant>&, const RunStart<Plant>& start,
           std::chrono::steady_clock::time_point deadline, Solution<Plant>& sol) {
    const IpmOutcome outcome =
        ipm_.solve(this->nlp(), ipm_start(start), this->options_, start.objective_scale, deadline);
    write_outcome(outcome, sol);
    return true;
  }

  /// The interior point's start: the frame's point, its barrier parameter and bound push,
  /// and the warm start's multipliers where the layout matches.
  IpmStart ipm_start(const RunStart<Plant>& from) const {
    const SolverOptions& options = this->options_;
    IpmStart start;
    start.x = from.x;
    if (from.kind == WarmStart::None) {
      start.mu = options.mu_init;
      start.bound_push = options.bound_push;
    } else {
      start.mu = options.trajectory_mu_init;
      start.bound_push = options.trajectory_bound_push;
      start.centred_bound_multipliers = true;
    }
    if (from.kind == WarmStart::PrimalDual && from.warm != nullptr) {
      const Solution<Plant>& warm = *from.warm;
      start.lambda = warm.constraint_multipliers.data();
      start.z_lower = warm.lower_bound_multipliers.data();
      start.z_upper = warm.upper_bound_multipliers.data();
      // An interrupted solve resumes at its own barrier parameter (at most the cold start's).
      // Restarted at the warm start's tiny μ, a far-from-optimal iterate (a cold solve's, or
      // one re-centred off its bounds) is asked for the last digits first and crawls: the
      // controller's continuations then never converge.
      const double mu_max = std::max(options.warm_start_mu_init, options.mu_init);
      start.mu = is_interrupted(warm.status)
                     ? std::clamp(warm.barrier_parameter, options.warm_start_mu_init, mu_max)
                     : options.warm_start_mu_init;
      start.bound_push = options.warm_start_bound_push;
    }
    return start;
  }

  /// The iterate, its multipliers (in the problem's objective units) and μ into sol.
  void copy_iterate(Solution<Plant>& sol) {
    const int n = this->nlp().variables(), m = this->nlp().constraints();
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

  /// Status, message, iterations and the final iterate into sol.
  void write_outcome(IpmOutcome outcome, Solution<Plant>& sol) {
    sol.status = status_from_native(outcome);
    sol.message = describe_native(outcome);
    sol.iterations = ipm_.iterations();
    copy_iterate(sol);
  }

  InteriorPoint<ShootingNlp<Plant>> ipm_;
  KktBackend backend_ = KktBackend::EigenLdlt;
  // Real-time iteration (prepare_into / feedback_into).
  bool ready_ = false;
  StateOf<Plant> predicted_start_ = StateOf<Plant>::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, Plant::nx> start_sensitivity_;  ///< ∂g/∂s_0, first interval's rows
  std::vector<double> constraint_shift_;  ///< its product with the prediction error
};

}  // namespace mintime
