#pragma once
// mintime/multistage/multi_stage_result.hpp — what a multi-stage search returns.
//
//   mintime::MultiStageResult<Rocket> r = mintime::MultiStageSolver<Rocket>().solve(problem);
//   if (mintime::is_success(r.solution.status))
//     std::printf("n* = %d nodes after %d NLP solves\n", r.solution.nodes(), r.nlp_solves());
//   for (const mintime::StageSolve& s : r.solves) std::printf("%s: %d nodes, T = %g\n", s.role, s.nodes,
//   s.T);

#include <string>
#include <vector>

#include "../solution.hpp"
#include "../status.hpp"

namespace mintime {

/// One NLP solve inside the multi-stage procedure.
struct StageSolve {
  int nodes = 0;
  double T = 0.0;
  Status status = Status::SolverError;
  int iterations = 0;
  double solve_ms = 0.0;
  const char* role = "";  ///< "uniform", "n", "arcs", "n-1", "n+1", "grow", "reduced"
};

template <class Plant>
struct MultiStageResult {
  Solution<Plant> solution;          ///< the plan on the final grid
  std::vector<int> nodes_per_stage;  ///< nodes after each stage
  std::vector<StageSolve> solves;    ///< every NLP solve, in order
  bool converged = false;            ///< n stopped changing within the caps
  double wall_ms = 0.0;
  std::string message;
  int nlp_solves() const { return static_cast<int>(solves.size()); }
};

}  // namespace mintime
