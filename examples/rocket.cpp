// rocket — the free-space rocket of the paper, Section III-A (Figure 1).
//
// Moves the rocket from rest at s = 0 (mass 1) to rest at s = 10 in minimum time, with
// |u| <= 1, -0.5 <= v <= 1.7 and m >= 0; the final mass is free. On the dynamic grid four
// shooting nodes (three control interventions: accelerate, cruise on the velocity bound,
// brake) already give the time-optimal sequence; the paper's uniform-grid reference needs
// 76 nodes of 0.1 s with forward Euler.
//
//   build/examples/rocket                       # dynamic grid, 4 nodes, RK4 x 50
//   build/examples/rocket --grid uniform        # 76 nodes, Euler, 1 substep
//   build/examples/rocket --json | python3 -m json.tool
//   build/examples/rocket --plot /tmp/rocket.png

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <iostream>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "common/report.hpp"

namespace {

using mintime::plants::Rocket;

examples::ExampleInfo rocket_info() {
  examples::ExampleInfo info;
  info.program = "rocket";
  info.title = "Free-space rocket (Section III-A)";
  info.dynamic_defaults = {4, mintime::Integrator::RK4, 50, 0};
  info.uniform_defaults = {76, mintime::Integrator::Euler, 1, 0};  // the paper's 0.1 s Euler reference
  info.states = {{"s", "s [m]", "distance"}, {"v", "v [m/s]", "velocity"}, {"m", "m [kg]", "mass"}};
  info.controls = {{"u", "u [N]", "thrust"}};
  return info;
}

}  // namespace

int main(int argc, char** argv) {
  const examples::ExampleInfo info = rocket_info();
  const examples::Settings settings = examples::parse_cli(argc, argv, info);

  mintime::Problem<Rocket> problem = mintime::plants::rocket_problem();  // the paper's bounds, start, target
  examples::apply(settings, problem);

  mintime::IpoptOptions options;
  options.derivatives = settings.derivatives;
  const mintime::Solution<Rocket> solution = mintime::IpoptSolver<Rocket>(options).solve(problem);
  // Re-simulating with a much finer integrator checks the plan independently of the solver.
  const mintime::ResimulationReport check = mintime::resimulate(problem, solution);

  if (settings.json)
    std::cout << examples::solution_json(info, settings, problem, solution, check).str() << "\n";
  else
    examples::print_summary(std::cout, info, settings, problem, solution, check);

  bool plotted = true;
  if (!settings.plot_file.empty()) {
    plotted = examples::plot_solution(settings.plot_file, info, examples::figure_title(info, problem, solution),
                                      problem, solution);
    if (plotted) (settings.json ? std::cerr : std::cout) << "plot written to " << settings.plot_file << "\n";
  }
  return mintime::is_success(solution.status) && plotted ? 0 : 1;
}
