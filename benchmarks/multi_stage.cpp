// benchmarks/multi_stage — reaching the minimal grid from 20 nodes.
//
//   build/benchmarks/multi_stage [--repeats N] [--out FILE.json]
//
// The paper's MULTISTAGESTEP iterated until n stops changing, sequential and with the n-1 and
// n+1 solves on two threads, against the single-stage reduction (one solve, merge every
// redundant interval, one verification solve). Reported: final nodes and T, NLP solves,
// wall time (median over repeats).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>

#include "bench_stats.hpp"

namespace {

enum class Mode { Sequential, Parallel, SingleStage };

template <class Plant>
bench::Json run(const char* name, const mintime::Problem<Plant>& p, mintime::MultiStageOptions base, Mode mode,
                int repeats) {
  bench::Samples wall;
  mintime::MultiStageResult<Plant> r;
  base.parallel = mode == Mode::Parallel;
  for (int i = 0; i < repeats; ++i) {
    mintime::MultiStageSolver<Plant> solver({}, base);
    r = mode == Mode::SingleStage ? solver.reduce_at_once(p) : solver.solve(p);
    wall.add(r.wall_ms);
  }
  const char* label = mode == Mode::Sequential ? "sequential" : mode == Mode::Parallel ? "parallel" : "single-stage";
  std::fprintf(stderr, "%-30s %-12s nodes %2d  T %.5f  NLP solves %3d  wall median %8.1f ms\n", name, label,
               r.solution.nodes(), r.solution.T, r.nlp_solves(), wall.median());
  bench::Json o;
  o["mode"] = label;
  o["converged"] = r.converged;
  o["nodes"] = r.solution.nodes();
  o["T"] = r.solution.T;
  o["nlp_solves"] = r.nlp_solves();
  o["wall_ms"] = wall.json();
  o["nodes_per_stage"] = r.nodes_per_stage;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  std::string out;
  if (!bench::parse(argc, argv, {{"--repeats", &repeats}}, out)) return 2;
  repeats = std::max(1, repeats);
  mintime::tune_allocator_for_solver();
  auto rocket = mintime::plants::rocket_problem(19);
  rocket.substeps = 20;
  rocket.interval_max = 20.0;
  auto vdp = mintime::plants::van_der_pol_problem(19);
  vdp.interior_checks = 9;
  vdp.substeps = 10;
  mintime::MultiStageOptions rocket_options, vdp_options;
  vdp_options.value_tolerance = 5e-3;  // see tests/test_multistage.cpp: 0.5% per removed intervention

  bench::Json rocket_json, vdp_json;
  for (Mode m : {Mode::Sequential, Mode::Parallel, Mode::SingleStage}) {
    const char* key = m == Mode::Sequential ? "sequential" : m == Mode::Parallel ? "parallel" : "single_stage";
    rocket_json[key] = run("rocket from 20 nodes", rocket, rocket_options, m, repeats);
    vdp_json[key] = run("Van der Pol from 20 nodes", vdp, vdp_options, m, repeats);
  }
  bench::Json root;
  root["benchmark"] = "multi_stage";
  root["repeats"] = repeats;
  root["rocket_from_20_nodes"] = rocket_json;
  root["van_der_pol_from_20_nodes"] = vdp_json;
  bench::emit(root, out);
  return 0;
}
