// van_der_pol — the Van der Pol oscillator of the paper, Section III-B (Figure 2).
//
// Drives x'' + (x^2 - 1) x' + x = u from [0, 0] to [1, 0] in minimum time with |u| <= 1 and
// |x'| <= 0.8. While the velocity bound is active the optimal control is not constant
// (u = x), so the dynamic grid checks the bound at interior points of every interval
// (the paper's Remark 1, default 9 checks) and reaches T close to the uniform 20-node
// reference (paper: 1.8093 s dynamic vs 1.8087 s uniform) with only 5 nodes.
//
//   build/examples/van_der_pol                  # dynamic grid, 5 nodes, RK4 x 50, 9 checks
//   build/examples/van_der_pol --grid uniform   # 20 nodes, Euler, 1 substep, no checks
//   build/examples/van_der_pol --json | python3 -m json.tool
//   build/examples/van_der_pol --plot /tmp/vdp.png

#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>

#include <iostream>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "common/report.hpp"

namespace {

using mintime::plants::VanDerPol;

examples::ExampleInfo van_der_pol_info() {
  examples::ExampleInfo info;
  info.program = "van_der_pol";
  info.title = "Van der Pol oscillator (Section III-B)";
  // substeps must be a multiple of checks + 1: 50 RK4 steps split into 10 segments.
  info.dynamic_defaults = {5, mintime::Integrator::RK4, 50, 9};
  info.uniform_defaults = {20, mintime::Integrator::Euler, 1, 0};  // the paper's reference, T = 1.8087 s
  // The oscillator is dimensionless apart from time, hence the units.
  info.states = {{"x", "x [-]", "position"}, {"x'", "x' [1/s]", "velocity"}};
  info.controls = {{"u", "u [1/s^2]", "forcing"}};
  return info;
}

}  // namespace

int main(int argc, char** argv) {
  const examples::ExampleInfo info = van_der_pol_info();
  const examples::Settings settings = examples::parse_cli(argc, argv, info);

  mintime::Problem<VanDerPol> problem = mintime::plants::van_der_pol_problem();  // the paper's bounds, start, target
  examples::apply(settings, problem);

  mintime::IpoptOptions options;
  options.derivatives = settings.derivatives;
  // An invalid combination (e.g. --substeps 7 --checks 2) comes back as Status::InvalidProblem
  // with the reason in solution.message, which the summary and the JSON both show.
  const mintime::Solution<VanDerPol> solution = mintime::IpoptSolver<VanDerPol>(options).solve(problem);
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
