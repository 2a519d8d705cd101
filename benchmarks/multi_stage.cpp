// benchmarks/multi_stage — reaching the minimal grid n* from 20 nodes.
//
//   build/benchmarks/multi_stage [--repeats N] [--only NAME_PART] [--no-walk] [--out FILE.json]
//
// For the paper's three plants and every zoo problem (plants/zoo.hpp), on both solvers:
//   arc_detection  the default search (one uniform solve from two starts, the arcs read off it,
//                  one solve with one interval per arc, the paper's step as certificate);
//   paper_walk     the paper's MULTISTAGESTEP from 20 nodes, n-1 and n+1 side by side;
//   single_stage   reduce_at_once (one solve, merge redundant intervals, one verification).
// Reported per search: final nodes against n*, T against T*, NLP solves, wall time (median
// over --repeats). The summary gives, per solver and procedure, how many problems end at n*
// and T* (1e-4 relative), and the median and max wall time and solves.
// T* and n* come from outside the library for the zoo (docs/zoo.md) and for the rocket and
// Van der Pol from the paper's Table I setting; the servo's optimum from 0 to 1 rad is
// bang-bang (3 nodes), its T the minimal grid's own solve.
#include <algorithm>
#include <cstdio>
#include <map>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <mintime/plants/zoo.hpp>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace {

using mintime::MultiStageMethod;
using mintime::SolverBackend;

enum class Procedure { ArcDetection, PaperWalk, SingleStage };
const char* name_of(Procedure p) {
  return p == Procedure::ArcDetection ? "arc_detection"
         : p == Procedure::PaperWalk  ? "paper_walk"
                                      : "single_stage";
}

struct Tally {
  int problems = 0, at_optimum = 0;
  bench::Samples wall_ms, solves;
  bench::Json json() const {
    return {{"problems", problems},
            {"at_n_star_and_T_star", at_optimum},
            {"wall_ms", wall_ms.json()},
            {"solves", solves.json()}};
  }
};
std::map<std::string, Tally> tallies;  // "solver procedure"

template <class Plant>
bench::Json search(const std::string& name, mintime::Problem<Plant> p, int minimal_nodes, double optimal_time,
                   double value_tolerance, SolverBackend backend, Procedure procedure, int repeats) {
  mintime::MultiStageOptions options;
  options.value_tolerance = value_tolerance;
  options.method =
      procedure == Procedure::PaperWalk ? MultiStageMethod::PaperWalk : MultiStageMethod::ArcDetection;
  p.intervals = 19;
  bench::Samples wall;
  mintime::MultiStageResult<Plant> r;
  for (int i = 0; i < repeats; ++i) {
    mintime::MultiStageSolver<Plant> solver(mintime::SolverOptions(backend), options);
    r = procedure == Procedure::SingleStage ? solver.reduce_at_once(p) : solver.solve(p);
    wall.add(r.wall_ms);
  }
  const bool ok = mintime::is_success(r.solution.status);
  const double rel = ok ? (r.solution.T - optimal_time) / optimal_time : -1.0;
  const bool at_optimum = ok && r.solution.nodes() == minimal_nodes && std::abs(rel) <= 1e-4;
  Tally& t = tallies[std::string(mintime::to_string(backend)) + " " + name_of(procedure)];
  ++t.problems;
  t.at_optimum += at_optimum;
  t.wall_ms.add(wall.median());
  t.solves.add(r.nlp_solves());
  std::fprintf(stderr, "%-30s %-6s %-13s %-9s nodes %2d (n* %d)  T %+.1e  solves %3d  wall %8.1f ms%s\n",
               name.c_str(), mintime::to_string(backend), name_of(procedure),
               mintime::to_string(r.solution.status), r.solution.nodes(), minimal_nodes, rel, r.nlp_solves(),
               wall.median(), at_optimum ? "" : "  <- not at n*, T*");
  bench::Json solves = bench::Json::array();
  for (const auto& s : r.solves)
    solves.push_back({{"role", s.role},
                      {"nodes", s.nodes},
                      {"status", mintime::to_string(s.status)},
                      {"T", s.T},
                      {"iterations", s.iterations},
                      {"ms", s.solve_ms}});
  return {{"status", mintime::to_string(r.solution.status)},
          {"nodes", r.solution.nodes()},
          {"minimal_nodes", minimal_nodes},
          {"T", ok ? r.solution.T : -1.0},
          {"relative_error", rel},
          {"at_optimum", at_optimum},
          {"nlp_solves", r.nlp_solves()},
          {"wall_ms", wall.json()},
          {"solves", solves}};
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 1;
  bool no_walk = false;
  std::string out, only;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--only" && i + 1 < argc) only = argv[++i];
    else rest.push_back(argv[i]);
  }
  if (!bench::parse(static_cast<int>(rest.size()), rest.data(),
                    {{"--repeats", &repeats}, {"--no-walk", nullptr, nullptr, &no_walk}}, out))
    return 2;
  repeats = std::max(1, repeats);
  mintime::tune_allocator_for_solver();

  bench::Json problems = bench::Json::array();
  auto run_all = [&](const std::string& name, const auto& problem, int minimal_nodes, double optimal_time,
                     double value_tolerance) {
    if (!only.empty() && name.find(only) == std::string::npos) return;
    bench::Json o{{"name", name},
                  {"minimal_nodes", minimal_nodes},
                  {"optimal_time", optimal_time},
                  {"value_tolerance", value_tolerance}};
    for (SolverBackend b : {SolverBackend::Native, SolverBackend::Ipopt}) {
      bench::Json per;
      for (Procedure proc : {Procedure::ArcDetection, Procedure::PaperWalk, Procedure::SingleStage}) {
        if (no_walk && proc == Procedure::PaperWalk) continue;
        per[name_of(proc)] =
            search(name, problem, minimal_nodes, optimal_time, value_tolerance, b, proc, repeats);
      }
      o[mintime::to_string(b)] = per;
    }
    problems.push_back(o);
  };

  const auto rocket = mintime::plants::rocket_controller_problem(19);
  run_all("rocket", rocket, 4, 7.5541095765, 1e-4);
  auto vdp = mintime::plants::van_der_pol_problem(19);
  vdp.interior_checks = 9;
  vdp.substeps = 10;
  // The boundary arc's control varies; 0.5 % per removed intervention gives the paper's 5 nodes
  // (tests/test_multistage.cpp), at T = 1.79585 s for RK4 x 10 with 9 checks.
  run_all("van_der_pol", vdp, 5, 1.79585, 5e-3);
  const auto servo_minimal = mintime::plants::servo_problem(0.0, 1.0, 2);
  const double servo_T =
      mintime::Solver<mintime::plants::Servo>(mintime::SolverOptions(SolverBackend::Native))
          .solve(servo_minimal)
          .T;
  run_all("servo", servo_minimal, 3, servo_T, 1e-4);
  mintime::plants::for_each_zoo_problem(
      [&](const auto& z) { run_all(z.name, z.problem, z.arcs + 1, z.optimal_time, 1e-4); });

  bench::Json summary;
  for (const auto& [key, t] : tallies) {
    summary[key] = t.json();
    std::fprintf(
        stderr,
        "%-26s at n* and T*: %2d of %2d, wall median %7.1f ms, max %7.1f ms, solves median %.0f, max %.0f\n",
        key.c_str(), t.at_optimum, t.problems, t.wall_ms.median(), t.wall_ms.max(), t.solves.median(),
        t.solves.max());
  }
  bench::emit(
      {{"benchmark", "multi_stage"}, {"repeats", repeats}, {"summary", summary}, {"problems", problems}},
      out);
  return 0;
}
