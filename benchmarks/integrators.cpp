// benchmarks/integrators — accuracy against cost of the interval integration, per plant.
//
//   build/benchmarks/integrators [--repeats N] [--out FILE.json]
//
// The cost of a native solve is mostly the integration of its intervals (sub-steps x stages
// plant evaluations with derivatives), so the integrator and its sub-step count are the lever.
// For the paper's three plants and the DC motor (a path constraint), each on its reference
// grid, every (integrator, sub-steps) pair is solved cold on the native solver: median wall
// time, iterations, T, |T - T_ref| against the same grid integrated with RK5 x 400 (the
// integration error's effect on the optimum), and whether the independent verification
// (RK4 at >= 40 steps per interval, target 1e-3, bounds 1e-4) passes. Reported per plant:
// the cheapest pair that passes the verification with |T - T_ref| <= 1e-4·T, beside the
// problem's default. The servo's controller model is swept on every move of the closed loop
// of Section III-C as well (0 -> 2, 2 -> -1, -1 -> 3, 3 -> 0.5 rad): a model serves the loop
// only if it is accurate on all of them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace {

using mintime::Integrator;

struct Setting {
  Integrator integrator;
  int substeps;
};

template <class Plant>
bench::Json sweep(const char* name, const mintime::Problem<Plant>& base, int repeats) {
  mintime::NativeSolver<Plant> solver;
  mintime::Problem<Plant> reference = base;
  reference.integrator = Integrator::RK5;
  reference.substeps = 400;
  const auto truth = solver.solve(reference);
  const double t_ref = truth.T;
  std::fprintf(stderr, "%s: default %s x %d, reference RK5 x 400: T_ref %.10f (%s)\n", name,
               mintime::to_string(base.integrator), base.substeps, t_ref, mintime::to_string(truth.status));
  const int step = base.interior_checks + 1;  // sub-steps must be a multiple of it
  std::vector<Setting> settings;
  for (Integrator method : {Integrator::Euler, Integrator::RK4, Integrator::RK5})
    for (int substeps : {1, 2, 5, 10, 20, 50, 100, 200})
      if (substeps % step == 0 && (method != Integrator::Euler || substeps >= 10))
        settings.push_back({method, substeps});
  // The default is swept even where its sub-step count is not one of the above (rocket: RK5 x 4).
  if (std::none_of(settings.begin(), settings.end(), [&](const Setting& s) {
        return s.integrator == base.integrator && s.substeps == base.substeps;
      }))
    settings.push_back({base.integrator, base.substeps});
  bench::Json rows = bench::Json::array();
  double cheapest_ms = mintime::infinity, default_ms = 0.0;
  std::string cheapest = "none";
  for (const Setting& s : settings) {
    mintime::Problem<Plant> p = base;
    p.integrator = s.integrator;
    p.substeps = s.substeps;
    bench::Samples ms;
    mintime::Solution<Plant> sol;
    for (int r = 0; r < repeats; ++r) {
      sol = solver.solve(p);
      ms.add(sol.solve_ms);
    }
    const double error = std::abs(sol.T - t_ref);
    const bool accurate = mintime::is_success(sol.status) && error <= 1e-4 * t_ref;
    const bool is_default = s.integrator == base.integrator && s.substeps == base.substeps;
    if (is_default) default_ms = ms.median();
    if (accurate && ms.median() < cheapest_ms) {
      cheapest_ms = ms.median();
      cheapest = std::string(mintime::to_string(s.integrator)) + " x " + std::to_string(s.substeps);
    }
    std::fprintf(stderr,
                 "  %-5s x %3d  %-17s %3d it  %8.3f ms  T %.8f  |T - T_ref| %.2e  verification %s%s\n",
                 mintime::to_string(s.integrator), s.substeps, mintime::to_string(sol.status), sol.iterations,
                 ms.median(), sol.T, error, sol.verification.passed ? "passed" : "FAILED",
                 is_default ? "  (default)" : "");
    rows.push_back({{"integrator", mintime::to_string(s.integrator)},
                    {"substeps", s.substeps},
                    {"status", mintime::to_string(sol.status)},
                    {"iterations", sol.iterations},
                    {"solve_ms", ms.json()},
                    {"T", sol.T},
                    {"T_error", error},
                    {"verified", sol.verification.passed},
                    {"target_error", sol.verification.target_error},
                    {"bound_violation", sol.verification.bound_violation},
                    {"accurate", accurate},
                    {"default", is_default}});
  }
  std::fprintf(stderr, "  cheapest within 1e-4 of T_ref and verified: %s, %.3f ms (default %.3f ms)\n",
               cheapest.c_str(), cheapest_ms, default_ms);
  return {
      {"default", std::string(mintime::to_string(base.integrator)) + " x " + std::to_string(base.substeps)},
      {"T_reference", t_ref},
      {"cheapest_accurate", cheapest},
      {"cheapest_accurate_ms", cheapest_ms},
      {"default_ms", default_ms},
      {"settings", rows}};
}

/// The cheapest setting accurate (verified, within 1e-4·T) in every one of `sweeps`, by the
/// sum of its median solve times; "none" if no setting is.
bench::Json cheapest_in_all(const std::vector<bench::Json>& sweeps) {
  std::string best = "none";
  double best_ms = mintime::infinity;
  const bench::Json& first = sweeps.front()["settings"];
  for (std::size_t k = 0; k < first.size(); ++k) {
    bool accurate = true;
    double ms = 0.0;
    for (const bench::Json& sw : sweeps) {
      const bench::Json& row = sw["settings"][k];
      accurate = accurate && row["accurate"].get<bool>();
      ms += row["solve_ms"]["median"].get<double>();
    }
    if (accurate && ms < best_ms) {
      best_ms = ms;
      best =
          first[k]["integrator"].get<std::string>() + " x " + std::to_string(first[k]["substeps"].get<int>());
    }
  }
  std::fprintf(
      stderr,
      "servo model, every move of the loop: cheapest accurate and verified on all: %s (%.3f ms summed)\n",
      best.c_str(), best_ms);
  return {{"cheapest_accurate_on_every_move", best}, {"summed_ms", best_ms}};
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::string out;
  if (!bench::parse(argc, argv, {{"--repeats", &repeats}}, out)) return 2;
  repeats = std::max(1, repeats);
  mintime::tune_allocator_for_solver();
  bench::Json root;
  root["benchmark"] = "integrators";
  root["repeats"] = repeats;
  root["rocket_dynamic_4_nodes"] =
      sweep("rocket, dynamic, 4 nodes", mintime::plants::rocket_problem(3), repeats);
  root["van_der_pol_dynamic_5_nodes"] =
      sweep("Van der Pol, dynamic, 5 nodes, 9 checks", mintime::plants::van_der_pol_problem(4), repeats);
  root["servo_dynamic_4_nodes"] = sweep("servo, dynamic, 4 nodes (controller model)",
                                        mintime::plants::servo_controller_problem(), repeats);
  std::vector<bench::Json> moves;
  bench::Json loop = bench::Json::object();
  double from = 0.0;  // the loop starts at rest at 0 rad
  for (const double to : mintime::plants::servo_set_points()) {
    mintime::Problem<mintime::plants::Servo> p = mintime::plants::servo_controller_problem();
    p.start << from, 0.0;
    p.target << to, 0.0;
    char name[96], key[48];
    std::snprintf(name, sizeof name, "servo controller model, %g -> %g rad", from, to);
    std::snprintf(key, sizeof key, "from_%g_to_%g", from, to);
    moves.push_back(sweep(name, p, repeats));
    loop[key] = moves.back();
    from = to;
  }
  loop["summary"] = cheapest_in_all(moves);
  root["servo_loop_moves"] = loop;
  root["dc_motor_dynamic_13_nodes"] =
      sweep("DC motor, dynamic, 13 nodes, 4 checks", mintime::plants::dc_motor_problem(12), repeats);
  bench::emit(root, out);
  return 0;
}
