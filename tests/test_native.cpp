// The native interior-point solver: its KKT matrix and backends against dense linear algebra,
// the same optimum as Ipopt on every plant and grid of the paper, the same statuses for
// failures, restoration, second-order corrections and evaluation threads. (The multi-stage
// search and the controller on it are tested in test_multistage.cpp and test_control.cpp.)
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <mintime/plants/zoo.hpp>
#include <random>
#include "catch.hpp"

#include "broken_plant.hpp"
#include "maratos_nlp.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_native {

using mintime::Grid;
using mintime::Integrator;
using mintime::KktBackend;
using mintime::Status;
using mintime::plants::Rocket;
using mintime::plants::Servo;
using mintime::plants::VanDerPol;

namespace {

#ifdef MINTIME_WITHOUT_GPL_SUITESPARSE
const KktBackend all_backends[] = {KktBackend::EigenLdlt, KktBackend::Klu};
#else
const KktBackend all_backends[] = {KktBackend::EigenLdlt, KktBackend::Cholmod, KktBackend::Klu,
                                   KktBackend::Umfpack};
#endif

/// The KKT matrix built independently as a dense matrix in the unpermuted order.
Eigen::MatrixXd dense_kkt(int n, int m, const mintime::SparsityPattern& hp, const std::vector<double>& h,
                          const mintime::SparsityPattern& jp, const std::vector<double>& j,
                          const Eigen::VectorXd& primal, const Eigen::VectorXd& dual) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n + m, n + m);
  for (int e = 0; e < hp.nonzeros(); ++e) {
    const int r = hp.rows[static_cast<std::size_t>(e)], c = hp.cols[static_cast<std::size_t>(e)];
    k(r, c) += h[static_cast<std::size_t>(e)];
    if (r != c) k(c, r) += h[static_cast<std::size_t>(e)];
  }
  for (int e = 0; e < jp.nonzeros(); ++e) {
    const int r = n + jp.rows[static_cast<std::size_t>(e)], c = jp.cols[static_cast<std::size_t>(e)];
    k(r, c) += j[static_cast<std::size_t>(e)];
    k(c, r) += j[static_cast<std::size_t>(e)];
  }
  k.diagonal().head(n) += primal;
  k.diagonal().tail(m) += dual;
  return k;
}

/// `problem` with the paper's forward-Euler setting: one Euler step per interval.
template <class Plant>
mintime::Problem<Plant> forward_euler(mintime::Problem<Plant> problem) {
  problem.integrator = Integrator::Euler;
  problem.substeps = 1;
  return problem;
}

template <class Plant>
mintime::Solution<Plant> native(const mintime::Problem<Plant>& p,
                                KktBackend backend = KktBackend::EigenLdlt) {
  mintime::SolverOptions o(mintime::SolverBackend::Native);
  o.native.linear_solver = backend;
  return mintime::NativeSolver<Plant>(o).solve(p);
}

#ifdef MINTIME_WITH_IPOPT
template <class Plant>
void same_optimum_as_ipopt(const mintime::Problem<Plant>& p) {
  const auto reference = mintime::IpoptSolver<Plant>().solve(p);
  const auto ours = native(p);
  INFO("ipopt: " << mintime::to_string(reference.status) << " T = " << reference.T << "; native: "
                 << mintime::to_string(ours.status) << " T = " << ours.T << " (" << ours.message << ")");
  REQUIRE(reference.status != Status::SolverError);
  CHECK(ours.status == reference.status);  // including solved_inaccurate for the coarse Euler grids
  CHECK(std::abs(ours.T - reference.T) <= 1e-6 * reference.T);
  CHECK(ours.max_violation <= 1e-6);
  CHECK(ours.verification.performed);
  CHECK(ours.verification.passed == reference.verification.passed);
}

#endif
}  // namespace

TEST_CASE("the assembled KKT matrix and every backend agree with dense linear algebra", "[native][kkt]") {
  for (Grid grid : {Grid::Dynamic, Grid::Uniform}) {
    auto problem = mintime::plants::rocket_problem(5, grid);
    problem.interior_checks = 4;  // inequality rows too
    problem.substeps = 5;         // a multiple of interior_checks + 1
    mintime::ShootingNlp<Rocket> nlp(problem, mintime::Derivatives::Exact);
    const int n = nlp.variables(), m = nlp.constraints();
    std::vector<double> x(static_cast<std::size_t>(n)), lambda(static_cast<std::size_t>(m));
    nlp.initial_guess(x.data());
    for (int r = 0; r < m; ++r) lambda[static_cast<std::size_t>(r)] = std::sin(1.0 + r);  // any multipliers
    nlp.set_point(x.data());
    std::vector<double> h(static_cast<std::size_t>(nlp.hessian_pattern().nonzeros()));
    std::vector<double> j(static_cast<std::size_t>(nlp.jacobian_pattern().nonzeros()));
    REQUIRE(nlp.jacobian(j.data()));
    REQUIRE(nlp.hessian(1.0, lambda.data(), h.data()));
    Eigen::VectorXd primal(n), dual(m), rhs(n + m);
    for (int i = 0; i < n; ++i) primal[i] = 0.5 + 0.1 * i;  // Σ + δ_w > 0
    for (int r = 0; r < m; ++r) dual[r] = -1e-3 * (1 + r % 3);
    for (int i = 0; i < n + m; ++i) rhs[i] = std::cos(0.3 * i);
    const Eigen::MatrixXd dense =
        dense_kkt(n, m, nlp.hessian_pattern(), h, nlp.jacobian_pattern(), j, primal, dual);
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues();
    const int expected_negative = static_cast<int>((eigenvalues.array() < 0.0).count());
    const Eigen::VectorXd expected = dense.fullPivLu().solve(rhs);

    for (KktBackend backend : all_backends) {
      INFO(mintime::to_string(grid) << " grid, backend " << mintime::to_string(backend));
      mintime::KktSolver kkt(backend);
      REQUIRE(kkt.build(n, m, nlp.hessian_pattern(), nlp.jacobian_pattern()));
      kkt.matrix().assemble(h.data(), j.data(), primal.data(), dual.data());
      int negative = 0;
      REQUIRE(kkt.factorize(negative));
      if (kkt.reports_inertia()) CHECK(negative == expected_negative);
      else CHECK(negative == -1);
      Eigen::VectorXd step(n + m);
      kkt.solve(rhs.data(), step.data());
      CHECK((dense * step - rhs).norm() <= 1e-9 * rhs.norm());
      CHECK((step - expected).norm() <= 1e-8 * expected.norm());
    }
  }
}

TEST_CASE("the KKT ordering keeps the factor banded: fill grows linearly with the nodes", "[native][kkt]") {
  auto nonzeros_per_node = [](int intervals, Grid grid) {
    auto problem = mintime::plants::rocket_problem(intervals, grid);
    mintime::ShootingNlp<Rocket> nlp(problem, mintime::Derivatives::Exact);
    mintime::KktMatrix kkt;
    kkt.build(nlp.variables(), nlp.constraints(), nlp.hessian_pattern(), nlp.jacobian_pattern(), false);
    Eigen::SimplicialLDLT<mintime::KktMatrix::Matrix, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt;
    ldlt.analyzePattern(kkt.matrix());
    return double(ldlt.matrixL().nestedExpression().nonZeros()) / (intervals + 1);
  };
  for (Grid grid : {Grid::Dynamic, Grid::Uniform}) {
    const double small = nonzeros_per_node(50, grid), large = nonzeros_per_node(800, grid);
    INFO(mintime::to_string(grid) << ": L non-zeros per node " << small << " (51 nodes), " << large
                                  << " (801 nodes)");
    CHECK(large <= 1.25 * small);
  }
}

#ifdef MINTIME_WITH_IPOPT
TEST_CASE("native solver reaches Ipopt's optimum on the paper's plants and grids", "[native][solve]") {
  SECTION("rocket, dynamic grid, 4 nodes") {
    same_optimum_as_ipopt(mintime::plants::rocket_problem(3, Grid::Dynamic));
  }
  SECTION("rocket, uniform grid, 4 nodes") {
    same_optimum_as_ipopt(mintime::plants::rocket_problem(3, Grid::Uniform));
  }
  SECTION("rocket, uniform grid, 76 nodes, forward Euler (the paper's reference)") {
    same_optimum_as_ipopt(forward_euler(mintime::plants::rocket_problem(75, Grid::Uniform)));
  }
  SECTION("Van der Pol, uniform grid, 20 nodes, forward Euler") {
    same_optimum_as_ipopt(forward_euler(mintime::plants::van_der_pol_problem(19, Grid::Uniform)));
  }
  SECTION("Van der Pol, dynamic grid, 5 nodes, 9 interior checks") {
    auto p = mintime::plants::van_der_pol_problem(4, Grid::Dynamic);
    p.interior_checks = 9;
    same_optimum_as_ipopt(p);
  }
  SECTION("servo, dynamic grid, 4 nodes") {
    same_optimum_as_ipopt(mintime::plants::servo_problem(0.0, 1.0, 3));
  }
  SECTION("servo controller problem (RK5 x 10)") {
    same_optimum_as_ipopt(mintime::plants::servo_controller_problem());
  }
}
#endif

TEST_CASE("the watchdog: a model with more intervals than arcs converges without crawling",
          "[native][solve][watchdog]") {
  // The servo's 1 rad move is bang-bang (2 arcs) on 3 intervals, so the interval lengths are
  // not unique: the filter rejected full steps near the optimum and the backtracking took 417
  // iterations from the paper's guess (Ipopt: 74); with the watchdog 186, with the filter
  // reset as well 146.
  const auto p = mintime::plants::servo_controller_problem();
  mintime::NativeSolver<mintime::plants::Servo> solver;
  const auto s = solver.solve(p);
  INFO(mintime::to_string(s.status) << ", " << s.iterations << " iterations, T = " << s.T);
  REQUIRE(mintime::is_success(s.status));
  CHECK(s.iterations < 250);
  CHECK(solver.interior_point().watched_steps() > 0);
  // The optimum of the finer RK5 x 50 model, on which Ipopt agrees (Table I): 0.624841.
  CHECK(std::abs(s.T - 0.624841) < 1e-5);
}

TEST_CASE("the filter reset: the pendulum swing-up solves from the paper's guess",
          "[native][solve][filter]") {
  // From the straight-line guess the first iterations fill the filter with points of low T;
  // the swing-up's steps then trade a larger θ for a lower φ and the filter blocked them: the
  // solve crawled to T = 126 and reported a local infeasibility after 464 iterations (Ipopt,
  // which resets such a filter, 47). T* from tools/zoo_optima (costate shooting, docs/zoo.md).
  const auto zoo = mintime::plants::zoo_pendulum_swing_up();
  mintime::SolverOptions options(mintime::SolverBackend::Native);
  options.cold_start = mintime::ColdStart::PaperGuess;
  const auto s = mintime::NativeSolver<mintime::plants::Pendulum>(options).solve(zoo.problem);
  INFO(mintime::to_string(s.status) << ", " << s.iterations << " iterations, T = " << s.T);
  REQUIRE(mintime::is_success(s.status));
  CHECK(std::abs(s.T - zoo.optimal_time) <= zoo.tolerance * zoo.optimal_time);
  CHECK(s.iterations < 150);
}

TEST_CASE("a 2000-node uniform grid converges in few iterations; the discretisation converges",
          "[native][solve]") {
  // The shared ΔT's pivot is a Schur complement over 2000 intervals whose sign rounding
  // flips; treated as a wrong inertia it regularised the whole Hessian: 146 iterations.
  const auto p = forward_euler(mintime::plants::rocket_problem(1999, Grid::Uniform));
  mintime::NativeSolver<Rocket> solver;
  const auto s = solver.solve(p);
  INFO(mintime::to_string(s.status) << ", " << s.iterations << " iterations, T = " << s.T);
  CHECK(mintime::is_success(s.status));
  CHECK(s.iterations < 80);
  // Independent truth: the continuous optimum, which RK5 x 4 (as RK4 x 50) on the dynamic grid
  // reaches to 1e-8 (7.554110); Euler's first-order error at ΔT = 3.8 ms is of order 1e-4.
  CHECK(std::abs(s.T - 7.55411) < 5e-4);
}

TEST_CASE("every KKT backend gives the same rocket optimum", "[native][solve]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  for (KktBackend backend : all_backends) {
    const auto sol = native(p, backend);
    INFO(mintime::to_string(backend) << ": " << sol.message);
    CHECK(sol.status == Status::Solved);
    CHECK(sol.T == Approx(7.55411).epsilon(1e-5));
    CHECK(sol.verification.passed);
  }
}

TEST_CASE("native warm starts: a solution restarts in one iteration, plans cross between solvers",
          "[native][solve]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  mintime::NativeSolver<Rocket> solver;
  const auto cold = solver.solve(p);
  REQUIRE(cold.status == Status::Solved);
  const auto warm = solver.solve(p, cold);
  CHECK(warm.status == Status::Solved);
  CHECK(warm.iterations <= 2);
  CHECK(warm.T == Approx(cold.T).epsilon(1e-8));
#ifdef MINTIME_WITH_IPOPT
  const auto from_ipopt = solver.solve(p, mintime::IpoptSolver<Rocket>().solve(p));
  CHECK(from_ipopt.status == Status::Solved);
  CHECK(from_ipopt.iterations <= 3);
  CHECK(from_ipopt.T == Approx(cold.T).epsilon(1e-7));
#endif
}

TEST_CASE("an interrupted solve resumes at its barrier parameter, a converged one at the warm start's",
          "[native][solve]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  mintime::SolverOptions o(mintime::SolverBackend::Native);
  o.max_iterations = 2;
  const auto interrupted = mintime::NativeSolver<Rocket>(o).solve(p);
  REQUIRE(interrupted.status == Status::MaxIterations);
  INFO("mu after two iterations from the paper's guess: " << interrupted.barrier_parameter);
  CHECK(interrupted.barrier_parameter > 100.0 * o.warm_start_mu_init);
  CHECK(interrupted.barrier_parameter <= o.mu_init);
  // A solve capped at 0 iterations only poses its start: its μ is the one it started at.
  o.max_iterations = 0;
  mintime::NativeSolver<Rocket> probe(o);
  const auto resumed = probe.solve(p, interrupted);
  CHECK(resumed.status == Status::MaxIterations);
  CHECK(probe.interior_point().mu() == interrupted.barrier_parameter);
  const auto converged = mintime::NativeSolver<Rocket>().solve(p);
  REQUIRE(converged.status == Status::Solved);
  CHECK(converged.barrier_parameter < o.warm_start_mu_init);
  probe.solve(p, converged);
  CHECK(probe.interior_point().mu() == o.warm_start_mu_init);
  // A μ raised further (re-centrings in a stuck solve) resumes at most at the cold start's.
  auto raised = interrupted;
  raised.barrier_parameter = 1e3;
  probe.solve(p, raised);
  CHECK(probe.interior_point().mu() == o.mu_init);
}

TEST_CASE("native failures end with the documented statuses", "[native][status]") {
  const auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  mintime::SolverOptions o(mintime::SolverBackend::Native);
  SECTION("iteration limit") {
    o.max_iterations = 2;
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(p);
    CHECK(sol.status == Status::MaxIterations);
    CHECK(sol.iterations == 2);
    CHECK(sol.primal.size() > 0);  // the iterate is returned for warm starts
  }
  SECTION("wall-clock budget") {
    o.max_wall_seconds = 1e-9;
    CHECK(mintime::NativeSolver<Rocket>(o).solve(p).status == Status::TimeLimit);
  }
  SECTION("an unreachable target is reported as infeasible") {
    auto q = p;
    q.intervals = 1;  // one constant thrust cannot go from rest to rest at s = 10
    q.interval_max = 20.0;
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(q);
    INFO(sol.message);
    CHECK(sol.status == Status::Infeasible);
  }
  SECTION("an unreachable target within the velocity bound and ΔT_max") {
    auto q = p;
    q.interval_max = 1.0;  // 3 s cannot cover 10 m at v <= 1.7
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(q);
    INFO(sol.message);
    CHECK(sol.status == Status::Infeasible);
  }
  SECTION("degenerate: start equals target, the optimum is T = 0 on a vanishing grid") {
    auto q = p;
    q.target << 0.0, 0.0, 0.0;
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(q);
    INFO(sol.message);
    CHECK(mintime::is_success(sol.status));
    CHECK(sol.T < 1e-6);
  }
  SECTION("degenerate: linearly dependent constraints (two identical interval bounds pin T)") {
    auto q = p;
    q.interval_min = q.interval_max = 3.0;  // every ΔT fixed: no freedom in time at all
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(q);
    INFO(sol.message);
    CHECK(sol.status != Status::SolverError);
    CHECK((mintime::is_success(sol.status) || sol.status == Status::Infeasible));
  }
  SECTION("a plant that returns NaN stops cleanly") {
    const auto sol = mintime::NativeSolver<BrokenPlant>(o).solve(broken_plant_problem());
    CHECK(sol.status == Status::EvaluationError);
  }
  SECTION("limited-memory Hessians are refused") {
    o.derivatives = mintime::Derivatives::LimitedMemory;
    const auto sol = mintime::NativeSolver<Rocket>(o).solve(p);
    CHECK(sol.status == Status::InvalidOptions);
    CHECK(sol.message.find("derivatives") != std::string::npos);
  }
  SECTION("invalid problems are refused") {
    auto q = p;
    q.intervals = 0;
    CHECK(mintime::NativeSolver<Rocket>(o).solve(q).status == Status::InvalidProblem);
  }
}

TEST_CASE("the elastic restoration problem: its start and derivatives against finite differences",
          "[native][restoration]") {
  auto p = mintime::plants::rocket_problem(3, Grid::Dynamic);
  p.integrator = Integrator::RK4;
  p.substeps = 10;
  mintime::ShootingNlp<Rocket> nlp(p, mintime::Derivatives::Exact);
  mintime::RestorationNlp<mintime::ShootingNlp<Rocket>> resto;
  resto.setup(nlp);
  const int n = nlp.variables(), m = nlp.constraints(), N = resto.variables();
  REQUIRE(N == n + 2 * m);
  std::vector<double> x_r(static_cast<std::size_t>(n)), g_r(static_cast<std::size_t>(m)),
      z(static_cast<std::size_t>(N));
  nlp.initial_guess(x_r.data());
  nlp.set_point(x_r.data());
  REQUIRE(nlp.constraints(g_r.data()));
  const double mu = 0.1;
  resto.begin(x_r.data(), g_r.data(), mu, mu, 1000.0, z.data());
  // The start: x = x_r, p - n = each row's violation, p and n positive.
  std::vector<double> g(static_cast<std::size_t>(m));
  resto.set_point(z.data());
  REQUIRE(resto.constraints(g.data()));
  for (int r = 0; r < m; ++r) {
    const double pr = z[static_cast<std::size_t>(n + r)], nr = z[static_cast<std::size_t>(n + m + r)];
    CHECK(pr > 0.0);
    CHECK(nr > 0.0);
    CHECK(pr - nr == Approx(resto.violation(r, g_r[static_cast<std::size_t>(r)])).margin(1e-12));
    CHECK(resto.violation(r, g[static_cast<std::size_t>(r)]) == Approx(0.0).margin(1e-12));
  }
  // A point away from the start, then gradient, Jacobian and Lagrangian Hessian by central differences.
  for (int i = 0; i < N; ++i) z[static_cast<std::size_t>(i)] += 0.01 * std::sin(1.0 + i);
  const auto values = [&](const std::vector<double>& at, double& f, std::vector<double>& c) {
    resto.set_point(at.data());
    f = resto.objective();
    REQUIRE(resto.constraints(c.data()));
  };
  std::vector<double> lambda(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) lambda[static_cast<std::size_t>(r)] = 0.3 * std::cos(2.0 + r);
  const double sigma = 0.7;
  const auto lagrangian_gradient = [&](const std::vector<double>& at) {
    resto.set_point(at.data());
    std::vector<double> grad(static_cast<std::size_t>(N)),
        jac(static_cast<std::size_t>(resto.jacobian_pattern().nonzeros()));
    resto.objective_gradient(grad.data());
    REQUIRE(resto.jacobian(jac.data()));
    Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(grad.data(), N);
    const auto& jp = resto.jacobian_pattern();
    for (int k = 0; k < jp.nonzeros(); ++k)
      out(jp.cols[static_cast<std::size_t>(k)]) +=
          lambda[static_cast<std::size_t>(jp.rows[static_cast<std::size_t>(k)])] *
          jac[static_cast<std::size_t>(k)];
    return out;
  };
  resto.set_point(z.data());
  std::vector<double> grad(static_cast<std::size_t>(N)),
      jac(static_cast<std::size_t>(resto.jacobian_pattern().nonzeros()));
  std::vector<double> hess(static_cast<std::size_t>(resto.hessian_pattern().nonzeros()));
  resto.objective_gradient(grad.data());
  REQUIRE(resto.jacobian(jac.data()));
  REQUIRE(resto.hessian(sigma, lambda.data(), hess.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, N), H = Eigen::MatrixXd::Zero(N, N);
  const auto& jp = resto.jacobian_pattern();
  for (int k = 0; k < jp.nonzeros(); ++k)
    J(jp.rows[static_cast<std::size_t>(k)], jp.cols[static_cast<std::size_t>(k)]) +=
        jac[static_cast<std::size_t>(k)];
  const auto& hp = resto.hessian_pattern();
  for (int k = 0; k < hp.nonzeros(); ++k) {
    const int r = hp.rows[static_cast<std::size_t>(k)], c = hp.cols[static_cast<std::size_t>(k)];
    H(r, c) += hess[static_cast<std::size_t>(k)];
    if (r != c) H(c, r) += hess[static_cast<std::size_t>(k)];
  }
  const double h = 1e-6;
  double f_plus = 0.0, f_minus = 0.0;
  std::vector<double> c_plus(static_cast<std::size_t>(m)), c_minus(static_cast<std::size_t>(m));
  for (int i = 0; i < N; ++i) {
    std::vector<double> zp = z, zm = z;
    zp[static_cast<std::size_t>(i)] += h;
    zm[static_cast<std::size_t>(i)] -= h;
    values(zp, f_plus, c_plus);
    values(zm, f_minus, c_minus);
    INFO("variable " << i);
    CHECK(grad[static_cast<std::size_t>(i)] ==
          Approx((f_plus - f_minus) / (2 * h)).epsilon(1e-6).margin(1e-6));
    for (int r = 0; r < m; ++r)
      CHECK(J(r, i) ==
            Approx((c_plus[static_cast<std::size_t>(r)] - c_minus[static_cast<std::size_t>(r)]) / (2 * h))
                .epsilon(1e-6)
                .margin(1e-6));
    const Eigen::VectorXd column = (lagrangian_gradient(zp) - lagrangian_gradient(zm)) / (2 * h);
    for (int k = 0; k < N; ++k) CHECK(H(k, i) == Approx(column(k)).epsilon(1e-5).margin(1e-5));
  }
}

TEST_CASE("restoration grows intervals that collapsed far from the target (elastic problem)",
          "[native][restoration]") {
  // From this start the barrier steps shrink every ΔT of the 5-node Van der Pol grid to
  // ~1e-3 s while the target is still 0.7 away; Gauss–Newton steps on the constraints alone
  // cannot grow them against the bounds, and the solve used to end "infeasible". The elastic
  // restoration gets out and the solve reaches the optimum that Ipopt 3.11 finds from here
  // with its own restoration phase, T = 3.1990619 (Ipopt 3.14 ends "infeasible" instead).
  auto p = mintime::plants::van_der_pol_problem(4);
  p.substeps = 20;
  p.interior_checks = 4;
  p.interval_max = 5.0;
  p.start << 0.85745007845136723, -0.38727263308506399;
  p.target << 1.1043106457974532, 0.0;
  const double reference_T = 3.1990619;
  const auto ours = native(p);
  INFO("native: " << mintime::to_string(ours.status) << " T = " << ours.T << " (" << ours.message << ")");
  CHECK(ours.status == Status::Solved);
  CHECK(ours.verification.passed);
  CHECK(ours.max_violation <= 1e-6);
  // The optimum is flat here: the two solvers stop 2e-6 apart in T (the native one lower).
  CHECK(std::abs(ours.T - reference_T) <= 1e-5 * reference_T);
}

#ifdef MINTIME_WITH_IPOPT
TEST_CASE("random Van der Pol problems: the native solver verifies at least as many as Ipopt",
          "[native][restoration]") {
  // 40 seeded start/target pairs on the 5-node grid (as benchmarks/stress draws them), one in
  // ten unreachable through ΔT_max. Before the elastic restoration the native solver solved
  // 17 of them and Ipopt 23; now 28. Every success has passed the solvers' re-simulation.
  std::mt19937 rng(7);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto draw = [&](double lo, double hi) {
    const double r = uniform(0.0, 1.0);
    return r < 0.1 ? lo : r < 0.2 ? hi : uniform(lo, hi);
  };
  mintime::IpoptSolver<VanDerPol> ipopt;
  mintime::NativeSolver<VanDerPol> ours;
  int ipopt_solved = 0, native_solved = 0;
  for (int i = 0; i < 40; ++i) {
    auto p = mintime::plants::van_der_pol_problem(4);
    p.substeps = 20;
    p.interior_checks = 4;
    p.interval_max = i % 10 == 9 ? 0.05 : 5.0;
    const double x0 = draw(-1.5, 1.5), v0 = draw(-0.8, 0.8), x1 = draw(-1.5, 1.5);
    p.start << x0, v0;
    p.target << x1, 0.0;
    const auto a = ipopt.solve(p);
    const auto b = ours.solve(p);
    ipopt_solved += mintime::is_success(a.status);
    native_solved += mintime::is_success(b.status);
    INFO("case " << i << ": native " << mintime::to_string(b.status) << " (" << b.message << ")");
    if (mintime::is_success(b.status)) {
      CHECK(b.verification.passed);
      CHECK(b.max_violation <= 1e-6);
    } else {
      CHECK_FALSE(b.message.empty());
    }
    if (p.interval_max < 1.0) CHECK_FALSE(mintime::is_success(b.status));
  }
  INFO("verified successes: Ipopt " << ipopt_solved << ", native " << native_solved << " of 40");
  CHECK(native_solved >= ipopt_solved);
}
#endif

TEST_CASE("second-order corrections: the Maratos example converges in Newton steps",
          "[native][line_search]") {
  int total_iterations = 0;
  for (double angle : {0.3, 0.05, 1e-3}) {
    INFO("start on the circle at angle " << angle);
    MaratosNlp nlp;
    mintime::InteriorPoint<MaratosNlp> ipm;
    REQUIRE(ipm.setup(nlp, KktBackend::EigenLdlt));
    const double start[2] = {std::cos(angle), std::sin(angle)};
    mintime::IpmStart from;
    from.x = start;
    const mintime::SolverOptions options(mintime::SolverBackend::Native);
    const auto outcome =
        ipm.solve(nlp, from, options, 1.0, std::chrono::steady_clock::now() + std::chrono::seconds(10));
    REQUIRE(outcome == mintime::IpmOutcome::Converged);
    CHECK(std::abs(ipm.x()[0] - 1.0) < 1e-8);
    CHECK(std::abs(ipm.x()[1]) < 1e-8);
    CHECK(std::abs(ipm.lambda(0) + 1.5) < 1e-6);
    CHECK(ipm.second_order_corrections() >= 1);
    total_iterations += ipm.iterations();
  }
  // Corrected full steps instead of halved ones: 4 + 2 + 1 iterations (14 without corrections).
  CHECK(total_iterations <= 9);
}

namespace {
/// A cold and a warm solve with `threads` evaluation threads.
template <class Solver, class Plant>
std::pair<mintime::Solution<Plant>, mintime::Solution<Plant>> solve_with_threads(
    const mintime::Problem<Plant>& p, int threads) {
  mintime::SolverOptions o;
  o.threads = threads;
  Solver solver(o);
  auto cold = solver.solve(p);
  auto moved = p;
  moved.start = p.start + 0.01 * Eigen::Matrix<double, Plant::nx, 1>::Ones();
  auto warm = solver.solve(moved, cold);
  return {cold, warm};
}

template <class Plant>
void same_solves_on_one_and_two_threads(const mintime::Problem<Plant>& p) {
  if (mintime::effective_threads(2) < 2) {
    WARN("one CPU available: threads = 2 runs on one thread here, nothing to compare");
    return;
  }
  using Native = mintime::NativeSolver<Plant>;
  const auto one = solve_with_threads<Native>(p, 1);
  const auto two = solve_with_threads<Native>(p, 2);
  for (const auto* s : {&one.first, &one.second})  // coarse Euler grids fail the re-simulation check
    REQUIRE((mintime::is_success(s->status) || s->status == Status::SolvedInaccurate));
  CHECK(two.first.status == one.first.status);
  CHECK(two.first.iterations == one.first.iterations);
  CHECK(two.first.primal == one.first.primal);  // bit-identical: same code, same summation order
  CHECK(two.second.iterations == one.second.iterations);
  CHECK(two.second.primal == one.second.primal);
}
}  // namespace

TEST_CASE("evaluation threads change nothing but the time: bit-identical solves", "[native][parallel]"){
    // Every interval on its own thread-safe edge, the Hessian blocks summed in interval order:
    // threads = 2 must reproduce threads = 1 exactly (run under TSan in CI).
    SECTION("rocket, dynamic grid (adjoint Hessians, a fixed-start interval)"){
        same_solves_on_one_and_two_threads(mintime::plants::rocket_problem(3));
}  // namespace test_native
SECTION("rocket, uniform grid (every interval writes the shared length's Hessian slot)") {
  same_solves_on_one_and_two_threads(mintime::plants::rocket_problem(3, Grid::Uniform));
}
SECTION("rocket, 300-node uniform Euler grid (chunks of intervals)") {
  same_solves_on_one_and_two_threads(forward_euler(mintime::plants::rocket_problem(299, Grid::Uniform)));
}
SECTION("Van der Pol with interior checks (Jet2 Hessians, check rows)") {
  auto p = mintime::plants::van_der_pol_problem(4);
  p.interior_checks = 9;
  p.substeps = 20;
  same_solves_on_one_and_two_threads(p);
}
#ifdef MINTIME_WITH_IPOPT
SECTION("Ipopt with two evaluation threads") {
  using Ipopt = mintime::IpoptSolver<Rocket>;
  const auto one = solve_with_threads<Ipopt>(mintime::plants::rocket_problem(3), 1);
  const auto two = solve_with_threads<Ipopt>(mintime::plants::rocket_problem(3), 2);
  REQUIRE(mintime::is_success(one.first.status));
  CHECK(two.first.iterations == one.first.iterations);
  CHECK(two.first.primal == one.first.primal);
}
#endif
}

TEST_CASE("real-time iteration: the feedback is the exact solution's first-order update", "[native][rti]") {
  // The rocket's optimum depends smoothly on its start: one Newton step from the plan at the
  // predicted start, moved to the measured one, must match a full re-solve there up to
  // O(δ²). A wrong start sensitivity would leave an O(δ) error.
  const auto p = mintime::plants::rocket_problem(3);
  mintime::NativeSolver<Rocket> solver;
  const auto plan = solver.solve(p);
  REQUIRE(plan.status == Status::Solved);
  mintime::Solution<Rocket> prepared, fed;

  REQUIRE(solver.prepare_into(p, &plan, 0, prepared));
  CHECK(solver.prepared());
  CHECK(solver.feedback_into(p.start, fed) == 1.0);
  CHECK_FALSE(solver.prepared());
  CHECK(fed.status == Status::MaxIterations);
  CHECK(std::abs(fed.T - plan.T) < 1e-4);
  CHECK(std::abs(fed.u[0](0) - plan.u[0](0)) < 1e-4);

  double errors[2];
  for (int i = 0; i < 2; ++i) {
    const double delta = 0.01 * (i + 1);
    Eigen::Vector3d measured = p.start;
    measured(0) += delta;
    measured(1) += delta;
    auto moved = p;
    moved.start = measured;
    const auto exact = solver.solve(moved, plan);
    REQUIRE(exact.status == Status::Solved);
    REQUIRE(solver.prepare_into(p, &plan, 0, prepared));
    const double alpha = solver.feedback_into(measured, fed);
    CHECK(alpha == 1.0);
    CHECK((fed.s.front() - measured).norm() == 0.0);
    errors[i] = std::abs(fed.T - exact.T);
    INFO("delta " << delta << ": feedback T " << fed.T << ", re-solved T " << exact.T);
    CHECK(errors[i] < 0.5 * delta * delta);  // O(δ²); a wrong sensitivity leaves ~1.5·δ
  }
  // The plan it started from was itself converged only to the tolerance, so the error ratio
  // is not exactly 4.
  INFO("errors " << errors[0] << ", " << errors[1]);
  CHECK(errors[1] > 2.0 * errors[0]);

  // Without a preparation there is nothing to feed back.
  CHECK(solver.feedback_into(p.start, fed) == 0.0);
  CHECK(fed.status == Status::SolverError);
}

}  // namespace test_native
