// benchmarks/digest — a fingerprint of what the solvers return, to prove a refactoring changed
// no number.
//
//   build/benchmarks/digest [--out FILE.json]
//
// Hashes (FNV-1a over the bytes) every status, iteration count, T, interval length, control,
// node and multiplier of: the paper's Table I cases, cold and warm, on both backends and in
// every derivative mode; every zoo problem cold on its minimal grid and on 10 and 20
// intervals, and its multi-stage search from 20 nodes; the stress suite's seeded problems
// (stress_problems.hpp) of the rocket, Van der Pol and the servo; and closed loops of the
// servo and the rocket whose wall-clock budgets never bind, so they repeat exactly. Timings
// are left out. Two builds that print the same digests returned the same bits.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <mintime/plants/zoo.hpp>
#include <random>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "stress_problems.hpp"

namespace {

using mintime::Derivatives;
using mintime::Grid;
using mintime::SolverBackend;

/// FNV-1a, 64 bits.
struct Digest {
  std::uint64_t h = 14695981039346656037ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void add(double v) { bytes(&v, sizeof v); }
  void add(int v) { bytes(&v, sizeof v); }
  void add(const std::vector<double>& v) {
    add(static_cast<int>(v.size()));
    for (double d : v) add(d);
  }
  template <class Plant>
  void add(const mintime::Solution<Plant>& s) {
    add(static_cast<int>(s.status));
    add(s.iterations);
    add(s.T);
    add(s.cost);
    add(s.dt);
    for (const auto& u : s.u)
      for (int i = 0; i < u.size(); ++i) add(u[i]);
    for (const auto& x : s.s)
      for (int i = 0; i < x.size(); ++i) add(x[i]);
    add(s.primal);
    add(s.constraint_multipliers);
    add(s.lower_bound_multipliers);
    add(s.upper_bound_multipliers);
    add(s.verification.passed ? 1 : 0);
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
    return text;
  }
};

std::vector<SolverBackend> backends() {
  std::vector<SolverBackend> b{SolverBackend::Native};
  if (mintime::ipopt_available()) b.push_back(SolverBackend::Ipopt);
  return b;
}

template <class Plant>
void table1_case(Digest& d, const mintime::Problem<Plant>& problem) {
  for (SolverBackend backend : backends())
    for (Derivatives mode : {Derivatives::Exact, Derivatives::FiniteDifference, Derivatives::LimitedMemory}) {
      mintime::SolverOptions options(backend);
      options.derivatives = mode;
      mintime::Solver<Plant> solver(options);
      const auto cold = solver.solve(problem);
      d.add(cold);
      if (mintime::is_success(cold.status)) d.add(solver.solve(problem, cold));
    }
}

template <class Plant>
mintime::Problem<Plant> euler(mintime::Problem<Plant> p) {
  p.integrator = mintime::Integrator::Euler;
  p.substeps = 1;
  return p;
}

std::string table1() {
  using namespace mintime::plants;
  Digest d;
  table1_case(d, rocket_problem(3, Grid::Dynamic));
  table1_case(d, rocket_problem(3, Grid::Uniform));
  table1_case(d, euler(rocket_problem(75, Grid::Uniform)));
  table1_case(d, euler(van_der_pol_problem(19, Grid::Uniform)));
  auto vdp5 = van_der_pol_problem(4, Grid::Dynamic);
  vdp5.interior_checks = 9;
  table1_case(d, vdp5);
  return d.hex();
}

std::string zoo() {
  Digest d;
  mintime::plants::for_each_zoo_problem([&](const auto& z) {
    using Plant = std::decay_t<decltype(z.problem.plant)>;
    for (SolverBackend backend : backends()) {
      mintime::Solver<Plant> solver{mintime::SolverOptions(backend)};
      for (int intervals : {z.arcs, 10, 20}) {
        auto p = z.problem;
        p.intervals = intervals;
        d.add(solver.solve(p));
      }
      auto p = z.problem;
      p.intervals = 19;
      mintime::MultiStageSolver<Plant> search{mintime::SolverOptions(backend)};
      const auto r = search.solve(p);
      d.add(r.solution);
      for (int n : r.nodes_per_stage) d.add(n);
      d.add(r.nlp_solves());
    }
  });
  return d.hex();
}

template <class Plant, class Make>
void stress_plant(Digest& d, Make make, std::mt19937& rng, int cases) {
  for (int i = 0; i < cases; ++i) {
    const auto p = make(rng);
    for (SolverBackend backend : backends()) {
      mintime::Solver<Plant> solver{mintime::SolverOptions(backend)};
      d.add(solver.solve(p));
      if (i % 5 == 0) {
        mintime::MultiStageSolver<Plant> search{mintime::SolverOptions(backend)};
        const auto r = search.solve(p);
        d.add(r.solution);
        d.add(r.nlp_solves());
      }
    }
  }
}

std::string stress() {
  using namespace mintime::plants;
  Digest d;
  std::mt19937 rng(2026);
  stress_plant<Rocket>(d, stress_problems::random_rocket, rng, 20);
  stress_plant<VanDerPol>(d, stress_problems::random_van_der_pol, rng, 20);
  stress_plant<Servo>(d, stress_problems::random_servo, rng, 20);
  return d.hex();
}

/// A closed loop whose budgets never bind: step and cold budgets of seconds, iteration caps
/// that decide instead.
template <class Plant>
void loop(Digest& d, const mintime::Problem<Plant>& problem, mintime::ControllerOptions<Plant> options,
          const std::vector<mintime::TargetCommand<Plant>>& targets, double duration, double sample_time,
          const mintime::StateOf<Plant>& noise) {
  options.budgets.step_seconds = 10.0;
  options.budgets.cold_seconds = 60.0;
  options.budgets.restart_seconds = 60.0;
  options.solver.max_wall_seconds = 60.0;
  options.sample_time = sample_time;
  mintime::Controller<Plant> controller(problem, options);
  mintime::ClosedLoopOptions<Plant> run;
  run.sample_time = sample_time;
  run.duration = duration;
  run.measurement_noise = noise;
  run.wait_for_search = true;
  const auto log = mintime::simulate_closed_loop(problem.plant, controller, problem.start, targets, run);
  for (const auto& s : log) {
    for (int i = 0; i < Plant::nx; ++i) d.add(s.x[i]);
    for (int i = 0; i < Plant::nu; ++i) d.add(s.u[i]);
    d.add(static_cast<int>(s.step.status));
    d.add(static_cast<int>(s.step.solver_status));
    d.add(s.step.iterations);
    d.add(s.step.nodes);
    d.add(s.step.T);
  }
}

std::string closed_loops() {
  using namespace mintime::plants;
  Digest d;
  const auto servo = servo_controller_problem();
  const auto points = servo_set_points();
  std::vector<mintime::TargetCommand<Servo>> servo_targets;
  for (std::size_t i = 0; i < points.size(); ++i) {
    mintime::StateOf<Servo> target;
    target << points[i], 0.0;
    servo_targets.push_back({2.0 * static_cast<double>(i), target});
  }
  mintime::StateOf<Servo> servo_noise;
  servo_noise << 1e-4, 1e-3;
  for (SolverBackend backend : backends()) {
    mintime::ControllerOptions<Servo> options(backend);
    loop(d, servo, options, servo_targets, 8.0, 0.005, servo_noise);
    options.multi_stage.every = 20;
    loop(d, servo, options, servo_targets, 8.0, 0.005, servo_noise);
  }
  mintime::ControllerOptions<Servo> rti(SolverBackend::Native);
  rti.real_time.enabled = true;
  loop(d, servo, rti, servo_targets, 8.0, 0.001, servo_noise);

  const auto rocket = rocket_controller_problem();
  mintime::StateOf<Rocket> rocket_target;
  rocket_target << 10.0, 0.0, 0.0;
  for (SolverBackend backend : backends())
    loop(d, rocket, mintime::ControllerOptions<Rocket>(backend), {{0.0, rocket_target}}, 9.0, 0.01,
         mintime::StateOf<Rocket>::Zero());
  return d.hex();
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  if (!bench::parse(argc, argv, {}, out)) return 2;
  bench::Json root;
  root["benchmark"] = "digest";
  root["table1"] = table1();
  std::fprintf(stderr, "table1       %s\n", root["table1"].get<std::string>().c_str());
  root["zoo"] = zoo();
  std::fprintf(stderr, "zoo          %s\n", root["zoo"].get<std::string>().c_str());
  root["stress"] = stress();
  std::fprintf(stderr, "stress       %s\n", root["stress"].get<std::string>().c_str());
  root["closed_loops"] = closed_loops();
  std::fprintf(stderr, "closed_loops %s\n", root["closed_loops"].get<std::string>().c_str());
  bench::emit(root, out);
  return 0;
}
