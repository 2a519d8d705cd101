#pragma once
// examples/common/cli.hpp — the tiny command-line parser shared by the examples.
//
//   const examples::Settings settings = examples::parse_cli(argc, argv, info);  // may exit
//   auto problem = mintime::plants::rocket_problem();
//   examples::apply(settings, problem);
//
// Every discretisation flag the user leaves out is taken from the defaults of the chosen
// grid, so `--grid uniform` alone switches to the paper's uniform reference setting.
// `--help` prints the usage on stdout and exits 0; any error prints a message and the
// usage on stderr and exits 2.

#include <charconv>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include "example_info.hpp"

namespace examples {

/// The fully resolved choices of one run.
struct Settings {
  mintime::Grid grid = mintime::Grid::Dynamic;
  int nodes = 4;  ///< shooting nodes; intervals = nodes - 1
  mintime::Integrator integrator = mintime::Integrator::RK4;
  int substeps = 50;
  int checks = 0;
  mintime::Derivatives derivatives = mintime::Derivatives::Exact;
  bool json = false;
  std::string plot_file;  ///< empty: no figure

  int intervals() const { return nodes - 1; }
};

/// Copies the discretisation choices into a problem (the plant's bounds stay untouched).
template <class Plant>
void apply(const Settings& settings, mintime::Problem<Plant>& problem) {
  problem.grid = settings.grid;
  problem.intervals = settings.intervals();
  problem.integrator = settings.integrator;
  problem.substeps = settings.substeps;
  problem.interior_checks = settings.checks;
}

namespace detail {

inline std::string describe_defaults(const GridDefaults& d) {
  std::ostringstream out;
  out << d.nodes << " nodes, " << mintime::to_string(d.integrator) << ", " << d.substeps << " substeps, "
      << d.checks << " interior checks";
  return out.str();
}

inline std::string usage(const ExampleInfo& info) {
  std::ostringstream out;
  out << "usage: " << info.program << " [options]\n"
      << info.title << ": time-optimal transition solved with Ipopt.\n\n"
      << "options:\n"
      << "  --grid dynamic|uniform   shooting grid (default: dynamic)\n"
      << "  --nodes N                number of shooting nodes, N >= 2 (intervals = N-1)\n"
      << "  --integrator euler|rk4|rk5\n"
      << "  --substeps M             integrator steps per interval, M >= 1\n"
      << "  --checks C               interior state-bound checks per interval, C >= 0;\n"
      << "                           C+1 must divide M\n"
      << "  --derivatives exact|finite-difference|lbfgs   (default: exact)\n"
      << "  --json                   print only one JSON object on stdout\n"
      << "  --plot FILE.png          draw states and controls with gnuplot\n"
      << "  --help                   show this text\n\n"
      << "defaults for --nodes/--integrator/--substeps/--checks depend on the grid\n"
      << "(flags given explicitly always win):\n"
      << "  dynamic: " << describe_defaults(info.dynamic_defaults) << "\n"
      << "  uniform: " << describe_defaults(info.uniform_defaults) << " (the paper's reference)\n\n"
      << "exit status: 0 solved, 1 not solved or plot failed, 2 bad arguments\n";
  return out.str();
}

[[noreturn]] inline void fail(const ExampleInfo& info, const std::string& message) {
  std::cerr << info.program << ": error: " << message << "\n\n" << usage(info);
  std::exit(2);
}

/// Parses a whole decimal integer >= `min`; anything else (e.g. "3x", "", "1e3") is rejected.
inline int parse_int(const ExampleInfo& info, const std::string& flag, const std::string& text, int min) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty())
    fail(info, flag + " expects an integer, got '" + text + "'");
  if (value < min) fail(info, flag + " must be >= " + std::to_string(min) + ", got " + text);
  return value;
}

/// Flags as typed, before the grid's defaults fill the gaps.
struct RawArguments {
  mintime::Grid grid = mintime::Grid::Dynamic;
  std::optional<int> nodes, substeps, checks;
  std::optional<mintime::Integrator> integrator;
  mintime::Derivatives derivatives = mintime::Derivatives::Exact;
  bool json = false;
  std::string plot_file;
};

inline bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

/// Applies one flag that takes a value.
inline void set_option(const ExampleInfo& info, RawArguments& raw, const std::string& flag, const std::string& value) {
  const auto bad = [&](const char* choices) { fail(info, "bad value '" + value + "' for " + flag + " (expected " + choices + ")"); };
  if (flag == "--grid") {
    if (!mintime::parse_grid(value, raw.grid)) bad("dynamic or uniform");
  } else if (flag == "--integrator") {
    mintime::Integrator method{};
    if (!mintime::parse_integrator(value, method)) bad("euler, rk4 or rk5");
    raw.integrator = method;
  } else if (flag == "--derivatives") {
    if (!mintime::parse_derivatives(value, raw.derivatives)) bad("exact, finite-difference or lbfgs");
  } else if (flag == "--nodes") {
    raw.nodes = parse_int(info, flag, value, 2);
  } else if (flag == "--substeps") {
    raw.substeps = parse_int(info, flag, value, 1);
  } else if (flag == "--checks") {
    raw.checks = parse_int(info, flag, value, 0);
  } else if (flag == "--plot") {
    // The figure is always rendered with the pngcairo terminal.
    if (!ends_with(value, ".png")) fail(info, "--plot expects a file name ending in .png, got '" + value + "'");
    raw.plot_file = value;
  }
}

inline bool takes_value(const std::string& flag) {
  return flag == "--grid" || flag == "--nodes" || flag == "--integrator" || flag == "--substeps" ||
         flag == "--checks" || flag == "--derivatives" || flag == "--plot";
}

inline Settings resolve(const ExampleInfo& info, const RawArguments& raw) {
  const GridDefaults& d = raw.grid == mintime::Grid::Uniform ? info.uniform_defaults : info.dynamic_defaults;
  Settings s;
  s.grid = raw.grid;
  s.nodes = raw.nodes.value_or(d.nodes);
  s.integrator = raw.integrator.value_or(d.integrator);
  s.substeps = raw.substeps.value_or(d.substeps);
  s.checks = raw.checks.value_or(d.checks);
  s.derivatives = raw.derivatives;
  s.json = raw.json;
  s.plot_file = raw.plot_file;
  return s;
}

}  // namespace detail

/// Parses `argv` ("--flag value" or "--flag=value"); exits on --help (0) or on errors (2).
inline Settings parse_cli(int argc, char** argv, const ExampleInfo& info) {
  detail::RawArguments raw;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag.resize(eq);
    }
    if (flag == "--help" || flag == "-h") {
      std::cout << detail::usage(info);
      std::exit(0);
    } else if (flag == "--json") {
      if (value) detail::fail(info, "--json takes no value");
      raw.json = true;
    } else if (detail::takes_value(flag)) {
      if (!value) {
        if (i + 1 >= argc) detail::fail(info, flag + " needs a value");
        value = argv[++i];
      }
      detail::set_option(info, raw, flag, *value);
    } else {
      detail::fail(info, "unknown argument '" + std::string(argv[i]) + "'");
    }
  }
  return detail::resolve(info, raw);
}

}  // namespace examples
