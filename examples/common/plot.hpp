#pragma once
// examples/common/plot.hpp — the figures, like the paper's Figures 1, 2 and 4: one panel per
// state, then one per control, drawn by gnuplot's pngcairo terminal (Debian: gnuplot-nox).
// plot_solution shows the states re-simulated finely with the piecewise-constant controls
// (what the plant would really do) under the solver's shooting nodes, so any mismatch shows;
// plot_closed_loop the true state, the commanded target and the applied controls.

#include <mintime/mintime.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace examples {

/// One state or control component.
struct Channel {
  std::string name;   ///< table column ("v")
  std::string axis;   ///< y-axis label with unit ("v [m/s]")
  std::string title;  ///< panel title ("velocity")
};

/// What an example tells the presentation helpers about itself.
struct ExampleInfo {
  std::string program;  ///< for messages and the JSON's "example"
  std::string title;    ///< "Free-space rocket (Section III-A)"
  std::vector<Channel> states, controls;
  /// >= 0: the closed-loop JSON lists only this component of each target (the servo's angles).
  int target_component = -1;
  /// The plant's path constraints h(x, u), one panel each in the open-loop figure.
  std::vector<Channel> paths = {};
};

/// t_k: the sums of the preceding interval lengths, one per node.
template <class Plant>
std::vector<double> node_times(const mintime::Solution<Plant>& solution) {
  std::vector<double> t;
  for (std::size_t k = 0; k < solution.s.size(); ++k)
    t.push_back(k == 0 ? 0.0 : t.back() + solution.dt[k - 1]);
  return t;
}

/// printf into a std::string.
template <class... Args>
std::string format(const char* pattern, Args... args) {
  std::string out(static_cast<std::size_t>(std::snprintf(nullptr, 0, pattern, args...)), '\0');
  std::snprintf(out.data(), out.size() + 1, pattern, args...);
  return out;
}

namespace detail {

// One style per kind of curve, shared by the panels and the single legend above them.
inline const std::string kState = "lw 2 lc rgb '#1f5fa8'", kNode = "pt 7 ps 0.7 lc rgb '#d62728'",
                         kControl = "lw 2 lc rgb '#2ca02c'", kBound = "dt 2 lw 1.5 lc rgb 'gray40'",
                         kTarget = "dt (8, 5) lw 1.5 lc rgb '#ff7f0e'";

inline std::string quote(const std::string& text) {  // gnuplot's single quotes: '' is a quote
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// A gnuplot datablock: per row t[k] and the components of rows[k] (t may be longer).
template <class Vectors>
std::string datablock(const std::string& name, const std::vector<double>& t, const Vectors& rows) {
  std::ostringstream out;
  out.precision(17);  // round-trip, so that the last node is not clipped by the x range
  out << name << " << EOD\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out << t[k];
    for (int i = 0; i < rows[k].size(); ++i) out << ' ' << rows[k][i];
    out << '\n';
  }
  return out.str() + "EOD\n";
}

/// Smallest and largest component i over the lists of vectors.
template <class... Lists>
std::pair<double, double> span(int i, const Lists&... lists) {
  std::pair<double, double> s{mintime::infinity, -mintime::infinity};
  const auto include = [&](const auto& list) {
    for (const auto& v : list) s = {std::min(s.first, v[i]), std::max(s.second, v[i])};
  };
  (include(lists), ...);
  return s;
}

/// Dashed lines at the bounds near the plotted values: a far one (the rocket's m >= 0 while
/// m stays near 1) would squash the curve.
inline std::string bounds(double lower, double upper, std::pair<double, double> s) {
  const double margin = std::max(s.second - s.first, 1e-6 * std::max(1.0, std::abs(s.second)));
  std::string out;
  for (const double b : {lower, upper})
    if (std::isfinite(b) && b >= s.first - margin && b <= s.second + margin)
      out += format(", %.17g with lines ", b) + kBound + " notitle";
  return out;
}

/// Runs a gnuplot script that writes `png`; on failure says why on stderr and returns false.
inline bool run_gnuplot(const std::string& program, const std::string& png, const std::string& script) {
  // gnuplot's stdout is dropped: --json keeps stdout to itself, and after a failed `set
  // output` pngcairo would write the image there. SIGPIPE is ignored so that a missing
  // gnuplot fails the write instead of ending this process.
  std::signal(SIGPIPE, SIG_IGN);
  FILE* pipe = popen("gnuplot >/dev/null", "w");
  const bool written = pipe && std::fwrite(script.data(), 1, script.size(), pipe) == script.size();
  if (pipe && pclose(pipe) == 0 && written) return true;
  std::cerr << program << ": error: cannot plot " << png
            << ": gnuplot failed or is missing (Debian: gnuplot-nox)\n";
  return false;
}

/// `data` (datablocks), then one stacked panel per series over [0, t_end] with the legend
/// (NaN curves, which draw nothing) once above them all: per-panel keys would hide curves.
/// On failure says why on stderr and returns false.
inline bool render(const ExampleInfo& info, const std::string& png, const std::string& title, double t_end,
                   const std::string& data, const std::vector<std::string>& series,
                   const std::string& legend) {
  std::vector<Channel> channels = info.states;
  channels.insert(channels.end(), info.controls.begin(), info.controls.end());
  channels.insert(channels.end(), info.paths.begin(), info.paths.end());
  std::ostringstream gp;
  gp.precision(17);
  gp << data << "set terminal pngcairo size 900,700 enhanced font 'Sans,9'\nset output " << quote(png)
     << "\n"
     // Fixed screen margins keep the time axes aligned and leave room for title and legend.
     << "set multiplot layout " << series.size() << ",1 title " << quote(title)
     << " font 'Sans,11' margins 0.1, 0.97, 0.07, 0.86 spacing 0, 0.085\n"
     << "set xrange [0:" << t_end
     << "]\nset offsets 0, 0, graph 0.1, graph 0.1\nset grid\n"  // curves on a bound stay off the frame
     << "set key horizontal reverse Left center at screen 0.5, 0.935 font 'Sans,9' samplen 3\n";
  for (std::size_t p = 0; p < series.size(); ++p)
    gp << "set title " << quote(channels[p].title) << "\nset ylabel " << quote(channels[p].axis) << "\n"
       << (p + 1 == series.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n") << "plot " << series[p]
       << (p == 0 ? legend + "\nunset key" : "") << "\n";
  gp << "unset multiplot\n";
  return run_gnuplot(info.program, png, gp.str());
}

template <class Plant, class Controls>
void add_control_panels(std::vector<std::string>& series, const mintime::Problem<Plant>& problem,
                        const Controls& u) {
  for (int j = 0; j < Plant::nu; ++j)
    series.push_back("$u using 1:" + std::to_string(j + 2) + " with steps " + kControl + " notitle" +
                     bounds(problem.control_lower[j], problem.control_upper[j], span(j, u)));
}

}  // namespace detail

/// Writes `png`; on failure says why on stderr and returns false.
template <class Plant>
bool plot_solution(const std::string& png, const ExampleInfo& info, const std::string& title,
                   const mintime::Problem<Plant>& problem, const mintime::Solution<Plant>& solution) {
  using namespace detail;
  const std::vector<double> t = node_times(solution);
  if (solution.intervals() < 1 || !(t.back() > 0.0)) {
    std::cerr << info.program << ": error: cannot plot: the solution has no trajectory\n";
    return false;
  }
  // The fine re-simulation: RK4, sampled at the 49 interior check points of each interval.
  constexpr int samples = 50;
  std::vector<double> fine_t{0.0};
  std::vector<mintime::StateOf<Plant>> fine_x{problem.start};
  for (std::size_t k = 0; k < solution.u.size(); ++k) {
    const double dt = solution.dt[k];
    const mintime::StateOf<Plant> start = fine_x.back();
    const mintime::StateOf<Plant> end = mintime::integrate_interval(
        problem.plant, mintime::Integrator::RK4, start, solution.u[k], dt, 4 * samples, samples - 1,
        [&](int point, const mintime::StateOf<Plant>& x) {
          fine_t.push_back(t[k] + (point + 1) * dt / samples);
          fine_x.push_back(x);
        });
    fine_t.push_back(t[k + 1]);
    fine_x.push_back(end);
  }
  // The controls as steps, the last one repeated at T so that it is drawn to its end.
  std::vector<mintime::ControlOf<Plant>> u = solution.u;
  u.push_back(u.back());
  std::vector<std::string> series;
  for (int i = 0; i < Plant::nx; ++i) {
    const std::string column = std::to_string(i + 2);
    series.push_back("$fine using 1:" + column + " with lines " + kState +
                     " notitle, $nodes using 1:" + column + " with points " + kNode + " notitle" +
                     bounds(problem.state_lower[i], problem.state_upper[i], span(i, fine_x, solution.s)));
  }
  add_control_panels(series, problem, u);
  std::string data =
      datablock("$fine", fine_t, fine_x) + datablock("$nodes", t, solution.s) + datablock("$u", t, u);
  if constexpr (mintime::path_count<Plant> != 0) {
    // h(x(t), u(t)) along the fine re-simulation; at a node the interval that ends there.
    std::vector<Eigen::Matrix<double, mintime::path_count<Plant>, 1>> h;
    mintime::PathPoint<Plant> at;
    std::size_t k = 0;
    for (std::size_t i = 0; i < fine_t.size(); ++i) {
      while (k + 1 < solution.u.size() && fine_t[i] > t[k + 1]) ++k;
      mintime::evaluate_path(problem.plant, fine_x[i], solution.u[k], false, at);
      h.push_back(at.h);
    }
    for (int r = 0; r < mintime::path_count<Plant> && r < static_cast<int>(info.paths.size()); ++r)
      series.push_back("$h using 1:" + std::to_string(r + 2) + " with lines " + kState + " notitle" +
                       bounds(problem.path_lower[r], problem.path_upper[r], span(r, h)));
    data += datablock("$h", fine_t, h);
  }
  const std::string legend = ", NaN with lines " + kState +
                             " title 'state (fine RK4 re-simulation)', NaN with points " + kNode +
                             " title 'shooting nodes', NaN with steps " + kControl +
                             " title 'control', NaN with lines " + kBound + " title 'bound'";
  return render(info, png, title, t.back(), data, series, legend);
}

/// Writes `png` for a closed-loop log over [0, last sample + sample_time]; `problem` is the
/// controller's (bounds, free target components). On failure says why and returns false.
template <class Plant>
bool plot_closed_loop(const std::string& png, const ExampleInfo& info, const std::string& title,
                      const mintime::Problem<Plant>& problem, const mintime::ClosedLoopLog<Plant>& log,
                      double sample_time) {
  using namespace detail;
  std::vector<double> t;
  std::vector<mintime::StateOf<Plant>> x, target;
  std::vector<mintime::ControlOf<Plant>> u;
  for (const auto& sample : log) {
    t.push_back(sample.t);
    x.push_back(sample.x);
    target.push_back(sample.target);
    u.push_back(sample.u);
  }
  // The last target and control held to the end of the last period.
  t.push_back(t.back() + sample_time);
  target.push_back(target.back());
  u.push_back(u.back());
  std::vector<std::string> series;
  for (int i = 0; i < Plant::nx; ++i) {
    const std::string column = std::to_string(i + 2);
    const bool fixed = !problem.target_free[static_cast<std::size_t>(i)];
    series.push_back(
        "$x using 1:" + column + " with lines " + kState + " notitle" +
        (fixed ? ", $target using 1:" + column + " with steps " + kTarget + " notitle" : "") +
        bounds(problem.state_lower[i], problem.state_upper[i], fixed ? span(i, x, target) : span(i, x)));
  }
  add_control_panels(series, problem, u);
  const std::string legend = ", NaN with lines " + kState + " title 'plant state', NaN with steps " +
                             kTarget + " title 'commanded target', NaN with steps " + kControl +
                             " title 'applied control', NaN with lines " + kBound + " title 'bound'";
  return render(info, png, title, t.back(),
                datablock("$x", t, x) + datablock("$target", t, target) + datablock("$u", t, u), series,
                legend);
}

}  // namespace examples
