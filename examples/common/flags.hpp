#pragma once
// examples/common/flags.hpp — the command-line flags the examples share, declared with CLI11.
//
//   examples::Flags flags;
//   CLI::App app{"Free-space rocket (Section III-A)", "rocket"};
//   examples::add_problem_flags(app, flags, "4 nodes, RK4 x 20, 10 Hz, 9 s");
//   examples::parse(app, argc, argv);  // --help: usage, exit 0; a bad argument: why, exit 2
//
// Discretisation flags left out stay unset: each example fills in its grid's defaults.

#include <mintime/mintime.hpp>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace examples {

enum class Mode { Solve, MultiStage, SingleStage, ClosedLoop };

struct Flags {
  Mode mode = Mode::Solve;
  mintime::Grid grid = mintime::Grid::Dynamic;
  std::optional<int> nodes, substeps, checks;
  std::optional<mintime::Integrator> integrator;
  mintime::SolverOptions solver;  ///< backend, derivatives and threads set from the flags
  bool json = false;              ///< one JSON object on stdout instead of the summary
  std::string plot_file;          ///< empty: no figure
  std::string csv_file;           ///< closed loop only: the simulation log (empty: none)
};

/// Accepts the library's names of `values` (mintime::to_string) and nothing else.
template <class Enum>
CLI::Validator one_of(std::vector<Enum> values) {
  std::string names;
  for (const Enum v : values) names += (names.empty() ? "" : "|") + std::string(mintime::to_string(v));
  return CLI::Validator(
      [values, names](std::string& text) {
        for (const Enum v : values)
          if (text == mintime::to_string(v)) {
            text = std::to_string(static_cast<int>(v));  // CLI11 reads an enum as its underlying integer
            return std::string();
          }
        return "expected " + names + ", got '" + text + "'";
      },
      names);
}

/// Output file names: gnuplot always renders --plot with its pngcairo terminal.
inline CLI::Validator ending_in(const std::string& extension) {
  return CLI::Validator(
      [extension](std::string& name) {
        const bool ok = name.size() > extension.size() &&
                        name.compare(name.size() - extension.size(), extension.size(), extension) == 0;
        return ok ? std::string() : "expected a file name ending in " + extension + ", got '" + name + "'";
      },
      "");
}

/// --solver, --threads, --json, --plot and --csv. Returns --csv, which only a closed loop writes.
inline CLI::Option* add_solver_and_output_flags(CLI::App& app, Flags& flags) {
  using mintime::SolverBackend;
  app.add_option("--solver", flags.solver.backend,
                 "NLP solver: Ipopt + MUMPS, or the library's interior point on SuiteSparse/Eigen KKT "
                 "factorisations (default: ipopt where built in, else native)")
      ->transform(one_of<SolverBackend>({SolverBackend::Ipopt, SolverBackend::Native}));
  app.add_option("--threads", flags.solver.threads, "threads that integrate the intervals (default: 1)")
      ->type_name("T")
      ->check(CLI::Range(1, 1024));
  app.add_flag("--json", flags.json, "print only one JSON object on stdout");
  app.add_option("--plot", flags.plot_file, "draw states and controls with gnuplot")
      ->type_name("FILE.png")
      ->check(ending_in(".png"));
  return app.add_option("--csv", flags.csv_file, "write the closed-loop simulation log")
      ->type_name("FILE.csv")
      ->check(ending_in(".csv"));
}

/// The flags of an example with a problem to solve open loop (rocket, van_der_pol).
inline void add_problem_flags(CLI::App& app, Flags& flags, const std::string& closed_loop_setup) {
  using mintime::Integrator;
  const std::vector<CLI::Option*> discretisation{
      app.add_option("--grid", flags.grid, "shooting grid (default: dynamic)")
          ->transform(one_of<mintime::Grid>({mintime::Grid::Dynamic, mintime::Grid::Uniform})),
      app.add_option("--nodes", flags.nodes, "shooting nodes (intervals = N-1)")
          ->type_name("N")
          ->check(CLI::Range(2, 100000)),
      app.add_option("--integrator", flags.integrator, "integration scheme of the intervals")
          ->transform(one_of<Integrator>({Integrator::Euler, Integrator::RK4, Integrator::RK5})),
      app.add_option("--substeps", flags.substeps, "integrator steps per interval")
          ->type_name("M")
          ->check(CLI::Range(1, 100000)),
      app.add_option("--checks", flags.checks, "interior state-bound checks per interval; C+1 must divide M")
          ->type_name("C")
          ->check(CLI::Range(0, 100000))};
  using mintime::Derivatives;
  app.add_option("--derivatives", flags.solver.derivatives, "(default: exact)")
      ->transform(one_of<Derivatives>(
          {Derivatives::Exact, Derivatives::FiniteDifference, Derivatives::LimitedMemory}));
  CLI::Option* csv = add_solver_and_output_flags(app, flags);
  const auto mode = [&](const std::string& name, Mode value, const std::string& help) {
    return app.add_flag_callback(
        name, [&flags, value] { flags.mode = value; }, help);
  };
  CLI::Option* multi = mode("--multi-stage", Mode::MultiStage,
                            "reduce the requested grid with the paper's multi-stage procedure "
                            "(MULTISTAGESTEP until n stops changing)");
  CLI::Option* single = mode("--single-stage", Mode::SingleStage,
                             "merge every redundant interval after one solve, then verify the reduced grid "
                             "with one more solve");
  CLI::Option* closed = mode("--closed-loop", Mode::ClosedLoop,
                             "time-optimal feedback on a simulated plant: " + closed_loop_setup +
                                 " (a fixed setup: the discretisation flags do not apply)");
  multi->excludes(single)->excludes(closed);
  single->excludes(closed);
  for (CLI::Option* option : discretisation) closed->excludes(option);
  csv->needs(closed);
  app.callback([&flags] {
    if (flags.solver.backend == mintime::SolverBackend::Native &&
        flags.solver.derivatives == Derivatives::LimitedMemory)
      throw CLI::ValidationError("--derivatives",
                                 "--solver native needs second derivatives (exact or finite-difference)");
  });
}

/// Parses argv, or exits: 0 after printing the usage for --help, 2 after saying what is wrong.
inline void parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    std::exit(app.exit(error) == 0 ? 0 : 2);
  }
}

}  // namespace examples
