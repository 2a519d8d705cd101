#pragma once
// examples/common/plot.hpp — draws a solution like the paper's Figures 1 and 2 with gnuplot:
// one panel per state over time, then one per control as a step function.
//
//   if (!examples::plot_solution("/tmp/rocket.png", info, title, problem, solution)) return 1;
//
// The states are a fine re-simulation of the piecewise-constant controls from the start
// state (what the plant would really do), with the solver's shooting nodes as points on
// top, so any mismatch between the two is visible. Needs `gnuplot` with the pngcairo
// terminal on PATH (Debian: gnuplot-nox).
//
// plot_closed_loop() draws a closed-loop log the same way (the paper's Figure 4): the true
// state per sample with the commanded target as a dashed step, the applied controls as
// steps, the bounds dashed.

#include <mintime/mintime.hpp>

#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "example_info.hpp"
#include "report.hpp"

namespace examples {

template <class Plant>
struct Trajectory {
  std::vector<double> t;
  std::vector<mintime::StateOf<Plant>> x;
};

/// Applies the controls open loop from the start state with RK4, sampling each interval at
/// `samples` equally spaced points (4 RK4 steps between samples).
template <class Plant>
Trajectory<Plant> fine_trajectory(const mintime::Problem<Plant>& problem, const mintime::Solution<Plant>& solution,
                                  int samples = 50) {
  Trajectory<Plant> out;
  mintime::StateOf<Plant> x = problem.start;
  double t0 = 0.0;
  out.t.push_back(t0);
  out.x.push_back(x);
  for (int k = 0; k < solution.intervals(); ++k) {
    const double dt = solution.dt[static_cast<std::size_t>(k)];
    // The interior check points of the integrator are exactly the sample points we want.
    x = mintime::integrate_interval(problem.plant, mintime::Integrator::RK4, x, solution.u[static_cast<std::size_t>(k)],
                                    dt, 4 * samples, samples - 1, [&](int point, const mintime::StateOf<Plant>& xi) {
                                      out.t.push_back(t0 + (point + 1) * dt / samples);
                                      out.x.push_back(xi);
                                    });
    t0 += dt;
    out.t.push_back(t0);
    out.x.push_back(x);
  }
  return out;
}

namespace detail {

/// Single-quoted gnuplot string: the only special character is the quote itself.
inline std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

inline std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::filesystem::path unique_temp_path(const std::string& stem, const std::string& extension) {
  std::random_device random;
  std::ostringstream name;
  name << stem << '-' << std::hex << random() << random() << extension;
  return std::filesystem::temp_directory_path() / name.str();
}

/// Three data blocks, addressed with gnuplot's `index`: 0 the fine trajectory, 1 the
/// shooting nodes, 2 the controls as step points with the last one repeated at T so the
/// final step is drawn to its end.
template <class Plant>
void write_data(std::ostream& out, const Trajectory<Plant>& fine, const mintime::Solution<Plant>& solution) {
  out.precision(17);  // round-trip, so the last node matches the x range exactly
  const auto write_row = [&](double t, const auto& values) {
    out << t;
    for (int i = 0; i < values.size(); ++i) out << ' ' << values[i];
    out << '\n';
  };
  out << "# t x...  (fine RK4 re-simulation)\n";
  for (std::size_t i = 0; i < fine.t.size(); ++i) write_row(fine.t[i], fine.x[i]);
  out << "\n\n# t_k s_k...  (shooting nodes)\n";
  const std::vector<double> t = node_times(solution);
  for (std::size_t k = 0; k < solution.s.size(); ++k) write_row(t[k], solution.s[k]);
  out << "\n\n# t_k u_k...  (piecewise-constant controls)\n";
  for (std::size_t k = 0; k < solution.u.size(); ++k) write_row(t[k], solution.u[k]);
  write_row(t.back(), solution.u.back());
}

// One style per kind of curve, shared by the panels and the figure's single legend.
inline const std::string kStateStyle = "lw 2 lc rgb '#1f5fa8'";
inline const std::string kNodeStyle = "pt 7 ps 0.7 lc rgb '#d62728'";
inline const std::string kControlStyle = "lw 2 lc rgb '#2ca02c'";
inline const std::string kBoundStyle = "dt 2 lw 1.5 lc rgb 'gray40'";

/// The legend, drawn once above all panels: per-panel keys would hide parts of the curves.
/// NaN entries draw nothing but still appear in the key.
inline std::string legend_entries() {
  return ", NaN with lines " + kStateStyle + " title 'state (fine RK4 re-simulation)'" +
         ", NaN with points " + kNodeStyle + " title 'shooting nodes'" +
         ", NaN with steps " + kControlStyle + " title 'control'" +
         ", NaN with lines " + kBoundStyle + " title 'bound'";
}

/// Dashed bound lines for one panel. A bound far outside the plotted values (e.g. the
/// rocket's m >= 0 while m stays near 1) is left out: drawing it would squash the curve.
inline std::string bound_lines(double lower, double upper, double data_min, double data_max) {
  const double span = std::max(data_max - data_min, 1e-6 * std::max(1.0, std::abs(data_max)));
  const auto near = [&](double b) { return std::isfinite(b) && b >= data_min - span && b <= data_max + span; };
  std::string out;
  for (const double b : {lower, upper})
    if (near(b)) out += ", " + json::number(b) + " with lines " + kBoundStyle + " notitle";
  return out;
}

/// Smallest and largest component `i` over one or more lists of vectors.
struct Range {
  double lo = mintime::infinity, hi = -mintime::infinity;
  template <class Vectors>
  Range& include(const Vectors& vectors, int i) {
    for (const auto& v : vectors) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    return *this;
  }
};

struct Panel {
  const Channel* channel;
  std::string series;  ///< gnuplot plot clauses for this panel, bounds included
};

template <class Plant>
std::vector<Panel> panels(const ExampleInfo& info, const mintime::Problem<Plant>& problem,
                          const Trajectory<Plant>& fine, const mintime::Solution<Plant>& solution,
                          const std::string& data) {
  std::vector<Panel> out;
  for (int i = 0; i < Plant::nx; ++i) {
    const Range range = Range().include(fine.x, i).include(solution.s, i);
    const std::string column = std::to_string(i + 2);
    out.push_back({&info.states[static_cast<std::size_t>(i)],
                   data + " index 0 using 1:" + column + " with lines " + kStateStyle + " notitle, " + data +
                       " index 1 using 1:" + column + " with points " + kNodeStyle + " notitle" +
                       bound_lines(problem.state_lower[i], problem.state_upper[i], range.lo, range.hi)});
  }
  for (int j = 0; j < Plant::nu; ++j) {
    const Range range = Range().include(solution.u, j);
    out.push_back({&info.controls[static_cast<std::size_t>(j)],
                   data + " index 2 using 1:" + std::to_string(j + 2) +
                       " with steps " + kControlStyle + " notitle" +
                       bound_lines(problem.control_lower[j], problem.control_upper[j], range.lo, range.hi)});
  }
  return out;
}

/// The gnuplot script of stacked panels over [0, t_end], the legend drawn with the first one.
inline std::string multiplot_script(const std::string& png, const std::string& title, double t_end,
                                    const std::vector<Panel>& all, const std::string& legend) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,700 enhanced font 'Sans,9'\n"
     << "set output " << gnuplot_quote(png) << "\n"
     // Fixed screen margins keep the time axes aligned and leave room for title and legend.
     << "set multiplot layout " << all.size() << ",1 title " << gnuplot_quote(title)
     << " font 'Sans,11' margins 0.1, 0.97, 0.07, 0.86 spacing 0, 0.085\n"
     << "set xrange [0:" << json::number(t_end) << "]\n"
     << "set offsets 0, 0, graph 0.1, graph 0.1\n"  // keep curves on a bound off the frame
     << "set grid\n"
     << "set key horizontal reverse Left center at screen 0.5, 0.935 font 'Sans,9' samplen 3\n";
  for (std::size_t p = 0; p < all.size(); ++p) {
    gp << "set title " << gnuplot_quote(all[p].channel->title) << "\n"
       << "set ylabel " << gnuplot_quote(all[p].channel->axis) << "\n"
       << (p + 1 == all.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n")
       << "plot " << all[p].series << (p == 0 ? legend : "") << "\n"
       << (p == 0 ? "unset key\n" : "");
  }
  gp << "unset multiplot\n";
  return gp.str();
}

template <class Plant>
std::string script(const std::string& png, const std::string& title, const ExampleInfo& info,
                   const mintime::Problem<Plant>& problem, const mintime::Solution<Plant>& solution,
                   const Trajectory<Plant>& fine, const std::string& data_file) {
  const std::vector<Panel> all = panels(info, problem, fine, solution, gnuplot_quote(data_file));
  // The summed interval lengths, not solution.T: they may differ in the last ulp, and the
  // final node must not fall just outside the range and be clipped.
  return multiplot_script(png, title, node_times(solution).back(), all, legend_entries());
}

}  // namespace detail

/// "<info.title>: dynamic grid, 4 nodes, T = 7.6500 s" — the default figure title.
template <class Plant>
std::string figure_title(const ExampleInfo& info, const mintime::Problem<Plant>& problem,
                         const mintime::Solution<Plant>& solution) {
  char time[32];
  std::snprintf(time, sizeof time, "%.4f", solution.T);
  return info.title + ": " + mintime::to_string(problem.grid) + " grid, " + std::to_string(problem.nodes()) +
         " nodes, T = " + time + " s";
}

namespace detail {

/// Checks for gnuplot, writes the data and the script (from the data file's path) to
/// temporary files and runs it. On failure prints why to stderr (keeping the files when
/// gnuplot itself failed) and returns false.
inline bool render(const ExampleInfo& info, const std::function<void(std::ostream&)>& write_data_to,
                   const std::function<std::string(const std::string& data_file)>& script_for) {
  const auto fail = [&](const std::string& why) {
    std::cerr << info.program << ": error: cannot plot: " << why << "\n";
    return false;
  };
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return fail("gnuplot not found on PATH (Debian: apt-get install gnuplot-nox)");

  const std::filesystem::path data = unique_temp_path(info.program, ".dat");
  const std::filesystem::path gp = unique_temp_path(info.program, ".gp");
  {
    std::ofstream data_out(data), gp_out(gp);
    if (!data_out || !gp_out) return fail("cannot create temporary files in " + data.parent_path().string());
    write_data_to(data_out);
    gp_out << script_for(data.string());
  }
  // gnuplot's stdout goes to stderr so that --json output stays a single clean object.
  const int rc = std::system(("gnuplot " + shell_quote(gp.string()) + " 1>&2").c_str());
  if (rc != 0) return fail("gnuplot failed (script kept at " + gp.string() + ", data at " + data.string() + ")");
  std::error_code ignored;
  std::filesystem::remove(data, ignored);
  std::filesystem::remove(gp, ignored);
  return true;
}

}  // namespace detail

/// Writes `png`; on failure prints why to stderr and returns false.
template <class Plant>
bool plot_solution(const std::string& png, const ExampleInfo& info, const std::string& title,
                   const mintime::Problem<Plant>& problem, const mintime::Solution<Plant>& solution) {
  const auto fail = [&](const std::string& why) {
    std::cerr << info.program << ": error: cannot plot: " << why << "\n";
    return false;
  };
  if (solution.intervals() < 1 || !std::isfinite(solution.T)) return fail("the solution has no trajectory");
  if (!(node_times(solution).back() > 0.0)) return fail("the solution has zero duration (T = 0)");
  const Trajectory<Plant> fine = fine_trajectory(problem, solution);
  return detail::render(
      info, [&](std::ostream& out) { detail::write_data(out, fine, solution); },
      [&](const std::string& data) { return detail::script(png, title, info, problem, solution, fine, data); });
}

namespace detail {

inline const std::string kTargetStyle = "dt (8, 5) lw 1.5 lc rgb '#ff7f0e'";

/// One row per sample: t, true state..., commanded target..., applied control...; then a
/// row at the end of the last sampling period repeating the last target and control (the
/// state there is not logged: NaN), so that their steps are drawn to the end.
template <class Plant>
void write_log_data(std::ostream& out, const mintime::ClosedLoopLog<Plant>& log, double sample_time) {
  out.precision(12);
  out << "# t x... target... u...  (closed loop, one row per sample)\n";
  const auto write_row = [&](double t, const auto& x, bool state_known, const auto& target, const auto& u) {
    out << t;
    for (int i = 0; i < x.size(); ++i) {
      out << ' ';
      if (state_known) out << x[i];
      else out << "NaN";
    }
    for (int i = 0; i < target.size(); ++i) out << ' ' << target[i];
    for (int i = 0; i < u.size(); ++i) out << ' ' << u[i];
    out << '\n';
  };
  for (const auto& s : log) write_row(s.t, s.x, true, s.target, s.u);
  if (!log.empty()) write_row(log.back().t + sample_time, log.back().x, false, log.back().target, log.back().u);
}

template <class Plant>
std::string closed_loop_script(const std::string& png, const std::string& title, const ExampleInfo& info,
                               const mintime::Problem<Plant>& problem, const mintime::ClosedLoopLog<Plant>& log,
                               double t_end, const std::string& data_file) {
  const std::string data = gnuplot_quote(data_file);
  std::vector<Panel> all;
  for (int i = 0; i < Plant::nx; ++i) {
    Range range;
    for (const auto& s : log) {
      range.lo = std::min(range.lo, s.x[i]);
      range.hi = std::max(range.hi, s.x[i]);
    }
    const bool fixed = !problem.target_free[static_cast<std::size_t>(i)];
    std::string series = data + " using 1:" + std::to_string(2 + i) + " with lines " + kStateStyle + " notitle";
    if (fixed) {
      series += ", " + data + " using 1:" + std::to_string(2 + Plant::nx + i) + " with steps " + kTargetStyle + " notitle";
      for (const auto& s : log) {
        range.lo = std::min(range.lo, s.target[i]);
        range.hi = std::max(range.hi, s.target[i]);
      }
    }
    all.push_back({&info.states[static_cast<std::size_t>(i)],
                   series + bound_lines(problem.state_lower[i], problem.state_upper[i], range.lo, range.hi)});
  }
  for (int j = 0; j < Plant::nu; ++j) {
    Range range;
    for (const auto& s : log) {
      range.lo = std::min(range.lo, s.u[j]);
      range.hi = std::max(range.hi, s.u[j]);
    }
    all.push_back({&info.controls[static_cast<std::size_t>(j)],
                   data + " using 1:" + std::to_string(2 + 2 * Plant::nx + j) + " with steps " + kControlStyle +
                       " notitle" + bound_lines(problem.control_lower[j], problem.control_upper[j], range.lo, range.hi)});
  }
  const std::string legend = ", NaN with lines " + kStateStyle + " title 'plant state'" + ", NaN with steps " +
                             kTargetStyle + " title 'commanded target'" + ", NaN with steps " + kControlStyle +
                             " title 'applied control'" + ", NaN with lines " + kBoundStyle + " title 'bound'";
  return multiplot_script(png, title, t_end, all, legend);
}

}  // namespace detail

/// Draws a closed-loop log over [0, last sample + sample_time]: one panel per state (true
/// state, commanded target dashed for the fixed components, bounds) and one per control
/// (zero-order hold steps, bounds). `problem` is the controller's (bounds, target_free).
/// Writes `png`; on failure prints why to stderr and returns false.
template <class Plant>
bool plot_closed_loop(const std::string& png, const ExampleInfo& info, const std::string& title,
                      const mintime::Problem<Plant>& problem, const mintime::ClosedLoopLog<Plant>& log,
                      double sample_time) {
  if (log.empty()) {
    std::cerr << info.program << ": error: cannot plot: the closed-loop log is empty\n";
    return false;
  }
  const double t_end = log.back().t + sample_time;
  return detail::render(
      info, [&](std::ostream& out) { detail::write_log_data(out, log, sample_time); },
      [&](const std::string& data) { return detail::closed_loop_script(png, title, info, problem, log, t_end, data); });
}

}  // namespace examples
