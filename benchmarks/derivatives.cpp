// benchmarks/derivatives — cost of one interval's values, Jacobian and Hessians.
//
//   build/benchmarks/derivatives [--repeats N] [--out FILE.json]
//
// Compares the second-order backends on the paper's plants: the hand-written Jet2, the
// second-order adjoint (forward tangents + weighted backward sweep; the library's choice
// from nz = 5 on), Eigen's nested AutoDiffScalar and central finite differences; first
// order (Eigen AutoDiff) and plain values for scale. Medians of batches, in microseconds.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace {

template <class F>
bench::Samples time_us(F&& f, int repeats) {
  bench::Samples s;
  constexpr int batch = 20;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < batch; ++i) f();
    s.add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / batch);
  }
  return s;
}

template <class Plant>
bench::Json compare(const char* name, const mintime::Problem<Plant>& p, int repeats) {
  using Eval = mintime::IntervalEvaluation<Plant>;
  Eval eval(p.interior_checks);
  typename Eval::Z z;
  z.template head<Plant::nx>() = p.start + 0.1 * (p.target - p.start);
  z.template segment<Plant::nu>(Plant::nx).setConstant(0.3);
  z(Eval::nz - 1) = p.time_guess / p.intervals;
  bool ok = true;
  auto run = [&](auto&& f) { return time_us([&] { ok = f() && ok; }, repeats); };
  using mintime::DerivativeOrder;
  using mintime::Derivatives;
  const auto values = run([&] {
    return mintime::evaluate_interval(p.plant, p.integrator, p.substeps, z, DerivativeOrder::Values,
                                      Derivatives::Exact, eval);
  });
  const auto first = run([&] {
    return mintime::evaluate_interval(p.plant, p.integrator, p.substeps, z, DerivativeOrder::First,
                                      Derivatives::Exact, eval);
  });
  const auto jet = run([&] { return mintime::second_order_jet(p.plant, p.integrator, p.substeps, z, eval); });
  const auto eigen =
      run([&] { return mintime::second_order_eigen_autodiff(p.plant, p.integrator, p.substeps, z, eval); });
  const auto fd = run([&] {
    return mintime::evaluate_interval(p.plant, p.integrator, p.substeps, z, DerivativeOrder::Second,
                                      Derivatives::FiniteDifference, eval);
  });
  // The second-order adjoint: tangents and tape forward, then the weighted backward sweep.
  mintime::IntervalAdjoint<Plant> adjoint;
  using State = typename Eval::State;
  const State weights = State::Constant(0.5);
  const std::vector<State> check_weights(static_cast<std::size_t>(p.interior_checks), State::Constant(0.1));
  typename Eval::Hessian H;
  const auto adj = run([&] {
    const bool finite = adjoint.forward(p.plant, p.integrator, p.substeps, z, eval);
    adjoint.hessian(weights, check_weights.empty() ? nullptr : check_weights.data(), H);
    return finite && std::isfinite(H(0, 0));  // H used: the sweep cannot be optimised away
  });
  std::fprintf(stderr,
               "%-40s values %7.2f us | first (Eigen AutoDiff) %7.2f | second: Jet2 %7.2f, adjoint %7.2f, "
               "Eigen nested %7.2f (x%.1f), FD %7.2f\n",
               name, values.median(), first.median(), jet.median(), adj.median(), eigen.median(),
               eigen.median() / jet.median(), fd.median());
  bench::Json o;
  o["all_finite"] = ok;
  o["integrator"] = mintime::to_string(p.integrator);
  o["substeps"] = p.substeps;
  o["interior_checks"] = p.interior_checks;
  o["values_us"] = values.json();
  o["first_order_eigen_autodiff_us"] = first.json();
  o["second_order_jet2_us"] = jet.json();
  o["second_order_eigen_nested_autodiff_us"] = eigen.json();
  o["second_order_finite_difference_us"] = fd.json();
  o["second_order_adjoint_us"] = adj.json();
  o["jet2_over_adjoint"] = jet.median() / adj.median();
  o["eigen_over_jet2"] = eigen.median() / jet.median();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 200;
  std::string out;
  if (!bench::parse(argc, argv, {{"--repeats", &repeats}}, out)) return 2;
  repeats = std::max(1, repeats);
  auto vdp = mintime::plants::van_der_pol_problem(4);
  vdp.interior_checks = 9;
  auto rocket_euler = mintime::plants::rocket_problem(75, mintime::Grid::Uniform);
  rocket_euler.integrator = mintime::Integrator::Euler;
  rocket_euler.substeps = 1;
  auto rocket_rk4 = mintime::plants::rocket_problem();
  rocket_rk4.integrator = mintime::Integrator::RK4;
  rocket_rk4.substeps = 50;
  bench::Json cases;
  cases["rocket_rk4_50"] = compare("rocket, RK4 x50", rocket_rk4, repeats);
  cases["rocket_rk5_4"] = compare("rocket, RK5 x4 (the default)", mintime::plants::rocket_problem(), repeats);
  cases["rocket_euler_1"] = compare("rocket, Euler x1", rocket_euler, repeats);
  cases["van_der_pol_rk4_50_checks_9"] = compare("Van der Pol, RK4 x50, 9 checks", vdp, repeats);
  cases["servo_rk5_50"] = compare("servo, RK5 x50", mintime::plants::servo_problem(0, 2), repeats);
  bench::Json root;
  root["benchmark"] = "derivatives";
  root["unit"] = "microseconds per interval evaluation";
  root["cases"] = cases;
  bench::emit(root, out);
  return 0;
}
