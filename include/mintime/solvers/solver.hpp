#pragma once
// mintime/solvers/solver.hpp — one solver type, the algorithm chosen by one option.
//
//   mintime::SolverOptions options(mintime::SolverBackend::Native);  // the library's interior point
//   mintime::Solver<Rocket> solver(options);
//   mintime::Solution<Rocket> plan = solver.solve(problem);         // same Problem, Solution, Status
//
// The multi-stage solver and the controller hold a Solver, so they run unchanged on either
// backend. A Solver holds only the backend it runs (a std::variant: dispatch is a branch per
// solve, not a virtual call), and builds without Ipopt (MINTIME_WITH_IPOPT off), where
// asking for SolverBackend::Ipopt makes every solve return Status::InvalidOptions.

#include <utility>
#include <variant>

#include "native/native_solver.hpp"
#include "solver_options.hpp"
#if defined(MINTIME_WITH_IPOPT) && MINTIME_WITH_IPOPT
#include "ipopt/ipopt_solver.hpp"
#endif

namespace mintime {

template <class Plant>
class Solver : public SolveByValue<Solver<Plant>, Plant> {
 public:
  explicit Solver(SolverOptions options = {}) { set_options(std::move(options)); }

  SolverBackend backend() const { return requested_; }
  const SolverOptions& options() const {
    return std::visit([](const auto& s) -> const SolverOptions& { return s.options(); }, backend_);
  }
  /// Takes effect at the next solve. Switching the backend drops the other one's cached NLP.
  void set_options(SolverOptions options) {
    requested_ = options.backend;
#if defined(MINTIME_WITH_IPOPT) && MINTIME_WITH_IPOPT
    if (requested_ == SolverBackend::Ipopt) return hold<IpoptSolver<Plant>>(std::move(options));
#endif
    hold<NativeSolver<Plant>>(std::move(options));
  }

  /// Per-solve wall-clock budget and iteration cap, the two settings the controller changes
  /// between steps (no copy of the other options).
  void set_budget(double max_wall_seconds, int max_iterations) {
    std::visit([&](auto& s) { s.set_budget(max_wall_seconds, max_iterations); }, backend_);
  }
  /// Whether two solvers of this backend may solve at the same time on two threads (the
  /// multi-stage step's side-by-side solves ask).
  bool concurrent_solves_safe() const {
    return std::visit([](const auto& s) { return s.concurrent_solves_safe(); }, backend_);
  }
  double max_wall_seconds() const { return options().max_wall_seconds; }
  int max_iterations() const { return options().max_iterations; }

  // solve(problem) and solve(problem, warm_start): see SolveByValue.
  /// See IpoptSolver::solve_into: reuses `sol`'s buffers; `warm` may be null, not `&sol`.
  void solve_into(const Problem<Plant>& problem, const Solution<Plant>* warm, Solution<Plant>& sol) {
    if (requested_ == SolverBackend::Ipopt && !ipopt_available()) {
      begin_solve(problem, SolverOptions(SolverBackend::Ipopt), sol);  // reports InvalidOptions
      return;
    }
    std::visit([&](auto& s) { s.solve_into(problem, warm, sol); }, backend_);
  }

 private:
  template <class Backend>
  void hold(SolverOptions&& options) {
    if (auto* held = std::get_if<Backend>(&backend_)) held->set_options(std::move(options));
    else backend_.template emplace<Backend>(std::move(options));
  }

  SolverBackend requested_ = default_backend();
#if defined(MINTIME_WITH_IPOPT) && MINTIME_WITH_IPOPT
  std::variant<NativeSolver<Plant>, IpoptSolver<Plant>> backend_;
#else
  std::variant<NativeSolver<Plant>> backend_;
#endif
};

}  // namespace mintime
