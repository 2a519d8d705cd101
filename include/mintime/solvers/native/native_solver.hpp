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
    case IpmOutcome::Infeasible: return "native: converged to a point of local infeasibility (target not reachable with these intervals and bounds?)";
    case IpmOutcome::EvaluationError: return "native: the plant produced NaN or Inf at the current iterate";
    case IpmOutcome::NumericalFailure: return "native: KKT system singular beyond regularisation, or iterates diverging";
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
    auto finish = [&]() {
      sol.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    if (!begin_solve(problem, options_, sol)) return finish();
    try {
      const bool reuse = nlp_ && nlp_->derivatives() == options_.derivatives && backend_ == options_.native.linear_solver &&
                         nlp_->same_structure(problem);
      if (reuse) {
        nlp_->update(problem);
      } else {
        nlp_ = std::make_unique<ShootingNlp<Plant>>(problem, options_.derivatives);
        backend_ = options_.native.linear_solver;
        if (!ipm_.setup(*nlp_, backend_)) {
          nlp_.reset();
          sol.status = Status::SolverError;
          sol.message = "native: the KKT backend rejected the pattern";
          return finish();
        }
        x0_.assign(static_cast<std::size_t>(nlp_->variables()), 0.0);
      }
      ShootingNlp<Plant>& nlp = *nlp_;
      nlp.set_parallel(parallel_for(pool_, options_.threads, /*spin_microseconds=*/200));
      const WarmStart kind = warm_start_kind(warm, problem, nlp, options_.warm_start_multipliers);
      IpmStart start;
      start.x = x0_.data();
      if (kind == WarmStart::None) {
        nlp.initial_guess(x0_.data());
        start.mu = options_.mu_init;
        start.bound_push = options_.bound_push;
      } else {
        nlp.from_trajectory(warm->s, warm->u, warm->dt, x0_.data());
        start.mu = options_.trajectory_mu_init;
        start.bound_push = options_.trajectory_bound_push;
        start.centred_bound_multipliers = true;
      }
      if (kind == WarmStart::PrimalDual) {
        start.lambda = warm->constraint_multipliers.data();
        start.z_lower = warm->lower_bound_multipliers.data();
        start.z_upper = warm->upper_bound_multipliers.data();
        start.mu = options_.warm_start_mu_init;
        start.bound_push = options_.warm_start_bound_push;
      }
      const double scale = objective_scale(nlp, x0_.data(), options_.normalize_objective);
      const IpmOutcome outcome = ipm_.solve(nlp, start, options_, scale, deadline_after(t0, options_.max_wall_seconds));
      sol.status = status_from_native(outcome);
      sol.message = describe_native(outcome);
      sol.iterations = ipm_.iterations();
      const int n = nlp.variables(), m = nlp.constraints();
      sol.primal.assign(ipm_.x().begin(), ipm_.x().end());
      sol.constraint_multipliers.resize(static_cast<std::size_t>(m));
      sol.lower_bound_multipliers.resize(static_cast<std::size_t>(n));
      sol.upper_bound_multipliers.resize(static_cast<std::size_t>(n));
      for (int r = 0; r < m; ++r) sol.constraint_multipliers[static_cast<std::size_t>(r)] = ipm_.lambda(r);
      for (int i = 0; i < n; ++i) {
        sol.lower_bound_multipliers[static_cast<std::size_t>(i)] = ipm_.z_lower(i);
        sol.upper_bound_multipliers[static_cast<std::size_t>(i)] = ipm_.z_upper(i);
      }
      finish_solution(nlp, ipm_.x().data(), problem, options_.verification, sol);
    } catch (const std::exception& e) {
      sol.status = Status::SolverError;
      sol.message = std::string("exception during solve: ") + e.what();
      nlp_.reset();
    }
    finish();
  }

 private:
  SolverOptions options_;
  std::unique_ptr<ShootingNlp<Plant>> nlp_;  // kept between solves of the same structure
  std::unique_ptr<ParallelFor> pool_;        // options_.threads > 1 only
  InteriorPoint<ShootingNlp<Plant>> ipm_;
  KktBackend backend_ = KktBackend::EigenLdlt;
  std::vector<double> x0_;
};

}  // namespace mintime
