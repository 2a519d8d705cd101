// benchmarks/path_constraints — what a path constraint costs against the same bound as a box.
//
//   build/benchmarks/path_constraints [--repeats N] [--out FILE.json]
//
// The rocket of Section III-A on 4 nodes (RK5 x 4) with its velocity bound -0.5 <= v <= 1.7
// once as a state bound and once as the path constraint h = v (plants/constrained_plants.hpp),
// and Van der Pol on 5 nodes with |x'| <= 0.8 at 9 interior checks both ways. Both solvers,
// cold solves and warm re-solves, rounds alternating box and path so that the machine's drift
// hits both alike; reported are the medians and the paired ratio path / box per round.
#include <algorithm>
#include <cstdio>
#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>

#include "bench_stats.hpp"

namespace {

using mintime::SolverBackend;

template <class Box, class Path>
bench::Json compare(const char* name, const mintime::Problem<Box>& box, const mintime::Problem<Path>& path,
                    SolverBackend backend, int repeats) {
  mintime::Solver<Box> box_solver{mintime::SolverOptions(backend)};
  mintime::Solver<Path> path_solver{mintime::SolverOptions(backend)};
  bench::Samples box_cold, path_cold, box_warm, path_warm, cold_ratio, warm_ratio;
  mintime::Solution<Box> a;
  mintime::Solution<Path> b;
  for (int r = 0; r < repeats; ++r) {
    a = box_solver.solve(box);
    b = path_solver.solve(path);
    box_cold.add(a.solve_ms);
    path_cold.add(b.solve_ms);
    cold_ratio.add(b.solve_ms / a.solve_ms);
    const auto aw = box_solver.solve(box, a);
    const auto bw = path_solver.solve(path, b);
    box_warm.add(aw.solve_ms);
    path_warm.add(bw.solve_ms);
    warm_ratio.add(bw.solve_ms / aw.solve_ms);
  }
  std::fprintf(stderr,
               "%-28s %-6s box T %.8f (%d it) path T %.8f (%d it) | cold %.3f / %.3f ms, ratio %.2f | warm "
               "%.3f / %.3f ms, "
               "ratio %.2f\n",
               name, mintime::to_string(backend), a.T, a.iterations, b.T, b.iterations, box_cold.median(),
               path_cold.median(), cold_ratio.median(), box_warm.median(), path_warm.median(),
               warm_ratio.median());
  return {{"solver", mintime::to_string(backend)},
          {"box", {{"status", mintime::to_string(a.status)}, {"T", a.T}, {"iterations", a.iterations}}},
          {"path", {{"status", mintime::to_string(b.status)}, {"T", b.T}, {"iterations", b.iterations}}},
          {"cold_ms_box", box_cold.json()},
          {"cold_ms_path", path_cold.json()},
          {"cold_ratio_path_over_box", cold_ratio.json()},
          {"warm_ms_box", box_warm.json()},
          {"warm_ms_path", path_warm.json()},
          {"warm_ratio_path_over_box", warm_ratio.json()}};
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20;
  std::string out;
  if (!bench::parse(argc, argv, {{"--repeats", &repeats}}, out)) return 2;
  repeats = std::max(1, repeats);
  mintime::tune_allocator_for_solver();
  const auto rocket_box = mintime::plants::rocket_problem(3);
  const auto rocket_path = mintime::plants::rocket_speed_path_problem(3);
  auto vdp_box = mintime::plants::van_der_pol_problem(4);
  vdp_box.interior_checks = 9;
  const auto vdp_path = mintime::plants::state_bound_as_path<1>(vdp_box);
  bench::Json cases = bench::Json::array();
  for (SolverBackend b : {SolverBackend::Native, SolverBackend::Ipopt}) {
    cases.push_back({{"case", "rocket, 4 nodes"},
                     {"result", compare("rocket, 4 nodes", rocket_box, rocket_path, b, repeats)}});
    cases.push_back({{"case", "van der pol, 5 nodes, 9 checks"},
                     {"result", compare("van der pol, 5 nodes, 9 checks", vdp_box, vdp_path, b, repeats)}});
  }
  bench::emit({{"benchmark", "path_constraints"}, {"repeats", repeats}, {"cases", cases}}, out);
  return 0;
}
