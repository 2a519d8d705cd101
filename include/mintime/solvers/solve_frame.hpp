#pragma once
// mintime/solvers/solve_frame.hpp — one solve, the same for every backend: validate, build or
// update the NLP, choose the start, run the backend, finish the Solution, verify it.
//
//   template <class Plant>
//   class MySolver : public mintime::SolveFrame<MySolver<Plant>, Plant> {   // a new backend
//    public:
//     static constexpr mintime::SolverBackend kBackend = mintime::SolverBackend::Native;
//     static constexpr int kPoolSpinMicroseconds = 0;
//     bool keeps_setup() const { return true; }            // may the kept NLP be reused?
//     bool bind(mintime::ShootingNlp<Plant>& nlp, mintime::Solution<Plant>&) { return true; }
//     void unbind(bool after_failure) {}                   // the NLP is about to go
//     bool run(const mintime::Problem<Plant>&, const mintime::RunStart<Plant>& start,
//              std::chrono::steady_clock::time_point deadline, mintime::Solution<Plant>& sol);
//   };
//   MySolver<Rocket> solver;
//   auto plan = solver.solve(problem);                     // the frame's solve() by value
//
// The frame is Ceres' Solver::Solve in shape (preprocess, minimise, summarise):
//   1. begin_solve: empty the Solution (keeping its buffers), validate options and problem;
//   2. the NLP: kept and updated in place while the problem's structure stays the same (a
//      closed-loop step), else built anew and handed to the backend to bind (its KKT analysis,
//      Ipopt's TNLP);
//   3. the start: a warm start's trajectories and multipliers where its layout fits
//      (warm_start.hpp), else the paper's guess; the objective scale at that point;
//   4. the backend's run, the only part a backend writes: its iterations until convergence,
//      a cap or the deadline, leaving status, message, iterations, the final point and its
//      multipliers in the Solution;
//   5. finish_solution: trajectories, T, the largest violation, and the independent
//      re-simulation that turns a success that fails it into Status::SolvedInaccurate.
// An exception anywhere becomes Status::SolverError and drops the kept NLP. The cold-start
// cascade (several starts of this frame) is Solver's (solver.hpp).

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../grids/shooting_nlp.hpp"
#include "../solution.hpp"
#include "../support/deadline.hpp"
#include "../support/parallel_for.hpp"
#include "finish_solution.hpp"
#include "solver_options.hpp"
#include "warm_start.hpp"

namespace mintime {

/// solve(problem) and solve(problem, warm_start) by value, for a solver with solve_into().
template <class Derived, class Plant>
struct SolveByValue {
  Solution<Plant> solve(const Problem<Plant>& problem) {
    Solution<Plant> sol;
    static_cast<Derived&>(*this).solve_into(problem, nullptr, sol);
    return sol;
  }
  Solution<Plant> solve(const Problem<Plant>& problem, const Solution<Plant>& warm_start) {
    Solution<Plant> sol;
    static_cast<Derived&>(*this).solve_into(problem, &warm_start, sol);
    return sol;
  }
};

/// Step 1 of every solve: empties `sol` (keeping its buffers), sets its grid and validates
/// the options and the problem. False, with `sol` reporting Status::InvalidOptions or
/// Status::InvalidProblem, if either is invalid.
template <class Plant>
bool begin_solve(const Problem<Plant>& problem, const SolverOptions& options, Solution<Plant>& sol) {
  clear_keeping_capacity(sol);
  sol.grid = problem.grid;
  sol.interior_checks = problem.interior_checks;
  sol.substeps = problem.substeps;
  if (std::string error = validate(options); !error.empty()) {
    sol.status = Status::InvalidOptions;
    sol.message = "invalid options: " + error;
    return false;
  }
  if (std::string error = validate(problem); !error.empty()) {
    sol.status = Status::InvalidProblem;
    sol.message = "invalid problem: " + error;
    return false;
  }
  return true;
}

/// The factor that makes the objective 1 at the starting point `x` (SolverOptions::
/// normalize_objective), or 1 when normalisation is off or the start's objective is not positive.
template <class Plant>
double objective_scale(ShootingNlp<Plant>& nlp, const double* x, bool normalize) {
  if (!normalize) return 1.0;
  nlp.set_point(x);
  const double f0 = nlp.objective();
  return std::isfinite(f0) && f0 > 0.0 ? 1.0 / f0 : 1.0;
}

/// What the frame hands a backend's run (step 4).
template <class Plant>
struct RunStart {
  WarmStart kind = WarmStart::None;       ///< how `warm` is used
  const double* x = nullptr;              ///< the primal starting point, nlp.variables() values
  const Solution<Plant>* warm = nullptr;  ///< its multipliers, for WarmStart::PrimalDual
  double objective_scale = 1.0;
  bool nlp_reused = false;  ///< the NLP was kept from the previous solve (same structure)
};

template <class Derived, class Plant>
class SolveFrame : public SolveByValue<Derived, Plant> {
 public:
  explicit SolveFrame(SolverOptions options) { set_options(std::move(options)); }

  const SolverOptions& options() const { return options_; }
  /// Takes effect at the next solve; the kept NLP is dropped only if the derivative mode (or a
  /// setting the backend's analysis depends on) changes. `options.backend` is the backend's.
  void set_options(SolverOptions options) {
    options_ = std::move(options);
    options_.backend = Derived::kBackend;
  }
  /// The per-solve wall-clock budget and iteration cap (the controller's steps change them).
  void set_budget(double max_wall_seconds, int max_iterations) {
    options_.max_wall_seconds = max_wall_seconds;
    options_.max_iterations = max_iterations;
  }

  /// The solve into `sol`, reusing its buffers: once `sol` has held a solution of this size, a
  /// warm solve of the same structure allocates nothing in the library's code. `warm` may be
  /// null and must not be `&sol`.
  void solve_into(const Problem<Plant>& problem, const Solution<Plant>* warm, Solution<Plant>& sol) {
    const auto t0 = std::chrono::steady_clock::now();
    if (begin_solve(problem, options_, sol)) {
      try {
        RunStart<Plant> start;
        if (ensure_nlp(problem, start.nlp_reused, sol)) {
          choose_start(problem, warm, start);
          const auto deadline = deadline_after(t0, options_.max_wall_seconds);
          if (derived().run(problem, start, deadline, sol))
            finish_solution(*nlp_, sol.primal.data(), problem, options_.verification, sol);
        }
      } catch (const std::exception& e) {
        fail(std::string("exception during solve: ") + e.what(), sol);
      } catch (...) {
        fail("unknown exception during solve", sol);
      }
    }
    sol.solve_ms = milliseconds_since(t0);
  }

 protected:
  /// Step 2: the NLP for `problem`, the kept one updated in place when the structure allows,
  /// else built anew and bound to the backend. False (status set by the backend) if the
  /// backend refuses it.
  bool ensure_nlp(const Problem<Plant>& problem, bool& reused, Solution<Plant>& sol) {
    reused = nlp_ && nlp_->derivatives() == options_.derivatives && derived().keeps_setup() &&
             nlp_->same_structure(problem);
    if (reused) {
      nlp_->update(problem);
    } else {
      derived().unbind(false);
      nlp_ = std::make_unique<ShootingNlp<Plant>>(problem, options_.derivatives);
      if (!derived().bind(*nlp_, sol)) {
        nlp_.reset();
        return false;
      }
      x0_.assign(static_cast<std::size_t>(nlp_->variables()), 0.0);
    }
    nlp_->set_parallel(evaluation_pool(pool_, options_.threads, Derived::kPoolSpinMicroseconds));
    return true;
  }

  /// Step 3: the starting point in x0_ and the objective scale there.
  void choose_start(const Problem<Plant>& problem, const Solution<Plant>* warm, RunStart<Plant>& start) {
    start.kind = starting_point(*nlp_, problem, warm, options_.warm_start_multipliers, x0_.data());
    start.x = x0_.data();
    start.warm = warm;
    start.objective_scale = objective_scale(*nlp_, x0_.data(), options_.normalize_objective);
  }

  /// An exception: SolverError, and the kept NLP dropped (it may be half-updated).
  void fail(std::string message, Solution<Plant>& sol) {
    sol.status = Status::SolverError;
    sol.message = std::move(message);
    derived().unbind(true);
    nlp_.reset();
  }

  ShootingNlp<Plant>& nlp() { return *nlp_; }
  bool has_nlp() const { return nlp_ != nullptr; }

  SolverOptions options_;

 private:
  Derived& derived() { return static_cast<Derived&>(*this); }

  std::unique_ptr<ShootingNlp<Plant>> nlp_;  // kept between solves of the same structure
  std::unique_ptr<ParallelFor> pool_;        // options_.threads > 1 only
  std::vector<double> x0_;
};

}  // namespace mintime
