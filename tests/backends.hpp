#pragma once
// tests/backends.hpp — the solver backends this build has, for tests that must hold on each.
//
//   for (mintime::SolverBackend backend : tests::backends()) {
//     INFO("backend " << mintime::to_string(backend));
//     auto sol = mintime::Solver<Plant>(mintime::SolverOptions(backend)).solve(problem);
//   }

#include <vector>

#include <mintime/solvers/solver_options.hpp>

namespace tests {

/// Native always; Ipopt where the build has it (MINTIME_WITH_IPOPT).
inline std::vector<mintime::SolverBackend> backends() {
  std::vector<mintime::SolverBackend> all{mintime::SolverBackend::Native};
  if (mintime::ipopt_available()) all.push_back(mintime::SolverBackend::Ipopt);
  return all;
}

}  // namespace tests
