// Status: the stable names that logs and JSON carry, and the three predicates every caller
// branches on. Compiled in every build (with or without Ipopt).
#include <iterator>
#include <set>
#include <string>

#include "catch.hpp"

#include <mintime/status.hpp>

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_status {

using mintime::Status;

constexpr Status kAll[] = {Status::Solved,          Status::AcceptableLevel,  Status::SolvedInaccurate,
                           Status::Infeasible,      Status::MaxIterations,    Status::TimeLimit,
                           Status::EvaluationError, Status::NumericalFailure, Status::InvalidProblem,
                           Status::InvalidOptions,  Status::SolverError};

TEST_CASE("status names are stable and distinct", "[status]") {
  CHECK(std::string(mintime::to_string(Status::Solved)) == "solved");
  CHECK(std::string(mintime::to_string(Status::AcceptableLevel)) == "acceptable_level");
  CHECK(std::string(mintime::to_string(Status::SolvedInaccurate)) == "solved_inaccurate");
  CHECK(std::string(mintime::to_string(Status::Infeasible)) == "infeasible");
  CHECK(std::string(mintime::to_string(Status::MaxIterations)) == "max_iterations");
  CHECK(std::string(mintime::to_string(Status::TimeLimit)) == "time_limit");
  CHECK(std::string(mintime::to_string(Status::EvaluationError)) == "evaluation_error");
  CHECK(std::string(mintime::to_string(Status::NumericalFailure)) == "numerical_failure");
  CHECK(std::string(mintime::to_string(Status::InvalidProblem)) == "invalid_problem");
  CHECK(std::string(mintime::to_string(Status::InvalidOptions)) == "invalid_options");
  CHECK(std::string(mintime::to_string(Status::SolverError)) == "solver_error");
  std::set<std::string> names;
  for (Status s : kAll) names.insert(mintime::to_string(s));
  CHECK(names.size() == std::size(kAll));
  CHECK(names.count("unknown") == 0);
}

TEST_CASE("success, failure and interruption partition the solver statuses", "[status]") {
  for (Status s : kAll) {
    INFO(mintime::to_string(s));
    // A status is at most one of: a success, an outright failure, an interrupted iterate.
    CHECK(int(mintime::is_success(s)) + int(mintime::is_failure(s)) + int(mintime::is_interrupted(s)) <= 1);
  }
  CHECK(mintime::is_success(Status::Solved));
  CHECK(mintime::is_success(Status::AcceptableLevel));
  CHECK_FALSE(mintime::is_success(Status::SolvedInaccurate));  // a plan that failed its re-simulation
  CHECK_FALSE(mintime::is_success(Status::MaxIterations));
  CHECK(mintime::is_interrupted(Status::MaxIterations));
  CHECK(mintime::is_interrupted(Status::TimeLimit));
  CHECK(mintime::is_failure(Status::Infeasible));
  CHECK(mintime::is_failure(Status::NumericalFailure));
  CHECK(mintime::is_failure(Status::EvaluationError));
  CHECK(mintime::is_failure(Status::SolverError));
  // Refused input is neither a failure to retry nor an iterate to continue.
  for (Status refused : {Status::InvalidProblem, Status::InvalidOptions}) {
    CHECK_FALSE(mintime::is_failure(refused));
    CHECK_FALSE(mintime::is_interrupted(refused));
    CHECK_FALSE(mintime::is_success(refused));
  }
}

}  // namespace test_status
