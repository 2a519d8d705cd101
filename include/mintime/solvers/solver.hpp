#pragma once
// mintime/solvers/solver.hpp — one solver type, the algorithm chosen by one option.
//
//   mintime::SolverOptions options;                          // Ipopt by default
//   options.backend = mintime::SolverBackend::Native;        // the library's interior point
//   mintime::Solver<Rocket> solver(options);
//   mintime::Solution<Rocket> plan = solver.solve(problem);  // same Problem, Solution, Status
//
// The multi-stage solver and the controller hold a Solver, so they run unchanged on either
// backend. Dispatch is a branch on the backend per solve, not a virtual call. Each backend
// keeps its own options (IpoptOptions, NativeOptions); set_budget() sets the per-solve wall
// time and iteration caps of both, which is what the controller changes between steps.

#include <limits>
#include <utility>

#include "ipopt/ipopt_solver.hpp"
#include "native/native_solver.hpp"

namespace mintime {

enum class SolverBackend {
  Ipopt,   ///< Ipopt 3.x with MUMPS (solvers/ipopt)
  Native,  ///< the library's interior-point method on SuiteSparse/Eigen KKT backends (solvers/native)
};

inline const char* to_string(SolverBackend b) { return b == SolverBackend::Native ? "native" : "ipopt"; }

struct SolverOptions {
  SolverBackend backend = SolverBackend::Ipopt;
  IpoptOptions ipopt{};
  NativeOptions native{};

  SolverOptions() = default;
  SolverOptions(IpoptOptions o) : ipopt(std::move(o)) {}                          // NOLINT: implicit on purpose
  SolverOptions(NativeOptions o) : backend(SolverBackend::Native), native(o) {}   // NOLINT: implicit on purpose
};

template <class Plant>
class Solver : public SolveByValue<Solver<Plant>, Plant> {
 public:
  explicit Solver(SolverOptions options = {})
      : backend_(options.backend), ipopt_(options.ipopt), native_(options.native) {}

  SolverBackend backend() const { return backend_; }
  SolverOptions options() const {
    SolverOptions o;
    o.backend = backend_;
    o.ipopt = ipopt_.options();
    o.native = native_.options();
    return o;
  }
  void set_options(const SolverOptions& o) {
    backend_ = o.backend;
    ipopt_.set_options(o.ipopt);
    native_.set_options(o.native);
  }

  /// Per-solve wall-clock budget and iteration cap of both backends.
  void set_budget(double max_wall_seconds, int max_iterations) {
    IpoptOptions i = ipopt_.options();
    i.max_wall_seconds = max_wall_seconds;
    i.max_iterations = max_iterations;
    ipopt_.set_options(i);
    NativeOptions n = native_.options();
    n.max_wall_seconds = max_wall_seconds;
    n.max_iterations = max_iterations;
    native_.set_options(n);
  }
  double max_wall_seconds() const {
    return backend_ == SolverBackend::Native ? native_.options().max_wall_seconds : ipopt_.options().max_wall_seconds;
  }
  int max_iterations() const {
    return backend_ == SolverBackend::Native ? native_.options().max_iterations : ipopt_.options().max_iterations;
  }

  // solve(problem) and solve(problem, warm_start): see SolveByValue.
  /// See IpoptSolver::solve_into: reuses `sol`'s buffers; `warm` may be null, not `&sol`.
  void solve_into(const Problem<Plant>& problem, const Solution<Plant>* warm, Solution<Plant>& sol) {
    if (backend_ == SolverBackend::Native) native_.solve_into(problem, warm, sol);
    else ipopt_.solve_into(problem, warm, sol);
  }

 private:
  SolverBackend backend_;
  IpoptSolver<Plant> ipopt_;
  NativeSolver<Plant> native_;
};

}  // namespace mintime
