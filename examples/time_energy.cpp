// time_energy — the time/energy Pareto front of the hybrid objective T + w·∫u² dt.
//
// A double integrator moved rest to rest over a unit distance, |u| <= 1 (plants/
// time_energy.hpp). w = 0 is the time-optimal bang-bang move (T = 2, ∫u² = 2); as w grows the
// optimum trades time for effort: the control becomes a line through zero at T/2, clipped at
// ±1 for w < 1 and inside the bounds from w = 1 on (T = (36w)^{1/4}). Every point of the
// sweep is solved on the dynamic grid and compared with that closed form (Pontryagin's
// principle, derived in docs/examples.md#time_energy); a piecewise-constant plan can only be
// worse, so the gap is the grid's.
//
//   build/examples/time_energy                       # the sweep, 21 nodes
//   build/examples/time_energy --nodes 41 --json     # one JSON object
//   build/examples/time_energy --plot /tmp/front.png # the front and three of its controls

#include <mintime/mintime.hpp>
#include <mintime/plants/time_energy.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <vector>

#include "common/flags.hpp"
#include "common/report.hpp"

namespace {

using mintime::plants::TimeEnergyPlant;

const std::vector<double> kWeights{0.0, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};
const std::vector<double> kShownControls{0.0, 0.2, 2.0};  ///< drawn in the second panel

struct Point {
  double weight;
  mintime::Solution<TimeEnergyPlant> solution;
  mintime::plants::TimeEnergyOptimum best;
};

/// The front (effort over time) with the closed form as a curve, and the controls of three
/// weights against their closed forms.
bool plot(const std::string& png, const std::vector<Point>& points, int nodes) {
  std::ostringstream gp;
  gp.precision(10);
  gp << "$front << EOD\n";
  for (double lw = -3.0; lw <= 2.0 + 1e-9; lw += 0.02) {
    const auto best = mintime::plants::time_energy_optimum(std::pow(10.0, lw));
    gp << best.T << ' ' << best.energy << '\n';
  }
  gp << "EOD\n$solved << EOD\n";
  for (const Point& p : points)
    gp << p.solution.T << ' ' << mintime::accrued_cost(p.solution) << ' ' << p.weight << '\n';
  gp << "EOD\n";
  std::string controls, closed;
  int shown = 0;
  const char* colours[] = {"#1f5fa8", "#2ca02c", "#d62728"};
  for (const Point& p : points) {
    if (std::find(kShownControls.begin(), kShownControls.end(), p.weight) == kShownControls.end()) continue;
    gp << "$u" << shown << " << EOD\n";
    double t = 0.0;
    for (int k = 0; k < p.solution.intervals(); ++k) {
      gp << t << ' ' << p.solution.u[k](0) << '\n';
      t += p.solution.dt[k];
    }
    gp << t << ' ' << p.solution.u.back()(0) << "\nEOD\n$c" << shown << " << EOD\n";
    for (int i = 0; i <= 400; ++i) {
      const double ti = p.best.T * i / 400.0;
      gp << ti << ' ' << p.best.control(ti) << '\n';
    }
    gp << "EOD\n";
    const std::string colour = colours[shown % 3];
    controls += examples::format("%s$u%d with steps lw 2 lc rgb '%s' title 'w = %g, %d nodes', ",
                                 controls.empty() ? "" : "", shown, colour.c_str(), p.weight, nodes);
    closed += examples::format("$c%d with lines dt 2 lw 1.5 lc rgb '%s' notitle, ", shown, colour.c_str());
    ++shown;
  }
  gp << "set terminal pngcairo size 900,800 enhanced font 'Sans,9'\nset output '" << png << "'\n"
     << "set multiplot layout 2,1 title 'Time/energy front of T + w ∫u^2 dt (double integrator, 0 to 1 at "
        "rest, |u| <= 1)' "
        "font 'Sans,11'\nset grid\n"
     << "set title 'Pareto front: the closed form (line) and the solves on the dynamic grid (points, "
        "labelled w)'\n"
     << "set xlabel 'T [s]'\nset ylabel '∫u^2 dt'\nset key top right\n"
     << "plot $front with lines lw 2 lc rgb 'gray50' title 'closed form (Pontryagin)', "
        "$solved using 1:2 with points pt 7 ps 1.2 lc rgb '#d62728' title 'mintime', "
        "$solved using 1:2:(sprintf('%g', $3)) with labels offset 2.2,0.6 font 'Sans,8' notitle\n"
     << "set title 'controls: piecewise constant (solid) against the closed form (dashed)'\n"
     << "set xlabel 't [s]'\nset ylabel 'u'\nset yrange [-1.15:1.15]\nset key bottom left\n"
     << "plot " << controls << closed
     << "1 with lines dt 3 lc rgb 'gray40' notitle, -1 with lines dt 3 lc rgb 'gray40' notitle\n"
     << "unset multiplot\n";
  return examples::detail::run_gnuplot("time_energy", png, gp.str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Time/energy Pareto front of T + w·∫u² dt for a double integrator.", "time_energy"};
  examples::Flags flags;
  examples::add_solver_and_output_flags(app, flags);
  int nodes = 21;
  app.add_option("--nodes", nodes, "shooting nodes of every solve (default 21)")->check(CLI::Range(2, 400));
  app.footer(
      "exit status: 0 every point solved and verified, 1 otherwise or a file could not be written, 2 bad "
      "arguments");
  examples::parse(app, argc, argv);
  mintime::tune_allocator_for_solver();

  mintime::Solver<TimeEnergyPlant> solver(flags.solver);
  std::vector<Point> points;
  bool all_solved = true;
  examples::Json front = examples::Json::array();
  for (double w : kWeights) {
    Point p{w, solver.solve(mintime::plants::time_energy_problem(w, nodes - 1)),
            mintime::plants::time_energy_optimum(w)};
    const bool solved = mintime::is_success(p.solution.status) && p.solution.verification.passed;
    all_solved = all_solved && solved;
    const double energy = mintime::accrued_cost(p.solution);
    front.push_back({{"weight", w},
                     {"status", mintime::to_string(p.solution.status)},
                     {"verified", p.solution.verification.passed},
                     {"T", p.solution.T},
                     {"energy", energy},
                     {"cost", p.solution.cost},
                     {"T_closed_form", p.best.T},
                     {"energy_closed_form", p.best.energy},
                     {"cost_closed_form", p.best.cost(w)},
                     {"cost_relative_gap", (p.solution.cost - p.best.cost(w)) / p.best.cost(w)},
                     {"iterations", p.solution.iterations},
                     {"solve_ms", p.solution.solve_ms}});
    points.push_back(std::move(p));
  }

  if (flags.json) {
    std::cout << examples::Json{{"example", "time_energy"},
                                {"solver", mintime::to_string(flags.solver.backend)},
                                {"grid", "dynamic"},
                                {"nodes", nodes},
                                {"success", all_solved},
                                {"front", front}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "Time/energy front of T + w·∫u² dt: double integrator, 0 to 1 at rest, |u| <= 1\n"
              << examples::describe_setup(mintime::plants::time_energy_problem(1.0, nodes - 1), flags.solver)
              << "\n\n"
              << examples::format("  %6s  %-17s %9s %9s %9s   %9s %9s %9s   %9s %5s %8s\n", "w", "status",
                                  "T [s]", "∫u² dt", "cost", "T*", "∫u²*", "cost*", "gap", "iter", "ms");
    for (const Point& p : points)
      std::cout << examples::format(
          "  %6.2f  %-17s %9.5f %9.5f %9.5f   %9.5f %9.5f %9.5f   %9.2e %5d %8.2f\n", p.weight,
          mintime::to_string(p.solution.status), p.solution.T, mintime::accrued_cost(p.solution),
          p.solution.cost, p.best.T, p.best.energy, p.best.cost(p.weight),
          (p.solution.cost - p.best.cost(p.weight)) / p.best.cost(p.weight), p.solution.iterations,
          p.solution.solve_ms);
    std::cout
        << "\n* closed form (Pontryagin: a clipped line through zero at T/2); gap = relative excess of the "
           "piecewise-constant plan's cost\n";
  }
  bool plotted = true;
  if (!flags.plot_file.empty()) {
    plotted = plot(flags.plot_file, points, nodes);
    if (plotted) (flags.json ? std::cerr : std::cout) << "plot written to " << flags.plot_file << "\n";
  }
  return all_solved && plotted ? 0 : 1;
}
