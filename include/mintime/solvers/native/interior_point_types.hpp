#pragma once
// mintime/solvers/native/interior_point_types.hpp — what a native interior-point solve takes
// and returns: IpmStart, IpmSettings, IpmOutcome.
//
//   mintime::IpmStart start{x0.data()};                    // cold: least-squares λ, z = 1
//   start.lambda = lambda.data();                          // primal-dual warm start
//   mintime::IpmOutcome outcome = ipm.solve(nlp, start, options, objective_scale, deadline);
//   if (outcome == mintime::IpmOutcome::Converged) { /* ipm.x(), ipm.lambda(r) */ }

namespace mintime {

/// How a native solve ended; mapped to mintime::Status by the NativeSolver.
enum class IpmOutcome {
  Converged,         ///< error below tolerance and constraints below constraint_tolerance
  Acceptable,        ///< acceptable_tolerance met for acceptable_iterations iterations
  MaxIterations,     ///< iteration cap reached
  TimeLimit,         ///< wall-clock budget exhausted
  Infeasible,        ///< restoration could not reduce the constraint violation
  EvaluationError,   ///< NaN/Inf from the model at the starting point or in every trial
  NumericalFailure,  ///< singular KKT system beyond regularisation, or diverging iterates
};

/// Starting point of a solve. Null multiplier pointers: least-squares λ and z = 1.
struct IpmStart {
  const double* x = nullptr;
  const double* lambda = nullptr;
  const double* z_lower = nullptr;
  const double* z_upper = nullptr;
  double mu = 0.1;
  double bound_push = 1e-2;
  /// Without z_lower/z_upper: z = mu / slack (centred) instead of 1.
  bool centred_bound_multipliers = false;
};

/// The user options the method reads (copied from the solver's options once per solve, so
/// that no other part depends on the options type).
struct IpmSettings {
  double tolerance = 1e-8;             ///< overall scaled NLP error
  double constraint_tolerance = 1e-8;  ///< max constraint violation
  double acceptable_tolerance = 1e-6;
  int acceptable_iterations = 15;
  int max_iterations = 3000;
  int print_level =
      0;  ///< default printer on stderr: 1 one line per iteration, 2 also the step, 3 also the error's parts
};

}  // namespace mintime
