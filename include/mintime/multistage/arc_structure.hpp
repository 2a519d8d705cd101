#pragma once
// mintime/multistage/arc_structure.hpp — the arcs of a solved plan, and the grid with one
// interval per arc.
//
//   auto coarse = mintime::Solver<Rocket>().solve(uniform_problem);      // say 19 intervals
//   auto arcs = mintime::detect_arcs(coarse, problem.control_lower, problem.control_upper);
//   problem.intervals = arcs.count();                                     // 3 for the rocket
//   auto minimal = mintime::Solver<Rocket>().solve(problem, arcs.plan);  // warm-started
//
// A time-optimal control is a sequence of arcs: each control component sits on its lower or
// upper bound (bang arcs) or strictly inside (singular arcs, and boundary arcs of a state
// constraint). On a grid finer than the arcs, a solution shows every arc as a run of
// intervals with (nearly) the same control, and each switch as one interval whose control is
// a mix of its neighbours' (the switch falls inside it; on a uniform grid it cannot fall on a
// node). detect_arcs reads the arcs off such a plan:
//   1. each interval's control is labelled per component: on its lower bound, on its upper
//      bound, or interior (within bound_tolerance · range of a bound counts as on it);
//   2. neighbouring intervals with the same labels, and interior components within
//      control_tolerance · range of the run's mean, form one run; intervals shorter than
//      length_tolerance · T only lengthen the run they fall in;
//   3. a run of one interval whose control is a convex combination of its neighbours' means
//      (within control_tolerance) is a switch: its length is divided between the neighbours
//      in the proportions that keep the control's integral (a fraction f of it at the left
//      neighbour's control, 1 - f at the right one's);
//   4. each remaining run is an arc: its length and time-weighted mean control.
// The plan with one interval per arc starts with the source plan's states interpolated at
// the arc boundaries. On an arc whose control varies (a boundary arc of a nonlinear plant),
// step 2 starts a new run each time the control has moved by control_tolerance, so such arcs
// get several intervals; how many the problem really needs is the multi-stage search's job
// (multi_stage.hpp), which starts from this grid.

#include <algorithm>
#include <cmath>
#include <vector>

#include "../grids/resize.hpp"
#include "../solution.hpp"

namespace mintime {

struct ArcDetectionOptions {
  double bound_tolerance = 1e-2;   ///< |u_j - bound_j| <= this · range_j: component j is on its bound
  double control_tolerance = 0.1;  ///< interior controls within this · range of a run's mean join it
  double length_tolerance = 1e-4;  ///< intervals shorter than this · T carry no arc of their own
};

template <class Plant>
struct ArcStructure {
  struct Arc {
    double start = 0.0;                             ///< time at which the arc begins
    double length = 0.0;                            ///< its duration
    ControlOf<Plant> u = ControlOf<Plant>::Zero();  ///< time-weighted mean control on it
  };
  std::vector<Arc> arcs;
  /// One interval per arc (dynamic grid), states interpolated from the source plan; not
  /// solved (status SolverError), no multipliers: a warm start.
  Solution<Plant> plan;
  int count() const { return static_cast<int>(arcs.size()); }
};

namespace detail {

/// The source plan's state at time t (linear between nodes).
template <class Plant>
StateOf<Plant> state_at(const Solution<Plant>& plan, double t) {
  double t0 = 0.0;
  for (std::size_t k = 0; k < plan.dt.size(); ++k) {
    const double t1 = t0 + plan.dt[k];
    if (t <= t1 || k + 1 == plan.dt.size()) {
      const double w = plan.dt[k] > 0.0 ? std::clamp((t - t0) / plan.dt[k], 0.0, 1.0) : 1.0;
      return (1.0 - w) * plan.s[k] + w * plan.s[k + 1];
    }
    t0 = t1;
  }
  return plan.s.back();
}

}  // namespace detail

/// The arcs of `plan` (a solution on any grid; see the header comment). A plan without
/// intervals gives no arcs and an empty plan.
template <class Plant>
ArcStructure<Plant> detect_arcs(const Solution<Plant>& plan, const ControlOf<Plant>& lower,
                                const ControlOf<Plant>& upper, const ArcDetectionOptions& options = {}) {
  using Control = ControlOf<Plant>;
  constexpr int nu = Plant::nu;
  ArcStructure<Plant> out;
  if (plan.u.empty() || plan.dt.size() != plan.u.size() || plan.s.size() != plan.u.size() + 1) return out;
  const Control range = control_range(lower, upper);
  double T = 0.0;
  for (double d : plan.dt) T += d;
  if (!(T > 0.0)) return out;

  struct Run {
    double start, length;
    Control integral;  // ∫u dt over the run
    Eigen::Matrix<int, nu, 1> label;
    int intervals;
    Control mean() const { return length > 0.0 ? Control(integral / length) : integral; }
  };
  auto label_of = [&](const Control& u) {
    Eigen::Matrix<int, nu, 1> l;
    for (int j = 0; j < nu; ++j) {
      const double tol = options.bound_tolerance * range[j];
      l[j] = std::isfinite(lower[j]) && u[j] <= lower[j] + tol   ? -1
             : std::isfinite(upper[j]) && u[j] >= upper[j] - tol ? 1
                                                                 : 0;
    }
    return l;
  };
  auto scaled_distance = [&](const Control& a, const Control& b) {
    return ((a - b).array() / range.array()).abs().maxCoeff();
  };

  // Steps 1 and 2: runs of intervals with the same labels and nearby interior controls.
  std::vector<Run> runs;
  double t = 0.0;
  for (std::size_t k = 0; k < plan.u.size(); ++k) {
    const double dt = plan.dt[k];
    const Control& u = plan.u[k];
    if (dt < options.length_tolerance * T && !runs.empty()) {
      runs.back().length += dt;
      runs.back().integral += dt * runs.back().mean();
    } else {
      const auto label = label_of(u);
      bool joins = !runs.empty() && runs.back().label == label;
      if (joins) {
        const Control mean = runs.back().mean();
        for (int j = 0; j < nu; ++j)
          if (label[j] == 0 && std::abs(u[j] - mean[j]) > options.control_tolerance * range[j]) joins = false;
      }
      if (joins) {
        runs.back().length += dt;
        runs.back().integral += dt * u;
        ++runs.back().intervals;
      } else {
        runs.push_back(Run{t, dt, Control(dt * u), label, 1});
      }
    }
    t += dt;
  }

  // Step 3: single-interval runs between two others that mix their neighbours are switches.
  for (std::size_t i = 1; i + 1 < runs.size();) {
    Run& mid = runs[i];
    const Control a = runs[i - 1].mean(), b = runs[i + 1].mean(), u = mid.mean();
    const Control ab = ((a - b).array() / range.array()).matrix();
    const double ab2 = ab.squaredNorm();
    bool is_switch = false;
    double f = 0.0;
    if (mid.intervals == 1 && ab2 > 0.0) {
      f = std::clamp(((u - b).array() / range.array()).matrix().dot(ab) / ab2, 0.0, 1.0);
      is_switch = scaled_distance(Control(f * a + (1.0 - f) * b), u) <= options.control_tolerance;
    }
    if (!is_switch) {
      ++i;
      continue;
    }
    runs[i - 1].length += f * mid.length;
    runs[i - 1].integral += f * mid.length * a;
    runs[i + 1].start -= (1.0 - f) * mid.length;
    runs[i + 1].length += (1.0 - f) * mid.length;
    runs[i + 1].integral += (1.0 - f) * mid.length * b;
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(i));
  }

  // Step 4: the arcs, and the plan with one interval per arc.
  Solution<Plant>& p = out.plan;
  p.grid = Grid::Dynamic;
  p.status = Status::SolverError;  // a warm start, not a solution
  p.s.push_back(plan.s.front());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    typename ArcStructure<Plant>::Arc arc;
    arc.start = runs[i].start;
    arc.length = runs[i].length;
    arc.u = runs[i].mean().cwiseMax(lower).cwiseMin(upper);
    out.arcs.push_back(arc);
    p.u.push_back(arc.u);
    p.dt.push_back(arc.length);
    p.s.push_back(i + 1 == runs.size() ? plan.s.back() : detail::state_at(plan, arc.start + arc.length));
  }
  p.T = T;
  p.cost = T + (plan.cost - plan.T);  // the final node is the plan's
  return out;
}

}  // namespace mintime
