// obstacle — a planar vehicle past a disc, both limits as path constraints.
//
// x' = u, the vehicle sets its velocity, at most unit speed in any direction (u_x² + u_y² <= 1,
// a path constraint in u) and keeps out of the unit disc centred at (0, -0.2) (a path
// constraint in x), from (-3, 0) to (3, 0) (plants/constrained_plants.hpp). At unit speed the
// time is the path length, so the optimum is the Euclidean shortest path around the disc: the
// tangent from the start, the arc over the top (the shorter side, as the disc sits below the
// line), the tangent to the target:
//   T* = 2·sqrt(d² - 1) + (π - 2·atan(0.2/3) - 2·acos(1/d)),  d = sqrt(3² + 0.2²),
// = 6.2159503 s. On the arc the direction turns continuously, so a piecewise-constant plan is
// slower, and between the check points a straight piece cuts a chord into the disc: the example
// re-simulates the clearance finely and reports its minimum.
//
//   build/examples/obstacle                    # 9 nodes
//   build/examples/obstacle --nodes 13 --json
//   build/examples/obstacle --plot /tmp/obstacle.png

#include <mintime/mintime.hpp>
#include <mintime/plants/constrained_plants.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>

#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::plants::PlanarVehicle;

const examples::ExampleInfo info{
    "obstacle",
    "Planar vehicle past a disc",
    {{"x", "x", "x"}, {"y", "y", "y"}},
    {{"ux", "u_x", "velocity x"}, {"uy", "u_y", "velocity y"}},
    -1,
    {{"speed2", "|u|^2", "squared speed (<= 1)"},
     {"distance2", "|x - c|^2", "squared distance to the disc's centre (>= 1)"}}};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{info.title + ": time-optimal path from (-3, 0) to (3, 0).", info.program};
  examples::Flags flags;
  examples::add_solver_and_output_flags(app, flags);
  int nodes = 9;
  app.add_option("--nodes", nodes, "shooting nodes (default 9)")->check(CLI::Range(2, 200));
  app.footer("exit status: 0 solved, 1 not solved or a file could not be written, 2 bad arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();

  const mintime::Problem<PlanarVehicle> problem = mintime::plants::obstacle_problem(nodes - 1);
  const PlanarVehicle& car = problem.plant;
  const double d = std::hypot(problem.start[0] - car.obstacle_x, problem.start[1] - car.obstacle_y);
  const double t_star = 2.0 * std::sqrt(d * d - 1.0) +
                        (M_PI - 2.0 * std::atan2(-car.obstacle_y, 3.0) - 2.0 * std::acos(1.0 / d));
  const mintime::Solution<PlanarVehicle> solution =
      mintime::Solver<PlanarVehicle>(flags.solver).solve(problem);

  // The clearance |x - c| - 1 along the plan, 1000 exact steps per interval (x' = u is linear).
  double clearance = mintime::infinity;
  mintime::StateOf<PlanarVehicle> x = problem.start;
  for (std::size_t k = 0; k < solution.u.size(); ++k)
    for (int j = 0; j < 1000; ++j) {
      x += solution.u[k] * solution.dt[k] / 1000.0;
      clearance = std::min(clearance, std::hypot(x[0] - car.obstacle_x, x[1] - car.obstacle_y) - 1.0);
    }
  if (!flags.json)
    std::cout << examples::format(
        "T* = %.7f s (tangent, arc over the top, tangent at unit speed); T - T* = %.3e s\n"
        "smallest clearance on the re-simulated path: %.2e (negative: a chord between check points)\n\n",
        t_star, solution.T - t_star, clearance);
  const examples::Json extra{
      {"T_star", t_star}, {"T_relative_error", (solution.T - t_star) / t_star}, {"min_clearance", clearance}};
  return examples::report(info, flags, problem, solution,
                          static_cast<const mintime::MultiStageResult<PlanarVehicle>*>(nullptr), extra);
}
