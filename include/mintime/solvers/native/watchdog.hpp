#pragma once
// mintime/solvers/native/watchdog.hpp — the watchdog technique (Chamberlain, Powell, Lemaréchal
// & Pedersen 1982), as Ipopt's backtracking line search uses it (watchdog_shortened_iter_trigger,
// watchdog_trial_iter_max): after a run of shortened steps, a few full steps are taken without
// the filter's verdict; if one of them is acceptable against the point where the run was
// broken off, the method goes on from there, otherwise it goes back to that point and
// backtracks along its direction.
//
//   ipm::Watchdog watchdog;  watchdog.setup(n, m);
//   watchdog.begin_search(data.mu);                          // a new μ ends a watch
//   if (watchdog.due()) watchdog.start(data, test);
//   ... full step; watchdog.count_step(shortened) after every accepted step
//   if (!watchdog.another_trial()) watchdog.give_up(data);    // back at the start, its direction
//
// Why: on a degenerate optimum (more intervals than the optimal control has arcs, so that
// interval lengths and controls of collapsed intervals are not unique) the filter rejects
// full Newton steps that would converge, because each one first raises θ or φ a little. The
// backtracking then takes fractions of the step for hundreds of iterations.

#include "algorithm_parameters.hpp"
#include "filter_acceptor.hpp"
#include "ipm_data.hpp"

namespace mintime::ipm {

class Watchdog {
 public:
  void setup(int n, int m) {
    iterate_.resize(n, m);
    direction_.resize(n, m);
  }

  /// No watch, no shortened steps counted (a new solve, or after a restoration).
  void reset() {
    active_ = false;
    shortened_ = 0;
  }

  /// Called before every line search: a watch belongs to one barrier problem (a new μ ends it
  /// where it is, without going back to its start, as Ipopt's line search does).
  void begin_search(double mu) {
    if (mu != mu_) reset();
    mu_ = mu;
  }

  bool active() const { return active_; }
  bool due() const { return !active_ && shortened_ >= P::watchdog_shortened_iterations; }

  /// Keeps the iterate and its direction, and the test that later full steps must pass.
  void start(const IpmData& data, const FilterAcceptance& reference) {
    active_ = true;
    trials_ = 0;
    iterate_ = data.it;  // same sizes: no allocation
    direction_ = data.d;
    reference_ = reference;
  }

  /// After an accepted line-search step; `shortened`: shorter than the fraction to the boundary.
  void count_step(bool shortened) { shortened_ = shortened ? shortened_ + 1 : 0; }

  /// A watched full step was not acceptable: true if another one may be taken unchecked.
  bool another_trial() { return ++trials_ <= P::watchdog_trial_iterations; }

  /// The watch succeeded (a full step was acceptable against its start).
  void succeed() {
    active_ = false;
    shortened_ = 0;
  }

  /// The watch failed: the iterate and direction are put back where it started. The caller
  /// evaluates the NLP there again.
  void give_up(IpmData& data) {
    data.it = iterate_;
    data.d = direction_;
    reset();
  }

  /// The watch's start: watched full steps are judged against it (at their own step length,
  /// as Ipopt's source does).
  const FilterAcceptance& reference() const { return reference_; }

 private:
  Iterate iterate_;
  Direction direction_;
  FilterAcceptance reference_;
  double mu_ = -1.0;
  int shortened_ = 0, trials_ = 0;
  bool active_ = false;
};

}  // namespace mintime::ipm
