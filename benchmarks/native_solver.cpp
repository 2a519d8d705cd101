// benchmarks/native_solver — the native interior-point solver against Ipopt, in one run.
//
//   build/benchmarks/native_solver [--repeats N] [--max-nodes N] [--out FILE.json]
//
// 1. Table I (and the servo): cold solves from the paper's guess and warm re-solves from the
//    cold solution, Ipopt and native (exact derivatives, default KKT backend), each on one
//    and on two evaluation threads (`threads = 2`, same numbers bit for bit), interleaved
//    round by round; medians of --repeats solves, the ratio Ipopt / native (of the medians
//    and the median of the per-round ratios), both optima; on two threads the ratio is
//    against the faster of Ipopt's two configurations.
// 2. KKT backends: assemble + factorise + solve of one KKT system at the initial point
//    (rocket, dynamic and uniform grids, 4 to 5000 nodes), and whole native solves, per
//    backend. This is how the default backend was chosen.
// 3. Scaling: rocket on the uniform grid with forward Euler (the paper's reference setting),
//    100 -> 1000 -> 2000 -> 5000 -> 10000 nodes (up to --max-nodes), native and Ipopt, with statuses.
// 4. Scaling where the optimum keeps its structure: the servo (0 -> 2 rad, a cruise on the
//    velocity bound, no singular arc to chatter on) on the uniform grid with forward Euler,
//    1000 -> 10000 nodes, native and Ipopt. `--servo-scaling-only 1` runs this part alone.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace {

using mintime::Grid;
using mintime::KktBackend;
using mintime::plants::Rocket;

#ifdef MINTIME_WITHOUT_GPL_SUITESPARSE
const KktBackend backends[] = {KktBackend::EigenLdlt, KktBackend::Klu};
#else
const KktBackend backends[] = {KktBackend::EigenLdlt, KktBackend::Cholmod, KktBackend::Klu,
                               KktBackend::Umfpack};
#endif

template <class Solver, class Plant>
bench::Samples cold_solves(Solver& solver, const mintime::Problem<Plant>& p, int repeats,
                           mintime::Solution<Plant>& first) {
  bench::Samples s;
  first = solver.solve(p);  // set-up of the solver object, like a long-running process
  // One repeat once a solve takes seconds (KLU on the large uniform grid took 170 s).
  for (int r = 0; r < (first.solve_ms > 1e3 ? 1 : repeats); ++r) s.add(solver.solve(p).solve_ms);
  return s;
}

template <class Plant>
bench::Json compare(const char* name, const mintime::Problem<Plant>& p, int repeats) {
  // Both solvers on one and on two evaluation threads (SolverOptions::threads:
  // the same numbers, bit for bit). The four run in turn, one cold solve each per round, so
  // that every configuration sees the same moments of this shared machine (run one after
  // the other, a busy spell during Ipopt's 20 solves moved the ratio by 30%). Each round
  // also gives a paired ratio; the JSON has the median of those beside the ratio of medians.
  mintime::SolverOptions two_threads;
  two_threads.threads = 2;
  mintime::IpoptSolver<Plant> ipopt, ipopt2(two_threads);
  mintime::NativeSolver<Plant> native, native2(two_threads);
  // First solves set the solver objects up, like a long-running process.
  const mintime::Solution<Plant> ipopt_first = ipopt.solve(p), native_first = native.solve(p);
  const mintime::Solution<Plant> ipopt2_first = ipopt2.solve(p), native2_first = native2.solve(p);
  // Each recorded solve follows an unrecorded one of the same configuration, so that its
  // caches hold its own data as in a process that runs one solver (right after an Ipopt
  // solve, a native one was ~10% slower).
  auto cold_ms = [&](auto& solver) {
    solver.solve(p);
    return solver.solve(p).solve_ms;
  };
  bench::Samples ipopt_cold, native_cold, ipopt2_cold, native2_cold, paired, paired2;
  for (int r = 0; r < repeats; ++r) {
    const double i1 = cold_ms(ipopt), n1 = cold_ms(native);
    const double i2 = cold_ms(ipopt2), n2 = cold_ms(native2);
    ipopt_cold.add(i1);
    native_cold.add(n1);
    ipopt2_cold.add(i2);
    native2_cold.add(n2);
    paired.add(i1 / n1);
    paired2.add(std::min(i1, i2) / n2);
  }
  bench::Samples ipopt_warm, native_warm, native2_warm, paired_warm;
  int ipopt_warm_it = 0, native_warm_it = 0, native2_warm_it = 0;
  auto warm = [&](auto& solver, const mintime::Solution<Plant>& from) {
    solver.solve(p, from);
    return solver.solve(p, from);
  };
  for (int r = 0; r < repeats; ++r) {
    const auto iw = warm(ipopt, ipopt_first);
    const auto nw = warm(native, native_first);
    const auto nw2 = warm(native2, native2_first);
    ipopt_warm.add(iw.solve_ms);
    native_warm.add(nw.solve_ms);
    native2_warm.add(nw2.solve_ms);
    paired_warm.add(iw.solve_ms / nw.solve_ms);
    ipopt_warm_it = iw.iterations;
    native_warm_it = nw.iterations;
    native2_warm_it = nw2.iterations;
  }
  const double relative_T = std::abs(native_first.T - ipopt_first.T) / ipopt_first.T;
  const double best_ipopt_cold = std::min(ipopt_cold.median(), ipopt2_cold.median());
  std::fprintf(stderr,
               "%-44s T %.6f / %.6f (rel %.1e) | cold %7.2f / %6.3f ms = x%5.1f, paired x%5.1f (%d / %d it) "
               "| warm %5.2f / %5.3f ms = x%4.1f (%d / %d it)\n",
               name, ipopt_first.T, native_first.T, relative_T, ipopt_cold.median(), native_cold.median(),
               ipopt_cold.median() / native_cold.median(), paired.median(), ipopt_first.iterations,
               native_first.iterations, ipopt_warm.median(), native_warm.median(),
               ipopt_warm.median() / native_warm.median(), ipopt_warm_it, native_warm_it);
  std::fprintf(stderr,
               "%-44s two threads: cold Ipopt %.2f, native %.3f ms = x%5.1f (vs Ipopt's best %.2f ms), "
               "paired x%5.1f | warm %.3f ms (%d it)\n",
               "", ipopt2_cold.median(), native2_cold.median(), best_ipopt_cold / native2_cold.median(),
               best_ipopt_cold, paired2.median(), native2_warm.median(), native2_warm_it);
  bench::Json o;
  o["grid"] = mintime::to_string(p.grid);
  o["nodes"] = p.nodes();
  o["integrator"] = mintime::to_string(p.integrator);
  o["substeps"] = p.substeps;
  o["ipopt_status"] = mintime::to_string(ipopt_first.status);
  o["native_status"] = mintime::to_string(native_first.status);
  o["ipopt_T"] = ipopt_first.T;
  o["native_T"] = native_first.T;
  o["relative_T_difference"] = relative_T;
  o["ipopt_iterations"] = ipopt_first.iterations;
  o["native_iterations"] = native_first.iterations;
  o["ipopt_cold_ms"] = ipopt_cold.json();
  o["native_cold_ms"] = native_cold.json();
  o["cold_speedup"] = ipopt_cold.median() / native_cold.median();
  o["cold_speedup_paired_median"] = paired.median();
  o["ipopt_warm_iterations"] = ipopt_warm_it;
  o["native_warm_iterations"] = native_warm_it;
  o["ipopt_warm_ms"] = ipopt_warm.json();
  o["native_warm_ms"] = native_warm.json();
  o["warm_speedup"] = ipopt_warm.median() / native_warm.median();
  o["warm_speedup_paired_median"] = paired_warm.median();
  bench::Json two;
  two["native_same_primal"] = native2_first.primal == native_first.primal;
  two["ipopt_same_primal"] = ipopt2_first.primal == ipopt_first.primal;
  two["ipopt_cold_ms"] = ipopt2_cold.json();
  two["native_cold_ms"] = native2_cold.json();
  two["native_warm_ms"] = native2_warm.json();
  two["best_ipopt_cold_ms"] = best_ipopt_cold;
  two["cold_speedup_vs_best_ipopt"] = best_ipopt_cold / native2_cold.median();
  // Per round: the faster of Ipopt's two configurations in that round over native on two threads.
  two["cold_speedup_vs_best_ipopt_paired_median"] = paired2.median();
  two["native_speedup_over_one_thread"] = native_cold.median() / native2_cold.median();
  o["two_threads"] = two;
  return o;
}

/// One KKT system at the paper's initial guess: assemble + factorise + solve, per backend.
bench::Json kkt_systems(const mintime::Problem<Rocket>& p, int repeats) {
  mintime::ShootingNlp<Rocket> nlp(p, mintime::Derivatives::Exact);
  const int n = nlp.variables(), m = nlp.constraints();
  std::vector<double> x(static_cast<std::size_t>(n)), lambda(static_cast<std::size_t>(m), 0.1);
  nlp.initial_guess(x.data());
  nlp.set_point(x.data());
  std::vector<double> h(static_cast<std::size_t>(nlp.hessian_pattern().nonzeros()));
  std::vector<double> j(static_cast<std::size_t>(nlp.jacobian_pattern().nonzeros()));
  nlp.jacobian(j.data());
  nlp.hessian(1.0, lambda.data(), h.data());
  std::vector<double> primal(static_cast<std::size_t>(n), 1.0), dual(static_cast<std::size_t>(m), -1e-8);
  std::vector<double> rhs(static_cast<std::size_t>(n + m), 1.0), step(static_cast<std::size_t>(n + m));
  bench::Json o;
  o["unknowns"] = n + m;
  std::fprintf(stderr, "  %-7s %5d nodes, %6d unknowns:", mintime::to_string(p.grid), p.nodes(), n + m);
  for (KktBackend backend : backends) {
    mintime::KktSolver kkt(backend);
    const auto t0 = std::chrono::steady_clock::now();
    const bool built = kkt.build(n, m, nlp.hessian_pattern(), nlp.jacobian_pattern());
    const double analyse_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    bench::Samples numeric;
    bool ok = built;
    for (int r = 0; r < repeats && ok; ++r) {
      const auto t1 = std::chrono::steady_clock::now();
      kkt.matrix().assemble(h.data(), j.data(), primal.data(), dual.data());
      int negative = 0;
      ok = kkt.factorize(negative);
      if (ok) kkt.solve(rhs.data(), step.data());
      numeric.add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t1).count());
    }
    bench::Json b;
    b["ok"] = ok;
    b["analyse_ms"] = analyse_ms;
    if (ok) b["assemble_factorise_solve_us"] = numeric.json();
    o[mintime::to_string(backend)] = b;
    std::fprintf(stderr, "  %s %.1f us", mintime::to_string(backend), ok ? numeric.median() : -1.0);
  }
  std::fprintf(stderr, "\n");
  return o;
}

template <class Plant>
bench::Json solves_per_backend(const char* name, const mintime::Problem<Plant>& p, int repeats) {
  bench::Json o;
  std::fprintf(stderr, "  %-40s", name);
  for (KktBackend backend : backends) {
    mintime::SolverOptions options(mintime::SolverBackend::Native);
    options.native.linear_solver = backend;
    // KLU re-pivots on nearly every iteration of the large uniform grid (one solve took
    // 170 s): a 20 s cap keeps the run bounded.
    options.max_wall_seconds = 20.0;
    mintime::NativeSolver<Plant> solver(options);
    mintime::Solution<Plant> first;
    const bench::Samples s = cold_solves(solver, p, repeats, first);
    bench::Json b;
    b["status"] = mintime::to_string(first.status);
    b["T"] = first.T;
    b["iterations"] = first.iterations;
    b["cold_ms"] = s.json();
    o[mintime::to_string(backend)] = b;
    std::fprintf(stderr, "  %s %.2f ms (%d it)", mintime::to_string(backend), s.median(), first.iterations);
  }
  std::fprintf(stderr, "\n");
  return o;
}

mintime::Problem<mintime::plants::Servo> servo_euler_uniform(int nodes) {
  auto p = mintime::plants::servo_problem(0.0, 2.0, nodes - 1);
  p.grid = Grid::Uniform;
  p.integrator = mintime::Integrator::Euler;
  p.substeps = 1;
  return p;
}

/// A scaling table: per size up to `max_nodes`, cold solves with each solver (the native one
/// `repeats_at(nodes)` times, Ipopt as often up to 1000 nodes and once above), their medians,
/// statuses, iterations, optima, cost per iteration and time relative to the first size;
/// `extra(row, native, ipopt, nodes)` adds a table's own figures.
template <class Plant, class MakeProblem, class RepeatsAt, class Extra>
bench::Json scaling_table(std::initializer_list<int> sizes, int max_nodes, MakeProblem make,
                          RepeatsAt repeats_at, Extra extra) {
  bench::Json table = bench::Json::object();
  const int base_nodes = *sizes.begin();
  const std::string ratio = "_ratio_to_" + std::to_string(base_nodes) + "_nodes";
  double native_base = 0.0, ipopt_base = 0.0;
  for (int nodes : sizes) {
    if (nodes > max_nodes) continue;
    const mintime::Problem<Plant> p = make(nodes);
    const int reps = repeats_at(nodes);
    mintime::NativeSolver<Plant> native;
    mintime::IpoptSolver<Plant> ipopt;
    mintime::Solution<Plant> a, b;
    const double native_ms = cold_solves(native, p, reps, a).median();
    const double ipopt_ms = cold_solves(ipopt, p, nodes <= 1000 ? reps : 1, b).median();
    if (nodes == base_nodes) {
      native_base = native_ms;
      ipopt_base = ipopt_ms;
    }
    bench::Json o;
    o["native_ms"] = native_ms;
    o["ipopt_ms"] = ipopt_ms;
    o["speedup"] = ipopt_ms / native_ms;
    o["native_status"] = mintime::to_string(a.status);
    o["ipopt_status"] = mintime::to_string(b.status);
    o["native_iterations"] = a.iterations;
    o["ipopt_iterations"] = b.iterations;
    o["native_T"] = a.T;
    o["ipopt_T"] = b.T;
    o["native_ms_per_iteration"] = native_ms / std::max(1, a.iterations);
    o["ipopt_ms_per_iteration"] = ipopt_ms / std::max(1, b.iterations);
    extra(o, a, b, nodes);
    o["native" + ratio] = native_ms / native_base;
    o["ipopt" + ratio] = ipopt_ms / ipopt_base;
    table["nodes_" + std::to_string(nodes)] = o;
    std::fprintf(stderr,
                 "  %5d nodes: native %9.2f ms (%s, %3d it, %.3f ms/it, T %.6f, x%.1f vs %d nodes) | ipopt "
                 "%9.2f ms (%s, %3d it, %.3f ms/it, T %.6f, x%.1f) | ipopt/native x%.1f\n",
                 nodes, native_ms, mintime::to_string(a.status), a.iterations,
                 native_ms / std::max(1, a.iterations), a.T, native_ms / native_base, base_nodes, ipopt_ms,
                 mintime::to_string(b.status), b.iterations, ipopt_ms / std::max(1, b.iterations), b.T,
                 ipopt_ms / ipopt_base, ipopt_ms / native_ms);
  }
  return table;
}

/// Section 4: time per cold solve at 1000 and 10000 nodes and its ratio, native and Ipopt.
bench::Json servo_scaling(int repeats, int max_nodes) {
  std::fprintf(stderr, "scaling: servo 0 -> 2 rad, uniform grid, Euler (native / Ipopt)\n");
  return scaling_table<mintime::plants::Servo>(
      {1000, 10000}, max_nodes, servo_euler_uniform,
      [&](int nodes) { return nodes <= 1000 ? std::max(3, repeats / 4) : 3; },
      [](bench::Json&, const auto&, const auto&, int) {});
}

mintime::Problem<Rocket> euler_uniform(int nodes) {
  auto p = mintime::plants::rocket_problem(nodes - 1, Grid::Uniform);
  p.integrator = mintime::Integrator::Euler;
  p.substeps = 1;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 20, max_nodes = 10000, servo_scaling_only = 0;
  std::string out;
  if (!bench::parse(argc, argv,
                    {{"--repeats", &repeats},
                     {"--max-nodes", &max_nodes},
                     {"--servo-scaling-only", &servo_scaling_only}},
                    out))
    return 2;
  repeats = std::max(1, repeats);
  mintime::tune_allocator_for_solver();  // Ipopt's best setting; the native solver does not allocate
  if (servo_scaling_only != 0) {
    bench::Json root;
    root["benchmark"] = "native_solver";
    root["repeats"] = repeats;
    root["scaling_uniform_servo"] = servo_scaling(repeats, max_nodes);
    bench::emit(root, out);
    return 0;
  }

  std::fprintf(stderr, "Table I (Ipopt / native)\n");
  bench::Json table;
  table["rocket_dynamic_4_nodes"] =
      compare("rocket, dynamic, 4 nodes, RK5 x4", mintime::plants::rocket_problem(3), repeats);
  {
    // The former default's intervals: the same optimum at five times the integration work.
    auto rk4x50 = mintime::plants::rocket_problem(3);
    rk4x50.integrator = mintime::Integrator::RK4;
    rk4x50.substeps = 50;
    table["rocket_dynamic_4_nodes_rk4x50"] = compare("rocket, dynamic, 4 nodes, RK4 x50", rk4x50, repeats);
  }
  table["rocket_uniform_4_nodes"] =
      compare("rocket, uniform, 4 nodes, RK5 x4", mintime::plants::rocket_problem(3, Grid::Uniform), repeats);
  table["rocket_uniform_76_nodes"] = compare("rocket, uniform, 76 nodes, Euler", euler_uniform(76), repeats);
  auto vdp20 = mintime::plants::van_der_pol_problem(19, Grid::Uniform);
  vdp20.integrator = mintime::Integrator::Euler;
  vdp20.substeps = 1;
  table["van_der_pol_uniform_20_nodes"] = compare("Van der Pol, uniform, 20 nodes, Euler", vdp20, repeats);
  auto vdp5 = mintime::plants::van_der_pol_problem(4);
  vdp5.interior_checks = 9;
  table["van_der_pol_dynamic_5_nodes"] =
      compare("Van der Pol, dynamic, 5 nodes, RK4 x50, 9 checks", vdp5, repeats);
  table["servo_dynamic_4_nodes"] =
      compare("servo, dynamic, 4 nodes, RK5 x50", mintime::plants::servo_problem(0, 1, 3), repeats);

  std::fprintf(stderr, "KKT backends: one assemble + factorise + solve (median us)\n");
  bench::Json kkt = bench::Json::object();  // {} even when --max-nodes leaves out every size
  for (int nodes : {4, 100, 1000, 5000}) {
    if (nodes > max_nodes) continue;
    const int reps = nodes <= 1000 ? repeats : std::max(3, repeats / 4);
    kkt["dynamic_" + std::to_string(nodes)] = kkt_systems(mintime::plants::rocket_problem(nodes - 1), reps);
    kkt["uniform_" + std::to_string(nodes)] = kkt_systems(euler_uniform(nodes), reps);
  }
  std::fprintf(stderr, "KKT backends: whole native solves (median)\n");
  bench::Json per_backend;
  per_backend["rocket_dynamic_4_nodes"] =
      solves_per_backend("rocket, dynamic, 4 nodes", mintime::plants::rocket_problem(3), repeats);
  per_backend["rocket_uniform_1000_nodes"] =
      solves_per_backend("rocket, uniform, 1000 nodes, Euler", euler_uniform(1000), std::max(3, repeats / 4));

  std::fprintf(stderr, "scaling: rocket, uniform grid, Euler (native / Ipopt)\n");
  // Iterations differ between sizes (from 2000 nodes on, the solvers may find the chattering
  // cruise of docs/performance.md#scaling), so the cost of one iteration is reported too.
  // No plan may beat the relaxed optimum of the chattering cruise (tools/rocket_relaxed) by
  // more than forward Euler's error on these grids (the re-simulation bounds it).
  const bench::Json scaling = scaling_table<Rocket>(
      {100, 1000, 2000, 5000, 10000}, max_nodes, euler_uniform,
      [&](int nodes) {
        return nodes <= 100 ? repeats : nodes <= 1000 ? std::max(3, repeats / 4) : nodes < 10000 ? 3 : 1;
      },
      [](bench::Json& o, const mintime::Solution<Rocket>& a, const mintime::Solution<Rocket>& b, int nodes) {
        constexpr double relaxed_optimum = 7.518886, euler_margin = 1e-3;
        o["native_above_relaxed_optimum"] = a.T >= relaxed_optimum - euler_margin;
        o["ipopt_above_relaxed_optimum"] = b.T >= relaxed_optimum - euler_margin;
        o["native_us_per_node"] = 1e3 * o["native_ms"].get<double>() / nodes;
        o["ipopt_us_per_node"] = 1e3 * o["ipopt_ms"].get<double>() / nodes;
      });

  bench::Json root;
  root["benchmark"] = "native_solver";
  root["repeats"] = repeats;
  root["default_backend"] = "eigen_ldlt";
  root["table_i"] = table;
  root["kkt_systems"] = kkt;
  root["solves_per_backend"] = per_backend;
  root["scaling_uniform"] = scaling;
  root["scaling_uniform_servo"] = servo_scaling(repeats, max_nodes);
  bench::emit(root, out);
  return 0;
}
