#pragma once
// mintime/multistage/multi_stage.hpp — the minimal number of control interventions.
//
//   mintime::MultiStageSolver<Rocket> solver;                  // default SolverOptions, MultiStageOptions
//   // or MultiStageSolver<Rocket>(mintime::SolverOptions(mintime::SolverBackend::Native))
//   auto problem = mintime::plants::rocket_problem(19);        // start with 20 nodes
//   mintime::MultiStageResult<Rocket> r = solver.solve(problem);
//   // r.solution: the plan on the final grid (4 nodes for the rocket), r.stages: n per stage
//
// solve() by default (MultiStageMethod::ArcDetection) first finds the arcs: one solve on the
// starting grid (uniform, when starting from the paper's guess), the arcs read off it
// (arc_structure.hpp), one solve on the grid with one interval per arc, and then the paper's
// criterion as the certificate: a MULTISTAGESTEP from there, which keeps n when n-1 is worse
// and n+1 buys less than value_tolerance. When the arcs were read right that is 4 solves (the
// last two side by side); when not, the steps walk on from the detected grid as below. With
// MultiStageMethod::PaperWalk, solve() walks from the starting grid itself.
//
// What n* means on an arc whose control varies (a boundary arc of a nonlinear plant, a
// voltage limit): no finite grid is exact there, and n* is the smallest n from which one more
// intervention buys less than value_tolerance of T, the same certificate.
//
// step() is the paper's MULTISTAGESTEP: solve n; if feasible, solve n-1 (grid shrunk by
// merging the least different pair of intervals, see resize.hpp) and return it if
// V(n-1) <= V(n); otherwise solve n+1 (longest interval split) and return it if
// V(n+1) < V(n); otherwise keep n. solve() repeats step() until n stops changing.
// "Feasible" means a successful solve; comparisons allow a relative `value_tolerance`,
// since on an oversized grid V(n-1) equals V(n) only up to the solver tolerance.
//
// Infeasible n (too few intervals to reach the target, the paper's n < n_crit): the
// number of intervals is doubled (capped at max_intervals) and the grid restarted from the
// paper's initial guess; doubling reaches a feasible size in O(log n) solves, after which
// the n-1 steps walk back down to n*.
//
// With `parallel`, the n-1 and n+1 solves of a step run at the same time on two threads,
// each with its own Solver; sequential mode gives the same result (the n+1 solve is
// simply skipped when n-1 is accepted).
//
// reduce_at_once() goes beyond the paper (its "ongoing research"): after one solve it merges
// every redundant interval at once (length ~0, or control equal to its neighbour's within a
// tolerance) and verifies the reduced grid with one more solve.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "../grids/resize.hpp"
#include "../solvers/solver.hpp"
#include "../support/deadline.hpp"
#include "arc_structure.hpp"
#include "multi_stage_options.hpp"
#include "multi_stage_result.hpp"

namespace mintime {

template <class Plant>
class MultiStageSolver {
 public:
  /// `solver` picks the NLP solver and its settings, used for every solve of the search.
  explicit MultiStageSolver(SolverOptions solver = {}, MultiStageOptions options = {})
      : options_(options),
        center_(solver),
        fewer_(side_by_side(solver, options)),
        more_(side_by_side(solver, options)),
        uniform_(solver) {}

  const MultiStageOptions& options() const { return options_; }

  /// From the paper's initial guess with problem.intervals intervals.
  MultiStageResult<Plant> solve(const Problem<Plant>& problem) { return run(problem, nullptr); }
  /// From a plan (solved or not) whose number of intervals sets the starting n.
  MultiStageResult<Plant> solve(const Problem<Plant>& problem, const Solution<Plant>& plan) {
    return run(problem, &plan);
  }

  /// One MULTISTAGESTEP. `plan` with status success and matching size is taken as V(n)
  /// without re-solving; otherwise n is solved first (warm-started from the plan). Bad
  /// options (InvalidOptions) or a bad problem (InvalidProblem) end it before any solve.
  Solution<Plant> step(const Problem<Plant>& problem, const Solution<Plant>& plan,
                       std::vector<StageSolve>* log = nullptr,
                       double best_value = std::numeric_limits<double>::infinity()) {
    if (MultiStageResult<Plant> refusal; refused(problem, refusal)) return refusal.solution;
    Problem<Plant> p = problem;
    p.intervals = plan.intervals() > 0 ? plan.intervals() : problem.intervals;
    Solution<Plant> current = plan;
    const bool solved = is_success(plan.status) && !plan.primal.empty() && plan.intervals() == p.intervals;
    if (!solved) current = record(log, "n", center_.solve(p, plan));
    if (!is_success(current.status)) return current;
    keep_refined_check_points(p, current);  // n-1 and n+1 start with the check points n needed

    const ControlOf<Plant> range = control_range(p.control_lower, p.control_upper);
    Problem<Plant> p_fewer = p, p_more = p;
    p_fewer.intervals = p.intervals - 1;
    p_more.intervals = p.intervals + 1;
    const bool try_fewer = p.intervals > 1;
    const bool try_more = p.intervals < options_.max_intervals;
    Solution<Plant> fewer, more;
    bool more_done = false;
    const bool thread_safe = center_.concurrent_solves_safe();
    if (options_.parallel && try_fewer && try_more && thread_safe) {
      std::thread worker([&] { more = more_.solve(p_more, grow(current)); });
      fewer = fewer_.solve(p_fewer, shrink(current, range));
      worker.join();
      more_done = true;
      record(log, "n-1", fewer);
    } else if (try_fewer) {
      fewer = record(log, "n-1", fewer_.solve(p_fewer, shrink(current, range)));
    }
    const double reference = std::min(best_value, current.cost);
    if (try_fewer && is_success(fewer.status) && within_tolerance(fewer.cost, reference)) {
      if (more_done) record(log, "n+1", more);
      return fewer;
    }
    if (try_more) {
      if (!more_done) more = more_.solve(p_more, grow(current));
      record(log, "n+1", more);
      if (is_success(more.status) &&
          more.cost < current.cost - options_.value_tolerance * std::abs(current.cost))
        return more;
    }
    return current;
  }

  /// Single-stage reduction: solve once, merge every redundant interval, verify with one solve.
  MultiStageResult<Plant> reduce_at_once(const Problem<Plant>& problem) {
    const auto t0 = std::chrono::steady_clock::now();
    MultiStageResult<Plant> r;
    if (refused(problem, r)) return r;
    Solution<Plant> first = record(&r.solves, "n", center_.solve(problem, uniform_start(problem, r.solves)));
    r.solution = first;
    r.nodes_per_stage.push_back(first.nodes());
    if (is_success(first.status)) {
      const ControlOf<Plant> range = control_range(problem.control_lower, problem.control_upper);
      Solution<Plant> reduced = detail::trajectory_only(first);
      for (std::size_t k = 0; k + 1 < reduced.u.size();) {
        const bool short_here = reduced.dt[k] < options_.length_tolerance * first.T;
        const bool short_next = reduced.dt[k + 1] < options_.length_tolerance * first.T;
        const bool same =
            ((reduced.u[k] - reduced.u[k + 1]).array().abs() <= options_.control_tolerance * range.array())
                .all();
        if (short_here || short_next || same) merge_intervals(reduced, k);
        else ++k;
      }
      if (reduced.intervals() < first.intervals()) {
        Problem<Plant> p = problem;
        p.intervals = reduced.intervals();
        Solution<Plant> verified = record(&r.solves, "reduced", fewer_.solve(p, reduced));
        if (is_success(verified.status) && within_tolerance(verified.cost, first.cost)) {
          r.solution = verified;
          r.nodes_per_stage.push_back(verified.nodes());
        }
      }
      r.converged = true;
    } else {
      r.message = "the first solve failed: " + first.message;
    }
    r.wall_ms = milliseconds_since(t0);
    return r;
  }

 private:
  /// The n-1 and n+1 solves run side by side with `parallel`: one evaluation thread each,
  /// whatever `threads` asks (two pools would compete for the same cores).
  static SolverOptions side_by_side(SolverOptions solver, const MultiStageOptions& options) {
    if (options.parallel) solver.threads = 1;
    return solver;
  }

  /// value is no worse than reference by more than value_tolerance, relative (the cost is
  /// T, or the hybrid objective's value, which a negative final-state weight can make < 0).
  bool within_tolerance(double value, double reference) const {
    return value <= reference + options_.value_tolerance * std::abs(reference);
  }

  /// Bad options (InvalidOptions) or a bad problem (InvalidProblem) end the search before it
  /// starts, with the reason in the solution's message and the result's.
  bool refused(const Problem<Plant>& problem, MultiStageResult<Plant>& r) const {
    if (std::string error = validate(options_); !error.empty()) {
      r.solution.status = Status::InvalidOptions;
      r.solution.message = r.message = "invalid multi-stage options: " + error;
    } else if (std::string error = validate(problem); !error.empty()) {
      r.solution.status = Status::InvalidProblem;
      r.solution.message = r.message = "invalid problem: " + error;
    }
    return !r.message.empty();
  }

  static Solution<Plant> record(std::vector<StageSolve>* log, const char* role, Solution<Plant> s) {
    if (log)
      log->push_back(
          StageSolve{s.nodes() > 0 ? s.nodes() : 0, s.T, s.status, s.iterations, s.solve_ms, role});
    return s;
  }

  MultiStageResult<Plant> run(const Problem<Plant>& problem, const Solution<Plant>* initial) {
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return seconds_since(t0); };
    MultiStageResult<Plant> r;
    if (refused(problem, r)) return r;
    Problem<Plant> p = problem;
    Solution<Plant> plan;
    if (initial && initial->intervals() > 0) {
      plan = *initial;
      p.intervals = initial->intervals();
    } else if (options_.method == MultiStageMethod::PaperWalk || p.grid != Grid::Dynamic) {
      plan = uniform_start(p, r.solves);
    }
    const bool detect = options_.method == MultiStageMethod::ArcDetection && p.grid == Grid::Dynamic;
    if (detect) {
      jump_to_arcs(p, plan, r.solves);
      if (is_success(plan.status)) r.nodes_per_stage.push_back(plan.nodes());
    }
    const CertificateBudget capped(*this, detect ? options_.certificate_max_iterations : 0);
    double best = std::numeric_limits<double>::infinity();
    for (int stage = 0; stage < options_.max_stages; ++stage) {
      if (elapsed() > options_.max_wall_seconds) {
        r.message = "stopped: max_wall_seconds reached";
        break;
      }
      Solution<Plant> next = step(p, plan, &r.solves, best);
      if (!is_success(next.status)) {
        // n infeasible (or the solve failed): double the grid and restart from the paper's guess.
        if (p.intervals >= options_.max_intervals) {
          r.solution = next;
          r.message = "no feasible grid up to max_intervals = " + std::to_string(options_.max_intervals);
          break;
        }
        p.intervals = std::min(2 * p.intervals, options_.max_intervals);
        plan = uniform_start(p, r.solves);
        r.solves.back().role = "grow";
        r.nodes_per_stage.push_back(p.nodes());
        continue;
      }
      const bool unchanged =
          next.intervals() == plan.intervals() && is_success(plan.status) && !plan.primal.empty();
      plan = next;
      best = std::min(best, plan.cost);
      p.intervals = plan.intervals();
      keep_refined_check_points(p, plan);
      r.nodes_per_stage.push_back(plan.nodes());
      r.solution = plan;
      if (unchanged) {
        r.converged = true;
        break;
      }
    }
    if (!r.converged && r.message.empty()) r.message = "stopped: max_stages reached";
    r.wall_ms = elapsed() * 1e3;
    return r;
  }

  /// Caps the n-1 and n+1 solvers' iterations for its lifetime (0: no cap).
  class CertificateBudget {
   public:
    CertificateBudget(MultiStageSolver& m, int max_iterations) : m_(m), active_(max_iterations > 0) {
      if (!active_) return;
      for (Solver<Plant>* s : {&m_.fewer_, &m_.more_})
        s->set_budget(s->max_wall_seconds(), std::min(max_iterations, s->options().max_iterations));
    }
    ~CertificateBudget() {
      if (!active_) return;
      for (Solver<Plant>* s : {&m_.fewer_, &m_.more_})
        s->set_budget(s->max_wall_seconds(), m_.center_.options().max_iterations);
    }
    CertificateBudget(const CertificateBudget&) = delete;
    CertificateBudget& operator=(const CertificateBudget&) = delete;

   private:
    MultiStageSolver& m_;
    bool active_;
  };

  /// The arc detection's first two solves: a solved plan to read the arcs from (`plan` if it
  /// is one, else a solve from it, or of the uniform grid when there is no plan and
  /// uniform_initialization is on), then the grid with one interval per arc. On return `plan`
  /// and p.intervals are where the paper's steps continue: the solved arc grid, or, if a
  /// solve failed, the best start there is (the steps' own failure handling takes over).
  void jump_to_arcs(Problem<Plant>& p, Solution<Plant>& plan, std::vector<StageSolve>& log) {
    Solution<Plant> source;
    const bool solved = is_success(plan.status) && !plan.primal.empty() && plan.intervals() == p.intervals;
    if (solved) {
      source = plan;
    } else if (plan.intervals() == 0 && options_.uniform_initialization) {
      source = detection_solve(p, log);
    } else {
      source = record(&log, "n", center_.solve(p, plan));
    }
    if (!is_success(source.status)) {
      // No solved grid to read arcs from: the paper's steps from the same size (which grow
      // the grid if it is infeasible).
      plan = source.grid == Grid::Dynamic ? source : Solution<Plant>{};
      return;
    }
    const ArcStructure<Plant> arcs =
        detect_arcs(source, p.control_lower, p.control_upper, options_.arc_detection);
    Problem<Plant> q = p;
    q.intervals = arcs.count();
    const Solution<Plant> fallback = source.grid == Grid::Dynamic ? source : as_dynamic_start(source);
    if (arcs.count() < 1 || arcs.count() > options_.max_intervals ||
        (source.grid == Grid::Dynamic && arcs.count() == source.intervals())) {
      plan = fallback;
      return;
    }
    Solution<Plant> at_arcs = record(&log, "arcs", center_.solve(q, arcs.plan));
    if (is_success(at_arcs.status)) {
      plan = std::move(at_arcs);
      p.intervals = q.intervals;
    } else {
      plan = fallback;
    }
  }

  /// The uniform grid of p.intervals solved from two starts, side by side with `parallel`:
  /// the paper's guess and a forward simulation of the mid-range control (cold_start.hpp).
  /// The arcs are read off the better success: the first solve of the search is the one
  /// that decides which local optimum the search ends in (from the paper's guess alone the
  /// native solver's pendulum swing-up ends at T = 28 instead of 7.6).
  Solution<Plant> detection_solve(const Problem<Plant>& p, std::vector<StageSolve>& log) {
    Problem<Plant> uniform = p;
    uniform.grid = Grid::Uniform;
    if (options_.detection_substeps > 0) uniform.substeps = options_.detection_substeps;
    Solution<Plant> guess, from_guess, simulated;
    const bool second =
        options_.detection_starts >= 2 && forward_simulation_guess(uniform, uniform.time_guess, guess);
    if (second && options_.parallel && center_.concurrent_solves_safe()) {
      std::thread worker([&] { simulated = more_.solve(uniform, guess); });
      from_guess = uniform_.solve(uniform);
      worker.join();
    } else {
      from_guess = uniform_.solve(uniform);
      if (second) simulated = more_.solve(uniform, guess);
    }
    record(&log, "uniform", from_guess);
    if (!second) return from_guess;
    record(&log, "uniform", simulated);
    const bool take_simulated =
        is_success(simulated.status) && (!is_success(from_guess.status) || simulated.cost < from_guess.cost);
    return take_simulated ? simulated : from_guess;
  }

  /// The starting plan for a grid of p.intervals: the uniform-grid solution if enabled and
  /// successful (as trajectories only), else empty (the solver then uses the paper's guess).
  Solution<Plant> uniform_start(const Problem<Plant>& p, std::vector<StageSolve>& log) {
    if (!options_.uniform_initialization || p.grid != Grid::Dynamic) return {};
    Problem<Plant> uniform = p;
    uniform.grid = Grid::Uniform;
    Solution<Plant> u = record(&log, "uniform", uniform_.solve(uniform));
    if (!is_success(u.status)) return {};
    return as_dynamic_start(u);
  }

  /// A uniform-grid solution as the trajectories that start a dynamic grid of the same size.
  static Solution<Plant> as_dynamic_start(const Solution<Plant>& uniform) {
    Solution<Plant> start = detail::trajectory_only(uniform);
    start.grid = Grid::Dynamic;
    start.status = Status::SolverError;  // not yet a solution of the dynamic grid
    return start;
  }

  MultiStageOptions options_;
  Solver<Plant> center_, fewer_, more_, uniform_;
};

}  // namespace mintime
