// The native interior point's parts on their own: the filter, the inertia correction's
// perturbation sequence, the fraction-to-the-boundary rule, the watchdog, the filter reset, and the
// per-iteration report.
#include <chrono>
#include <cmath>
#include <limits>
#include <mintime/solvers/native/filter.hpp>
#include <mintime/solvers/native/filter_acceptor.hpp>
#include <mintime/solvers/native/fraction_to_boundary.hpp>
#include <mintime/solvers/native/inertia_correction.hpp>
#include <mintime/solvers/native/interior_point.hpp>
#include <mintime/solvers/native/watchdog.hpp>
#include <vector>
#include "catch.hpp"
#include "maratos_nlp.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_interior_point_parts {

using mintime::ipm::AlgorithmParameters;
using mintime::ipm::Filter;
using mintime::ipm::InertiaCorrection;
using mintime::ipm::Perturbation;

TEST_CASE("filter: acceptance, domination, capacity and reset", "[native][parts][filter]") {
  Filter filter;
  CHECK(filter.acceptable(1e10, 1e10));  // empty: everything

  filter.add(1.0, 1.0);
  CHECK_FALSE(filter.acceptable(1.0, 1.0));  // equal in both: dominated
  CHECK_FALSE(filter.acceptable(2.0, 3.0));
  CHECK(filter.acceptable(0.5, 3.0));  // better θ
  CHECK(filter.acceptable(3.0, 0.5));  // better φ

  SECTION("a new entry removes the entries it dominates") {
    filter.add(2.0, 0.0);
    filter.add(0.0, 2.0);
    REQUIRE(filter.size() == 3);
    filter.add(1.0, -1.0);  // dominates (1, 1) and (2, 0), not (0, 2)
    REQUIRE(filter.size() == 2);
    CHECK(filter[0].theta == 0.0);
    CHECK(filter[0].phi == 2.0);
    CHECK(filter[1].theta == 1.0);
    CHECK(filter[1].phi == -1.0);
    CHECK_FALSE(filter.acceptable(1.5, 0.0));
    CHECK(filter.acceptable(0.5, 0.0));
  }
  SECTION("when full, the oldest entry goes") {
    filter.reset();
    for (int k = 0; k <= Filter::capacity; ++k) filter.add(k, -k);  // none dominates another
    REQUIRE(filter.size() == Filter::capacity);
    CHECK(filter[0].theta == 1.0);
    CHECK(filter[Filter::capacity - 1].theta == Filter::capacity);
    CHECK(filter.acceptable(0.5, 0.5));  // only (0, 0) rejected this point
  }
  SECTION("reset empties it") {
    filter.reset();
    CHECK(filter.size() == 0);
    CHECK(filter.acceptable(1.0, 1.0));
  }
}

TEST_CASE("inertia correction: the δ_w sequence of Wächter & Biegler's Algorithm IC",
          "[native][parts][inertia]") {
  using P = AlgorithmParameters;
  const double mu = 0.1;
  InertiaCorrection ic;
  ic.reset();

  // First step of a solve: 0, then δ_w⁰, growing by κ̄_w⁺.
  Perturbation p = ic.first_trial(/*objective=*/true, mu);
  CHECK(p.delta_w == 0.0);
  CHECK(p.delta_c == 0.0);
  ic.first_factorisation(/*factored=*/true);
  REQUIRE(ic.next_trial(p, /*factored=*/true));
  CHECK(p.delta_w == P::delta_w_0);
  CHECK(p.delta_c == 0.0);  // a wrong inertia, not a singular matrix: no δ_c
  REQUIRE(ic.next_trial(p, true));
  CHECK(p.delta_w == P::delta_w_0 * P::kappa_w_plus_bar);
  ic.accept(p);
  CHECK(ic.last_delta_w() == P::delta_w_0 * P::kappa_w_plus_bar);

  // Later steps: 0, then δ_w_last / 3, growing by κ_w⁺.
  const double last = ic.last_delta_w();
  p = ic.first_trial(true, mu);
  CHECK(p.delta_w == 0.0);
  ic.first_factorisation(true);
  REQUIRE(ic.next_trial(p, true));
  CHECK(p.delta_w == last / P::inverse_kappa_w_minus);
  REQUIRE(ic.next_trial(p, true));
  CHECK(p.delta_w == last / P::inverse_kappa_w_minus * P::kappa_w_plus);

  SECTION("a singular matrix adds δ_c = δ̄_c μ^κ_c") {
    Perturbation q = ic.first_trial(true, mu);
    ic.first_factorisation(false);
    REQUIRE(ic.next_trial(q, /*factored=*/false));
    CHECK(q.delta_c == P::delta_c_bar * std::pow(mu, P::kappa_c));
  }
  SECTION("δ_w beyond δ_w_max gives up") {
    Perturbation q = ic.first_trial(true, mu);
    int trials = 0;
    while (ic.next_trial(q, true)) ++trials;
    CHECK(q.delta_w > P::delta_w_max);
    CHECK(trials < P::max_perturbation_trials);
  }
  SECTION("a restoration step leaves δ_w_last alone") {
    Perturbation q = ic.first_trial(/*objective=*/false, mu);
    ic.first_factorisation(false);
    REQUIRE(ic.next_trial(q, false));
    ic.accept(q);
    CHECK(ic.last_delta_w() == last);
    CHECK(ic.singular_iterations() == 0);
  }
  SECTION("after max_degenerate_iterations singular iterations, steps start perturbed") {
    for (int k = 0; k < P::max_degenerate_iterations; ++k) {
      Perturbation q = ic.first_trial(true, mu);
      CHECK(q.delta_w == 0.0);
      ic.first_factorisation(/*factored=*/false);
      REQUIRE(ic.next_trial(q, false));
      ic.accept(q);
    }
    CHECK(ic.singular_iterations() == P::max_degenerate_iterations);
    const double before = ic.last_delta_w();
    const Perturbation q = ic.first_trial(true, mu);
    CHECK(q.delta_w == std::max(P::delta_w_min, before / P::inverse_kappa_w_minus));
    CHECK(q.delta_c == P::delta_c_bar * std::pow(mu, P::kappa_c));
  }
}

TEST_CASE("fraction to the boundary: the longest steps keeping a fraction τ of each distance",
          "[native][parts][fraction]") {
  using namespace mintime::ipm;
  CHECK(fraction_to_boundary_tau(0.5) == AlgorithmParameters::tau_min);
  CHECK(fraction_to_boundary_tau(1e-4) == 1.0 - 1e-4);

  const double inf = std::numeric_limits<double>::infinity();
  BoundBlock b;
  b.resize(4);
  b.lower = {0.0, 0.0, -inf, 0.0};
  b.upper = {1.0, 1.0, 2.0, 0.0};
  b.in_barrier = {1, 1, 1, 0};  // entry 3 is fixed: never limits the step
  const double tau = 0.99;
  std::vector<double> v = {0.5, 0.5, 1.0, 0.0};

  SECTION("primal: the nearest bound along the direction") {
    CHECK(step_to_bounds(b, v, {-1.0, 0.0, 0.0, -100.0}, tau, 1.0) == Approx(tau * 0.5));
    CHECK(step_to_bounds(b, v, {0.0, 2.0, 0.0, 100.0}, tau, 1.0) == Approx(tau * 0.25));
    CHECK(step_to_bounds(b, v, {0.0, 0.0, -1e6, 0.0}, tau, 1.0) == 1.0);  // no lower bound on entry 2
    CHECK(step_to_bounds(b, v, {0.0, 0.0, 4.0, 0.0}, tau, 1.0) == Approx(tau * 0.25));
    CHECK(step_to_bounds(b, v, {0.1, -0.1, 0.1, 0.0}, tau, 1.0) == 1.0);  // a full step stays inside
    CHECK(step_to_bounds(b, v, {-1.0, 0.0, 0.0, 0.0}, tau, 0.1) == 0.1);  // min with the given α
    const double alpha = step_to_bounds(b, v, {-1.0, 0.0, 0.0, 0.0}, tau, 1.0);
    CHECK(v[0] + alpha * -1.0 == Approx((1.0 - tau) * v[0]));  // lands a fraction 1 - τ from the bound
  }
  SECTION("dual: positive multipliers stay positive") {
    const std::vector<double> zl = {1.0, 2.0}, zu = {0.0, 4.0};
    CHECK(step_to_zero(zl, {-2.0, 0.0}, zu, {0.0, 0.0}, tau, 1.0) == Approx(tau * 0.5));
    CHECK(step_to_zero(zl, {0.0, 0.0}, zu, {-1.0, -8.0}, tau, 1.0) ==
          Approx(tau * 0.5));  // zero multiplier: no limit
    CHECK(step_to_zero(zl, {1.0, 1.0}, zu, {1.0, 1.0}, tau, 1.0) == 1.0);
  }
  SECTION("both blocks of the slack formulation") {
    BarrierProblem problem;
    problem.resize(4, 1);
    problem.x_bounds = b;
    problem.s_bounds.lower = {0.0};
    problem.s_bounds.upper = {inf};
    problem.s_bounds.in_barrier = {1};
    Iterate it;
    it.resize(4, 1);
    it.x = v;
    it.s = {1.0};
    Direction d;
    d.resize(4, 1);
    d.x = {-1.0, 0.0, 0.0, 0.0};  // x limits at τ/2
    d.s = {-4.0};                 // s limits at τ/4
    CHECK(primal_step_max(problem, it, d, tau) == Approx(tau * 0.25));
  }
}

namespace {

struct Log {
  std::vector<mintime::IterationSummary> lines;
};
void record(void* context, const mintime::IterationSummary& s) {
  static_cast<Log*>(context)->lines.push_back(s);
}
}  // namespace

TEST_CASE("the iteration callback: one summary per iteration, second-order corrections marked",
          "[native][parts][log]") {
  MaratosNlp nlp;
  mintime::InteriorPoint<MaratosNlp> ipm;
  REQUIRE(ipm.setup(nlp, mintime::KktBackend::EigenLdlt));
  Log log;
  log.lines.reserve(100);
  ipm.set_iteration_callback(&record, &log);
  const double start[2] = {std::cos(0.3), std::sin(0.3)};
  mintime::IpmStart from;
  from.x = start;
  mintime::IpmSettings settings;
  const auto outcome =
      ipm.solve(nlp, from, settings, 1.0, std::chrono::steady_clock::now() + std::chrono::seconds(10));
  REQUIRE(outcome == mintime::IpmOutcome::Converged);
  REQUIRE(static_cast<int>(log.lines.size()) == ipm.iterations());
  int corrections = 0;
  for (std::size_t k = 0; k < log.lines.size(); ++k) {
    CHECK(log.lines[k].iteration == static_cast<int>(k) + 1);
    CHECK(log.lines[k].iterations == log.lines[k].iteration);  // no restoration steps here
    CHECK_FALSE(log.lines[k].restoration_problem);
    corrections += log.lines[k].event == mintime::IterationEvent::SecondOrderCorrection;
  }
  CHECK(corrections == ipm.second_order_corrections());
  CHECK(corrections >= 1);
  CHECK(log.lines.back().theta < 1e-8);
  CHECK(log.lines.back().objective == Approx(-1.0));  // f(1, 0)
}

TEST_CASE("second-order correction: the Maratos step is rejected, its correction accepted",
          "[native][parts][soc]") {
  // One line search on its own, from a point on the circle with the optimal multiplier: the
  // Newton step is tangent to the circle, so the full step raises θ and the filter rejects
  // it; the correction bends it back onto the circle.
  using namespace mintime::ipm;
  MaratosNlp nlp;
  IpmData data;
  data.setup(2, 1, nlp.jacobian_pattern(), nlp.hessian_pattern().nonzeros());
  SearchDirection direction;
  REQUIRE(
      direction.setup(2, 1, nlp.hessian_pattern(), nlp.jacobian_pattern(), mintime::KktBackend::EigenLdlt));
  FilterLineSearch line_search;
  line_search.setup(2, 1);
  data.problem.read_bounds(nlp);
  direction.begin_solve();
  const double angle = 0.3;
  const double start_x[2] = {std::cos(angle), std::sin(angle)};
  mintime::IpmStart start;
  start.x = start_x;
  REQUIRE(initialize(nlp, data, direction.workspace(), start));
  data.it.lambda[0] = -1.5;
  data.update_jtl();
  data.theta_max = AlgorithmParameters::theta_max_fact;  // θ(x₀) ~ 0: max(1, θ₀) = 1
  data.theta_min = AlgorithmParameters::theta_min_fact;
  REQUIRE(nlp.hessian(1.0, data.it.lambda.data(), data.hess.data()));
  REQUIRE(direction.compute(data, data.hess.data(), /*objective=*/true));

  // The full step alone would leave the circle.
  data.make_trial(1.0);
  REQUIRE(data.evaluate_trial(nlp));
  const double theta_full_step = data.trial_theta();
  CHECK(theta_full_step > 1e-3);

  REQUIRE(line_search.search(nlp, data, direction) == LineSearchResult::StepTaken);
  CHECK(data.second_order_corrections == 1);
  const double x = data.it.x[0], y = data.it.x[1];
  CHECK(std::abs(x * x + y * y - 1.0) < 0.1 * theta_full_step);  // back near the circle
  CHECK(std::abs(y) < 0.5 * std::sin(angle));                    // and nearer the optimum (1, 0)
}

TEST_CASE("watchdog: a watch after a run of shortened steps; a failed one puts its start back",
          "[native][parts][watchdog]") {
  using namespace mintime::ipm;
  MaratosNlp nlp;
  IpmData data;
  data.setup(2, 1, nlp.jacobian_pattern(), nlp.hessian_pattern().nonzeros());
  Watchdog watchdog;
  watchdog.setup(2, 1);
  watchdog.reset();
  watchdog.begin_search(0.1);

  // Due after watchdog_shortened_iterations shortened steps in a row; a full step restarts the count.
  for (int k = 0; k + 1 < AlgorithmParameters::watchdog_shortened_iterations; ++k) watchdog.count_step(true);
  CHECK_FALSE(watchdog.due());
  watchdog.count_step(false);
  for (int k = 0; k + 1 < AlgorithmParameters::watchdog_shortened_iterations; ++k) watchdog.count_step(true);
  CHECK_FALSE(watchdog.due());
  watchdog.count_step(true);
  REQUIRE(watchdog.due());

  data.it.x = {0.5, 0.25};
  data.it.lambda = {-1.5};
  data.it.z_L = {0.1, 0.2};
  data.d.x = {1.0, -1.0};
  const FilterAcceptance reference{0.3, 2.0, -1.0, 1e-4, 1e4};
  watchdog.start(data, reference);
  CHECK(watchdog.active());
  CHECK_FALSE(watchdog.due());
  CHECK(watchdog.reference().theta == 0.3);
  CHECK(watchdog.reference().phi == 2.0);

  // At most watchdog_trial_iterations unchecked steps; then the start and its direction come back.
  for (int k = 0; k < AlgorithmParameters::watchdog_trial_iterations; ++k) CHECK(watchdog.another_trial());
  CHECK_FALSE(watchdog.another_trial());
  data.it.x = {9.0, 9.0};
  data.it.lambda = {7.0};
  data.it.z_L = {3.0, 3.0};
  data.d.x = {0.0, 0.0};
  watchdog.give_up(data);
  CHECK_FALSE(watchdog.active());
  CHECK_FALSE(watchdog.due());  // the count starts again from the restored point
  CHECK(data.it.x == std::vector<double>{0.5, 0.25});
  CHECK(data.it.lambda == std::vector<double>{-1.5});
  CHECK(data.it.z_L == std::vector<double>{0.1, 0.2});
  CHECK(data.d.x == std::vector<double>{1.0, -1.0});

  SECTION("a new barrier parameter ends a watch and the count") {
    for (int k = 0; k < AlgorithmParameters::watchdog_shortened_iterations; ++k) watchdog.count_step(true);
    watchdog.start(data, reference);
    watchdog.begin_search(0.1);
    CHECK(watchdog.active());  // same μ: the watch goes on
    watchdog.begin_search(0.02);
    CHECK_FALSE(watchdog.active());
    CHECK_FALSE(watchdog.due());
  }
  SECTION("an accepted full step ends the watch") {
    for (int k = 0; k < AlgorithmParameters::watchdog_shortened_iterations; ++k) watchdog.count_step(true);
    watchdog.start(data, reference);
    watchdog.succeed();
    CHECK_FALSE(watchdog.active());
    CHECK_FALSE(watchdog.due());
  }
}

TEST_CASE("filter reset: cleared after filter_reset_trigger iterations blocked by the filter",
          "[native][parts][filter]") {
  using namespace mintime::ipm;
  using P = AlgorithmParameters;
  Filter filter;
  FilterReset reset;
  reset.begin_solve();
  reset.begin_search(0.1);
  // One iteration whose last rejected trial was dominated by a filter entry, then accepted.
  const auto blocked_iteration = [&] {
    reset.record(TrialVerdict::Filtered, filter);
    return reset.record(TrialVerdict::Accepted, filter);
  };
  filter.add(1.0, 1.0);
  for (int k = 0; k + 1 < P::filter_reset_trigger; ++k) CHECK_FALSE(blocked_iteration());
  CHECK(filter.size() == 1);
  CHECK(blocked_iteration());
  CHECK(filter.size() == 0);
  CHECK(reset.resets() == 1);

  SECTION("a last rejection for too little progress breaks the run") {
    filter.add(1.0, 1.0);
    for (int k = 0; k + 1 < P::filter_reset_trigger; ++k) CHECK_FALSE(blocked_iteration());
    reset.record(TrialVerdict::Filtered, filter);
    reset.record(TrialVerdict::NoProgress, filter);  // the last rejection is not the filter's
    CHECK_FALSE(reset.record(TrialVerdict::Accepted, filter));
    CHECK_FALSE(blocked_iteration());
    CHECK(filter.size() == 1);
  }
  SECTION("a trial above θ_max leaves the last reason as it was") {
    filter.add(1.0, 1.0);
    for (int k = 0; k + 1 < P::filter_reset_trigger; ++k) CHECK_FALSE(blocked_iteration());
    reset.record(TrialVerdict::Filtered, filter);
    reset.record(TrialVerdict::AboveThetaMax, filter);
    CHECK(reset.record(TrialVerdict::Accepted, filter));
  }
  SECTION("a new barrier parameter starts the count again") {
    filter.add(1.0, 1.0);
    for (int k = 0; k + 1 < P::filter_reset_trigger; ++k) CHECK_FALSE(blocked_iteration());
    reset.begin_search(0.02);
    CHECK_FALSE(blocked_iteration());
    CHECK(filter.size() == 1);
  }
  SECTION("at most max_filter_resets per solve") {
    for (int r = 1; r < P::max_filter_resets; ++r)
      for (int k = 0; k < P::filter_reset_trigger; ++k) blocked_iteration();
    CHECK(reset.resets() == P::max_filter_resets);
    filter.add(1.0, 1.0);
    for (int k = 0; k < 2 * P::filter_reset_trigger; ++k) CHECK_FALSE(blocked_iteration());
    CHECK(filter.size() == 1);
    reset.begin_solve();
    CHECK(reset.resets() == 0);
  }
}

TEST_CASE("filter acceptance: the reference point is tested before the filter", "[native][parts][filter]") {
  using namespace mintime::ipm;
  Filter filter;
  filter.add(0.5, 0.5);
  const FilterAcceptance test{/*theta=*/1.0, /*phi=*/1.0, /*slope=*/-1.0, /*theta_min=*/1e-4,
                              /*theta_max=*/10.0};
  bool f_type = true;
  CHECK(test.judge(filter, 1.0, 0.9, 0.4, f_type) == TrialVerdict::Accepted);  // θ down, not dominated
  CHECK_FALSE(f_type);                                                         // θ > θ_min: an h-type step
  CHECK(test.judge(filter, 1.0, 0.9, 0.9, f_type) ==
        TrialVerdict::Filtered);  // θ down, but (0.5, 0.5) dominates
  CHECK(test.judge(filter, 1.0, 1.0, 1.0, f_type) == TrialVerdict::NoProgress);
  CHECK(test.judge(filter, 1.0, 11.0, 0.0, f_type) == TrialVerdict::AboveThetaMax);
}

}  // namespace test_interior_point_parts
