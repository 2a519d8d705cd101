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
//
// Examples with flags of their own (servo) reuse the pieces: walk_arguments() splits argv
// into flags and values, parse_int()/parse_double() validate numbers, and both report
// mistakes as ArgumentError, which fail() turns into the message + usage + exit 2.

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <iostream>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "example_info.hpp"

namespace examples {

/// What a run does with the problem the flags describe.
enum class Mode {
  Solve,        ///< one solve on the requested grid
  MultiStage,   ///< MultiStageSolver::solve from the requested grid (the paper's procedure)
  SingleStage,  ///< MultiStageSolver::reduce_at_once from the requested grid
  ClosedLoop,   ///< the Controller drives a simulated plant (fixed setup, see the usage)
};

inline const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::Solve: return "solve";
    case Mode::MultiStage: return "multi-stage";
    case Mode::SingleStage: return "single-stage";
    case Mode::ClosedLoop: return "closed-loop";
  }
  return "unknown";
}

/// A mistake on the command line; fail() reports it with the usage and exits 2.
struct ArgumentError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The fully resolved choices of one run.
struct Settings {
  mintime::Grid grid = mintime::Grid::Dynamic;
  int nodes = 4;  ///< shooting nodes; intervals = nodes - 1
  mintime::Integrator integrator = mintime::Integrator::RK4;
  int substeps = 50;
  int checks = 0;
  mintime::Derivatives derivatives = mintime::Derivatives::Exact;
  mintime::SolverBackend solver = mintime::default_backend();
  int threads = 1;        ///< evaluation threads of the NLP (SolverOptions::threads)
  bool json = false;
  std::string plot_file;  ///< empty: no figure
  Mode mode = Mode::Solve;
  std::string csv_file;   ///< closed loop only: the simulation log (empty: none)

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
      << info.title << ": time-optimal transition on a dynamic shooting grid.\n\n"
      << "options:\n"
      << "  --grid dynamic|uniform   shooting grid (default: dynamic)\n"
      << "  --nodes N                number of shooting nodes, N >= 2 (intervals = N-1)\n"
      << "  --integrator euler|rk4|rk5\n"
      << "  --substeps M             integrator steps per interval, M >= 1\n"
      << "  --checks C               interior state-bound checks per interval, C >= 0;\n"
      << "                           C+1 must divide M\n"
      << "  --derivatives exact|finite-difference|lbfgs   (default: exact)\n"
      << "  --solver ipopt|native    NLP solver: Ipopt + MUMPS, or the library's interior\n"
      << "                           point on SuiteSparse/Eigen KKT factorisations (default: ipopt\n"
      << "                           where built in, else native)\n"
      << "  --threads T              threads that integrate the intervals, T >= 1 (default: 1;\n"
      << "                           2 shortens native iterations on 2 cores)\n"
      << "  --multi-stage            reduce the grid with the paper's multi-stage procedure\n"
      << "                           (MULTISTAGESTEP until n stops changing), starting from\n"
      << "                           the requested grid\n"
      << "  --single-stage           merge every redundant interval after one solve, then\n"
      << "                           verify the reduced grid with one more solve\n";
  if (!info.closed_loop_setup.empty())
    out << "  --closed-loop            time-optimal feedback on a simulated plant:\n"
        << "                           " << info.closed_loop_setup << "\n"
        << "                           (fixed setup: the grid flags do not apply)\n"
        << "  --csv FILE.csv           closed loop only: write the simulation log\n";
  out << "  --json                   print only one JSON object on stdout\n"
      << "  --plot FILE.png          draw states and controls with gnuplot\n"
      << "  --help                   show this text\n\n"
      << "defaults for --nodes/--integrator/--substeps/--checks depend on the grid\n"
      << "(flags given explicitly always win):\n"
      << "  dynamic: " << describe_defaults(info.dynamic_defaults) << "\n"
      << "  uniform: " << describe_defaults(info.uniform_defaults) << " (the paper's reference)\n";
  if (info.multi_stage_nodes > 0)
    out << "  --multi-stage/--single-stage on the dynamic grid start from " << info.multi_stage_nodes << " nodes\n";
  out << "\nexit status: 0 solved" << (info.closed_loop_setup.empty() ? "" : " (closed loop: target reached)")
      << ", 1 not solved or a file\n"
      << "could not be written, 2 bad arguments\n";
  return out.str();
}

}  // namespace detail

/// Prints "<program>: error: <message>", a blank line and `usage` on stderr; exits 2.
[[noreturn]] inline void fail(const std::string& program, const std::string& usage, const std::string& message) {
  std::cerr << program << ": error: " << message << "\n\n" << usage;
  std::exit(2);
}

/// Parses a whole decimal integer >= `min`; anything else (e.g. "3x", "", "1e3") is rejected.
inline int parse_int(const std::string& flag, const std::string& text, int min) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) throw ArgumentError(flag + " expects an integer, got '" + text + "'");
  if (value < min) throw ArgumentError(flag + " must be >= " + std::to_string(min) + ", got " + text);
  return value;
}

/// Parses a whole finite decimal number in (lower, upper) — both bounds exclusive — such
/// as "200", "1.15" or "2e2"; "", "1.2x", "nan" and leading blanks are rejected.
inline double parse_double(const std::string& flag, const std::string& text, double lower, double upper) {
  const auto bad = [&](const std::string& why) { return ArgumentError(flag + " " + why + ", got '" + text + "'"); };
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) throw bad("expects a number");
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) throw bad("expects a number");
  if (!(value > lower && value < upper)) {
    std::ostringstream range;
    range << "must be in (" << lower << ", " << upper << ")";
    throw bad(range.str());
  }
  return value;
}

/// How many values a flag takes; Unknown makes walk_arguments() reject it.
enum class Arity { Unknown, None, Value };

/// Splits argv into flags and values ("--flag value" or "--flag=value" for flags that take
/// one) and calls handle(flag, value) for each, value "" for flags without. Throws
/// ArgumentError for unknown flags, missing values and values given to plain flags.
template <class ArityOf, class Handle>
void walk_arguments(int argc, char** argv, ArityOf arity_of, Handle handle) {
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i];
    std::optional<std::string> value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag.resize(eq);
    }
    const Arity arity = arity_of(flag);
    if (arity == Arity::Unknown) throw ArgumentError("unknown argument '" + std::string(argv[i]) + "'");
    if (arity == Arity::None && value) throw ArgumentError(flag + " takes no value");
    if (arity == Arity::Value && !value) {
      if (i + 1 >= argc) throw ArgumentError(flag + " needs a value");
      value = argv[++i];
    }
    handle(flag, value.value_or(""));
  }
}

/// Checks the file name extension of an output flag (--plot FILE.png, --csv FILE.csv).
inline std::string output_file(const std::string& flag, const std::string& value, const std::string& extension) {
  const bool ok = value.size() > extension.size() && value.compare(value.size() - extension.size(), extension.size(), extension) == 0;
  if (!ok) throw ArgumentError(flag + " expects a file name ending in " + extension + ", got '" + value + "'");
  return value;
}

namespace detail {

[[noreturn]] inline void fail(const ExampleInfo& info, const std::string& message) {
  examples::fail(info.program, usage(info), message);
}

/// Flags as typed, before the grid's defaults fill the gaps.
struct RawArguments {
  std::optional<mintime::Grid> grid;
  std::optional<int> nodes, substeps, checks;
  std::optional<mintime::Integrator> integrator;
  mintime::Derivatives derivatives = mintime::Derivatives::Exact;
  mintime::SolverBackend solver = mintime::default_backend();
  int threads = 1;
  bool json = false;
  std::string plot_file;
  std::optional<Mode> mode;
  std::string csv_file;
};

/// Applies one flag that takes a value.
inline void set_option(RawArguments& raw, const std::string& flag, const std::string& value) {
  const auto bad = [&](const char* choices) {
    throw ArgumentError("bad value '" + value + "' for " + flag + " (expected " + choices + ")");
  };
  if (flag == "--grid") {
    mintime::Grid grid{};
    if (!mintime::parse_grid(value, grid)) bad("dynamic or uniform");
    raw.grid = grid;
  } else if (flag == "--integrator") {
    mintime::Integrator method{};
    if (!mintime::parse_integrator(value, method)) bad("euler, rk4 or rk5");
    raw.integrator = method;
  } else if (flag == "--derivatives") {
    if (!mintime::parse_derivatives(value, raw.derivatives)) bad("exact, finite-difference or lbfgs");
  } else if (flag == "--solver") {
    if (value == "ipopt") raw.solver = mintime::SolverBackend::Ipopt;
    else if (value == "native") raw.solver = mintime::SolverBackend::Native;
    else bad("ipopt or native");
  } else if (flag == "--nodes") {
    raw.nodes = parse_int(flag, value, 2);
  } else if (flag == "--substeps") {
    raw.substeps = parse_int(flag, value, 1);
  } else if (flag == "--checks") {
    raw.checks = parse_int(flag, value, 0);
  } else if (flag == "--threads") {
    raw.threads = parse_int(flag, value, 1);
  } else if (flag == "--plot") {
    raw.plot_file = output_file(flag, value, ".png");  // always rendered with the pngcairo terminal
  } else if (flag == "--csv") {
    raw.csv_file = output_file(flag, value, ".csv");
  }
}

inline bool takes_value(const std::string& flag) {
  return flag == "--grid" || flag == "--nodes" || flag == "--integrator" || flag == "--substeps" ||
         flag == "--checks" || flag == "--derivatives" || flag == "--solver" || flag == "--threads" || flag == "--plot" ||
         flag == "--csv";
}

inline std::optional<Mode> mode_flag(const ExampleInfo& info, const std::string& flag) {
  if (flag == "--multi-stage") return Mode::MultiStage;
  if (flag == "--single-stage") return Mode::SingleStage;
  if (flag == "--closed-loop" && !info.closed_loop_setup.empty()) return Mode::ClosedLoop;
  return std::nullopt;
}

inline Settings resolve(const ExampleInfo& info, const RawArguments& raw) {
  const Mode mode = raw.mode.value_or(Mode::Solve);
  if (mode == Mode::ClosedLoop && (raw.grid || raw.nodes || raw.integrator || raw.substeps || raw.checks))
    throw ArgumentError("--closed-loop has a fixed setup (" + info.closed_loop_setup +
                        "); --grid, --nodes, --integrator, --substeps and --checks do not apply");
  if (mode != Mode::ClosedLoop && !raw.csv_file.empty()) throw ArgumentError("--csv needs --closed-loop");
  const mintime::Grid grid = raw.grid.value_or(mintime::Grid::Dynamic);
  const GridDefaults& d = grid == mintime::Grid::Uniform ? info.uniform_defaults : info.dynamic_defaults;
  const bool reduces = mode == Mode::MultiStage || mode == Mode::SingleStage;
  const int default_nodes = reduces && grid == mintime::Grid::Dynamic && info.multi_stage_nodes > 0 ? info.multi_stage_nodes : d.nodes;
  Settings s;
  s.grid = grid;
  s.nodes = raw.nodes.value_or(default_nodes);
  s.integrator = raw.integrator.value_or(d.integrator);
  s.substeps = raw.substeps.value_or(d.substeps);
  s.checks = raw.checks.value_or(d.checks);
  s.derivatives = raw.derivatives;
  s.solver = raw.solver;
  s.threads = raw.threads;
  if (s.solver == mintime::SolverBackend::Native && s.derivatives == mintime::Derivatives::LimitedMemory)
    throw ArgumentError("--solver native needs second derivatives (--derivatives exact or finite-difference)");
  s.json = raw.json;
  s.plot_file = raw.plot_file;
  s.mode = mode;
  s.csv_file = raw.csv_file;
  return s;
}

}  // namespace detail

/// Parses `argv` ("--flag value" or "--flag=value"); exits on --help (0) or on errors (2).
/// At most one of --multi-stage, --single-stage, --closed-loop.
inline Settings parse_cli(int argc, char** argv, const ExampleInfo& info) {
  detail::RawArguments raw;
  const auto arity = [&](const std::string& flag) {
    if (detail::takes_value(flag)) return Arity::Value;
    if (flag == "--help" || flag == "-h" || flag == "--json" || detail::mode_flag(info, flag)) return Arity::None;
    return Arity::Unknown;
  };
  try {
    walk_arguments(argc, argv, arity, [&](const std::string& flag, const std::string& value) {
      if (flag == "--help" || flag == "-h") {
        std::cout << detail::usage(info);
        std::exit(0);
      } else if (flag == "--json") {
        raw.json = true;
      } else if (const std::optional<Mode> mode = detail::mode_flag(info, flag)) {
        if (raw.mode && *raw.mode != *mode)
          throw ArgumentError(flag + " cannot be combined with --" + std::string(to_string(*raw.mode)));
        raw.mode = mode;
      } else {
        detail::set_option(raw, flag, value);
      }
    });
    return detail::resolve(info, raw);
  } catch (const ArgumentError& error) {
    detail::fail(info, error.what());
  }
}

}  // namespace examples
