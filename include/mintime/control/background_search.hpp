#pragma once
// mintime/control/background_search.hpp — a multi-stage step run beside the control loop.
//
//   mintime::BackgroundSearch<Servo> search(solver_options, multi_stage_options);
//   if (search.idle()) search.start(problem, plan, now);   // copies both, returns at once
//   ...                                                      // later steps
//   double posed_at;
//   if (search.collect(result, posed_at)) { /* result: the plan for the state at posed_at */ }
//
// The controller's multi-stage step (ControllerOptions::multi_stage.every) changes the grid
// by solving n-1 and n+1 besides n: two or three NLP solves, more than one sampling period
// holds. Run here, on one worker thread of its own, it costs the loop nothing but the copy of
// the problem and plan; the controller adopts the result at the first step after it is done
// (shifted by the time since it was posed, then refined by that step's warm solve).
//
// One worker thread, started on the first start() and joined by the destructor. The search
// runs its n-1 and n+1 solves one after the other (MultiStageOptions::parallel is forced
// off): side by side they would take the loop's core.

#include <condition_variable>
#include <mutex>
#include <thread>

#include "../multistage/multi_stage.hpp"

namespace mintime {

template <class Plant>
class BackgroundSearch {
 public:
  BackgroundSearch(SolverOptions solver, MultiStageOptions options) : search_(solver, sequential(options)) {}
  ~BackgroundSearch() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    if (worker_.joinable()) worker_.join();
  }
  BackgroundSearch(const BackgroundSearch&) = delete;
  BackgroundSearch& operator=(const BackgroundSearch&) = delete;

  /// No search is running and no result waits to be collected.
  bool idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !pending_ && !done_;
  }

  /// Starts one MULTISTAGESTEP on copies of `problem` and `plan` (posed at time `now`);
  /// false, and nothing happens, if the worker is busy or its result not yet collected.
  bool start(const Problem<Plant>& problem, const Solution<Plant>& plan, double now) {
    // The worker first: if creating it throws, nothing is pending that wait() would wait for.
    if (!worker_.joinable()) worker_ = std::thread([this] { work(); });
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_ || done_) return false;
      problem_ = problem;  // assignment reuses the buffers of the previous request
      plan_ = plan;
      posed_at_ = now;
      pending_ = true;
    }
    wake_.notify_one();
    return true;
  }

  /// Blocks until no search is running (a finished one still waits to be collected).
  void wait() const {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [this] { return !pending_; });
  }

  /// Moves a finished search's plan into `out` (its status says whether it succeeded) and
  /// the time it was posed at into `posed_at`; false while none is finished.
  bool collect(Solution<Plant>& out, double& posed_at) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!done_) return false;
    std::swap(out, result_);
    posed_at = posed_at_;
    done_ = false;
    return true;
  }

 private:
  static MultiStageOptions sequential(MultiStageOptions o) {
    o.parallel = false;
    return o;
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || pending_; });
      if (stop_) return;
      lock.unlock();
      Solution<Plant> result =
          search_.step(problem_, plan_);  // problem_, plan_ are not touched while pending_
      lock.lock();
      result_ = std::move(result);
      pending_ = false;
      done_ = true;
      finished_.notify_all();
    }
  }

  MultiStageSolver<Plant> search_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  mutable std::condition_variable finished_;
  std::thread worker_;
  bool stop_ = false, pending_ = false, done_ = false;
  Problem<Plant> problem_;
  Solution<Plant> plan_, result_;
  double posed_at_ = 0.0;
};

}  // namespace mintime
