// Real-time hygiene: a warm-started controller step allocates nothing in the library's code.
//
// This executable replaces the global operator new and interposes malloc (the C libraries,
// SuiteSparse included, allocate with malloc), so it is its own test binary and is not run
// under the sanitizers. Each operator-new allocation is attributed to the library or to
// Ipopt by mintime::in_foreign_code(): the Ipopt adapter marks its calls into Ipopt and
// Ipopt's callbacks into the library. The native solver must not allocate at all, not even
// through malloc.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mintime/mintime.hpp>
#include <mintime/plants/paper_plants.hpp>
#include <new>
#include <thread>
#include "catch.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
thread_local bool counting = false;
thread_local long own_allocations = 0;
thread_local long foreign_allocations = 0;
thread_local long malloc_calls = 0;  // every malloc/calloc/realloc, operator new included
// The same count over every thread (the evaluation pool's helpers included).
std::atomic<bool> counting_all_threads{false};
std::atomic<long> all_threads_malloc_calls{0};

void count_malloc() {
  if (counting) ++malloc_calls;
  if (counting_all_threads.load(std::memory_order_relaxed))
    all_threads_malloc_calls.fetch_add(1, std::memory_order_relaxed);
}

void* counted(std::size_t size) {
  if (counting) (mintime::in_foreign_code() ? foreign_allocations : own_allocations)++;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

struct AllocationWindow {
  AllocationWindow() {
    own_allocations = foreign_allocations = malloc_calls = 0;
    counting = true;
  }
  ~AllocationWindow() { counting = false; }
};

struct AllThreadsAllocationWindow {
  AllThreadsAllocationWindow() {
    all_threads_malloc_calls = 0;
    counting_all_threads = true;
  }
  ~AllThreadsAllocationWindow() { counting_all_threads = false; }
};
}  // namespace

extern "C" void* malloc(std::size_t size) {
  count_malloc();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  count_malloc();
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  count_malloc();
  return __libc_realloc(p, size);
}

void* operator new(std::size_t size) { return counted(size); }
void* operator new[](std::size_t size) { return counted(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using mintime::plants::Rocket;
using mintime::plants::Servo;

TEST_CASE("the allocation counter sees the library's allocations", "[realtime]") {
  long own = 0;
  {
    AllocationWindow window;
    std::vector<double> v(100);
    own = own_allocations;
    v[0] = 1.0;
  }
  CHECK(own == 1);  // the counter works, so a zero below means something
}

#ifdef MINTIME_WITH_IPOPT
TEST_CASE("warm-started servo controller steps allocate nothing in the library's code", "[realtime][servo]") {
  mintime::ControllerOptions<Servo> options(mintime::SolverBackend::Ipopt);
  options.regulation.state_scale << 1.0, 5.0;
  options.budgets.step_seconds = 10.0;  // iteration budgets: the same path on a loaded machine
  options.solver.max_iterations = 8;
  mintime::Controller<Servo> controller(mintime::plants::servo_controller_problem(), options);

  Servo truth;
  truth.J *= 1.15;
  Eigen::Vector2d x(0.0, 0.0);
  const Eigen::Vector2d target(1.0, 0.0);
  const double dt = 0.005;
  long own = 0, foreign = 0;
  int warm_steps = 0, optimal = 0;
  // 1.5 s for a 0.62 s move: with a 15 % heavier plant the loop overshoots and settles back
  // within about 0.6 s more, on steps capped at 8 iterations, whose path moves with the last
  // bits of the derivatives.
  for (int k = 0; k < 300; ++k) {
    mintime::ControlStep<Servo> step;
    {
      AllocationWindow window;
      step = controller.step(x, target, k * dt);
      if (k >= 2) {  // step 0 is cold, step 1 sizes the reused buffers
        own += own_allocations;
        foreign += foreign_allocations;
      }
    }
    if (k >= 2) {
      ++warm_steps;
      if (step.status == mintime::StepStatus::Optimal) ++optimal;
    }
    x = mintime::integrate_interval(truth, mintime::Integrator::RK5, x, step.u, dt, 5);
  }
  WARN("servo: " << warm_steps << " warm steps (" << optimal << " optimal), library allocations " << own
                 << ", Ipopt allocations " << foreign << " (" << foreign / warm_steps << " per step)");
  CHECK(optimal > warm_steps / 2);  // the steps really solved
  CHECK(foreign > 0);               // Ipopt ran inside the window
  CHECK(own == 0);
  CHECK((x - target).cwiseAbs().maxCoeff() < 0.01);
}
#endif

#ifdef MINTIME_WITH_IPOPT
TEST_CASE("warm-started rocket controller steps allocate nothing in the library's code",
          "[realtime][rocket]") {
  mintime::ControllerOptions<Rocket> options(mintime::SolverBackend::Ipopt);
  options.sample_time = 0.1;
  options.budgets.step_seconds = 10.0;
  options.solver.max_iterations = 20;
  mintime::Controller<Rocket> controller(mintime::plants::rocket_problem(3), options);
  Eigen::Vector3d x(0.0, 0.0, 1.0);
  const Eigen::Vector3d target(10.0, 0.0, 0.0);
  long own = 0;
  int warm_steps = 0;
  for (int k = 0; k < 40; ++k) {
    mintime::ControlStep<Rocket> step;
    {
      AllocationWindow window;
      step = controller.step(x, target, k * 0.1);
      if (k >= 2) own += own_allocations;
    }
    if (k >= 2) ++warm_steps;
    x = mintime::integrate_interval(Rocket{}, mintime::Integrator::RK4, x, step.u, 0.1, 20);
  }
  CHECK(warm_steps == 38);
  CHECK(own == 0);
}
#endif

#ifdef MINTIME_WITH_IPOPT
TEST_CASE("IpoptSolver::solve_into reuses the solution's buffers", "[realtime]") {
  auto problem = mintime::plants::rocket_problem(3);
  mintime::IpoptSolver<Rocket> solver;
  mintime::Solution<Rocket> first = solver.solve(problem);
  REQUIRE(mintime::is_success(first.status));
  mintime::Solution<Rocket> out;
  solver.solve_into(problem, &first, out);  // sizes `out`
  long own = 0;
  {
    AllocationWindow window;
    solver.solve_into(problem, &first, out);
    own = own_allocations;
  }
  CHECK(mintime::is_success(out.status));
  CHECK(out.T == Approx(first.T).epsilon(1e-6));
  CHECK(own == 0);
}
#endif

/// malloc calls, as `Window` counts them, of a warm native re-solve of the 4-node rocket
/// from a new start (after a cold solve and a warm solve that sizes `out`).
template <class Window, class Calls>
long warm_native_resolve_mallocs(const mintime::SolverOptions& options, Calls calls_so_far,
                                 mintime::Solution<Rocket>& out) {
  mintime::NativeSolver<Rocket> solver(options);
  auto problem = mintime::plants::rocket_problem(3);
  const mintime::Solution<Rocket> first = solver.solve(problem);
  REQUIRE(mintime::is_success(first.status));
  solver.solve_into(problem, &first, out);  // sizes `out`
  problem.start << 0.05, 0.02, 0.999;       // a new measurement: a real re-solve
  Window window;
  solver.solve_into(problem, &first, out);
  return calls_so_far();
}

TEST_CASE("a warm-started native solve allocates nothing, not even in SuiteSparse", "[realtime][native]") {
#ifdef MINTIME_WITHOUT_GPL_SUITESPARSE
  for (mintime::KktBackend backend : {mintime::KktBackend::EigenLdlt, mintime::KktBackend::Klu}) {
#else
  for (mintime::KktBackend backend :
       {mintime::KktBackend::EigenLdlt, mintime::KktBackend::Cholmod, mintime::KktBackend::Klu}) {
#endif
    INFO("backend " << mintime::to_string(backend));
    mintime::SolverOptions o(mintime::SolverBackend::Native);
    o.native.linear_solver = backend;
    mintime::Solution<Rocket> out;
    const long calls = warm_native_resolve_mallocs<AllocationWindow>(
        o, [] { return malloc_calls; }, out);
    CHECK(mintime::is_success(out.status));
    CHECK(out.iterations >= 1);
    CHECK(calls == 0);
  }
}

TEST_CASE("a warm-started native solve on two evaluation threads allocates nothing on any thread",
          "[realtime][native]") {
  {  // the all-threads counter sees an allocation made on the pool's helper thread
    mintime::ParallelFor pool(2);
    const auto caller = std::this_thread::get_id();
    bool counted_on_helper = false;
    for (int attempt = 0; attempt < 50 && !counted_on_helper; ++attempt) {
      std::atomic<bool> helper_allocated{false};
      long calls = 0;
      {
        AllThreadsAllocationWindow window;
        pool.run(2, [&](int) {
          std::this_thread::sleep_for(std::chrono::milliseconds(2));  // time for the helper to claim one
          if (std::this_thread::get_id() != caller) {
            void* volatile p = std::malloc(64);  // volatile: the pair must not be optimised away
            std::free(p);
            helper_allocated = true;
          }
        });
        calls = all_threads_malloc_calls.load();
      }
      counted_on_helper = helper_allocated && calls >= 1;
    }
    CHECK(counted_on_helper);
  }
  mintime::SolverOptions o(mintime::SolverBackend::Native);
  o.threads = 2;  // the pool and its helper are created in the first solve
  mintime::Solution<Rocket> out;
  const long calls = warm_native_resolve_mallocs<AllThreadsAllocationWindow>(
      o, [] { return all_threads_malloc_calls.load(); }, out);
  CHECK(mintime::is_success(out.status));
  CHECK(out.iterations >= 1);
  CHECK(calls == 0);
}

TEST_CASE("native controller steps at 1 kHz allocate nothing", "[realtime][native][servo]") {
  mintime::ControllerOptions<Servo> options(mintime::SolverBackend::Native);
  options.regulation.state_scale << 1.0, 5.0;
  options.budgets.step_seconds = 10.0;
  options.solver.max_iterations = 8;
  mintime::Controller<Servo> controller(mintime::plants::servo_controller_problem(), options);
  Eigen::Vector2d x(0.0, 0.0);
  const Eigen::Vector2d target(1.0, 0.0);
  long calls = 0;
  int solved = 0;
  for (int k = 0; k < 1000; ++k) {
    mintime::ControlStep<Servo> step;
    {
      AllocationWindow window;
      step = controller.step(x, target, k * 1e-3);
      if (k >= 2) calls += malloc_calls;
    }
    // 8 iterations per step: some steps end early (their iterate is applied or continued).
    if (step.status == mintime::StepStatus::Optimal || step.status == mintime::StepStatus::EarlyTerminated)
      ++solved;
    x = mintime::integrate_interval(Servo{}, mintime::Integrator::RK5, x, step.u, 1e-3, 1);
  }
  CHECK(solved > 950);
  CHECK(calls == 0);
  CHECK((x - target).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("real-time iteration steps at 1 kHz allocate nothing", "[realtime][native][servo][rti]") {
  mintime::ControllerOptions<Servo> options(mintime::SolverBackend::Native);
  options.regulation.state_scale << 1.0, 5.0;
  options.budgets.step_seconds = 10.0;
  options.solver.max_iterations = 8;
  options.sample_time = 1e-3;
  options.real_time.enabled = true;
  mintime::Controller<Servo> controller(mintime::plants::servo_controller_problem(), options);
  Eigen::Vector2d x(0.0, 0.0);
  const Eigen::Vector2d target(1.0, 0.0);
  long calls = 0;
  int rti = 0;
  for (int k = 0; k < 1000; ++k) {
    mintime::ControlStep<Servo> step;
    {
      AllocationWindow window;
      step = controller.feedback(x, target, k * 1e-3);
      controller.prepare();
      if (k >= 3) calls += malloc_calls;
    }
    rti += step.status == mintime::StepStatus::RealTimeIteration;
    x = mintime::integrate_interval(Servo{}, mintime::Integrator::RK5, x, step.u, 1e-3, 1);
  }
  CHECK(rti > 800);  // the others are full solves where an active set changed (see real_time.min_step)
  CHECK(calls == 0);
  CHECK((x - target).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("plant parameters changed between native steps take effect and allocate nothing",
          "[realtime][native][servo]") {
  // The servo's inertia is 15 % higher than the model's; at 0.3 s the controller learns it.
  // (With 8 iterations per step a warm solve near the target fails once and the step after
  // that Fallback allocates inside the native solver: a known gap, see docs/reliability.md.)
  mintime::ControllerOptions<Servo> options(mintime::SolverBackend::Native);
  options.regulation.state_scale << 1.0, 5.0;
  options.budgets.step_seconds = 10.0;
  options.solver.max_iterations = 15;
  mintime::Controller<Servo> controller(mintime::plants::servo_controller_problem(), options);
  Servo truth;
  truth.J *= 1.15;
  Eigen::Vector2d x(0.0, 0.0);
  const Eigen::Vector2d target(1.0, 0.0);
  long calls = 0;
  for (int k = 0; k < 1500; ++k) {
    mintime::ControlStep<Servo> step;
    {
      AllocationWindow window;
      if (k == 300) controller.set_plant(truth);
      step = controller.step(x, target, k * 1e-3);
      if (k >= 2) calls += malloc_calls;
    }
    REQUIRE(step.u.allFinite());
    x = mintime::integrate_interval(truth, mintime::Integrator::RK5, x, step.u, 1e-3, 1);
  }
  CHECK(controller.problem().plant.J == truth.J);
  CHECK(calls == 0);
  CHECK((x - target).cwiseAbs().maxCoeff() < 0.01);
}
