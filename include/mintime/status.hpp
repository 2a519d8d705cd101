#pragma once
// mintime/status.hpp — the outcome of a solve.
//
//   mintime::Solution<Plant> sol = solver.solve(problem);
//   if (!mintime::is_success(sol.status))
//     std::cerr << mintime::to_string(sol.status) << ": " << sol.message << "\n";
//
// Common mistake: treating `AcceptableLevel` as a failure, or `MaxIterations` or
// `SolvedInaccurate` as a success. Only the two success values carry a plan that satisfies
// the constraints and survived the independent re-simulation; every other value means "do not
// apply this plan blindly".

namespace mintime {

enum class Status {
  /// The NLP converged to the requested tolerance (Ipopt: Solve_Succeeded).
  Solved,
  /// Converged only to Ipopt's "acceptable" tolerances (Ipopt: Solved_To_Acceptable_Level).
  AcceptableLevel,
  /// The NLP converged, but the independent re-simulation of the returned controls (finer
  /// integrator, see VerificationOptions) misses the target or breaks a bound by more than
  /// the verification tolerances: the NLP's integration is too coarse for this plan.
  /// `Solution::verification` has the measured errors. Not a success.
  SolvedInaccurate,
  /// Every start ended at a point of local infeasibility: a local minimiser of the constraint
  /// violation with the violation above tolerance (Ipopt: Infeasible_Problem_Detected; the
  /// native solver: restoration cannot reduce the violation). With Solver's default cold
  /// start that held from all eight starts of solvers/cold_start.hpp, which in practice means
  /// the target is not reachable with this number of intervals and these bounds; it is not a
  /// proof. From a warm start or ColdStart::PaperGuess it is one start's verdict. A start that
  /// failed otherwise (max_iterations, numerical_failure) is reported instead of this.
  Infeasible,
  /// The iteration limit (`max_iterations`) was reached before convergence.
  MaxIterations,
  /// A time budget was exhausted before convergence: `max_cpu_seconds` (Ipopt's CPU clock)
  /// or `max_wall_seconds` (checked by the adapter after every iteration).
  TimeLimit,
  /// The plant returned NaN or Inf at a point the solver could not step away from
  /// (Ipopt: Invalid_Number_Detected).
  EvaluationError,
  /// The solver stopped on a numerical difficulty: restoration failed, the search direction
  /// became too small, or the linear solver failed (Ipopt: Restoration_Failed,
  /// Search_Direction_Becomes_Too_Small, Error_In_Step_Computation, Diverging_Iterates).
  NumericalFailure,
  /// The problem description was rejected before solving; `Solution::message` says why.
  InvalidProblem,
  /// The solver options were rejected before solving (validate(SolverOptions)), or name a
  /// backend this build lacks; `Solution::message` names the field.
  InvalidOptions,
  /// The solver itself failed (Ipopt: option errors, out of memory, internal errors, exceptions).
  SolverError,
};

/// Short stable name of a status, for logs and JSON ("solved", "infeasible", ...).
inline const char* to_string(Status status) {
  switch (status) {
    case Status::Solved: return "solved";
    case Status::AcceptableLevel: return "acceptable_level";
    case Status::SolvedInaccurate: return "solved_inaccurate";
    case Status::Infeasible: return "infeasible";
    case Status::MaxIterations: return "max_iterations";
    case Status::TimeLimit: return "time_limit";
    case Status::EvaluationError: return "evaluation_error";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::InvalidProblem: return "invalid_problem";
    case Status::InvalidOptions: return "invalid_options";
    case Status::SolverError: return "solver_error";
  }
  return "unknown";
}

/// True for the statuses whose plan satisfies the constraints and passed the independent
/// re-simulation (`Solved`, `AcceptableLevel`).
inline bool is_success(Status status) {
  return status == Status::Solved || status == Status::AcceptableLevel;
}

/// True for a solve that failed outright (infeasible, numerical or evaluation failure, a
/// solver error): not a budget running out and not a refused input. The controller retries
/// such a warm solve cold.
inline bool is_failure(Status status) {
  return status == Status::Infeasible || status == Status::NumericalFailure ||
         status == Status::EvaluationError || status == Status::SolverError;
}

/// True where a budget ran out (`MaxIterations`, `TimeLimit`): the point is an iterate on the
/// way, which a warm start from it continues.
inline bool is_interrupted(Status status) {
  return status == Status::MaxIterations || status == Status::TimeLimit;
}

}  // namespace mintime
