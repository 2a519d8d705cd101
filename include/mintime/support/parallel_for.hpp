#pragma once
// mintime/support/parallel_for.hpp — a small, allocation-free parallel loop for the NLP's edges.
//
//   mintime::ParallelFor pool(2);                       // the caller plus one helper thread
//   pool.run(intervals, [&](int k) { edges[k].evaluate(...); });   // every k exactly once
//
// Why: a shooting NLP's intervals are independent, and on short grids their derivatives are
// most of a native iteration: with two threads an iteration takes its longest chain of
// intervals instead of their sum. The work items are tens of microseconds, so the pool is
// built for latency, not throughput:
//   - The helpers are started once, in the constructor (the only allocation). run() hands
//     them a pointer to the caller's loop body, never a std::function.
//   - Indices are claimed one at a time from a shared ticket, the caller's from the front and
//     the helpers' from the back. The caller works too and never waits for a helper to
//     wake: a late helper finds nothing left, and uneven items (the fixed-start interval is
//     cheaper) balance themselves.
//   - After a job a helper spins for `spin_microseconds` before it sleeps. Inside a solve the
//     next job (the next iteration) comes within that time; between the solves of a control
//     loop the helper sleeps and the first job of the next solve pays its wake-up, tens of
//     microseconds, during which the caller has been working alone.
// A ticket carries the job's generation, so a helper that slept through a job can never
// claim an index of the next one with the previous job's body.
//
// The body must be safe to run for different indices at the same time (the edges own their
// scratch; the plant functor is called through a const reference from several threads, so
// it must not mutate shared state). If it throws, the other indices still run and run()
// rethrows the first exception on the caller. One ParallelFor serves one caller thread at a
// time. Helpers inherit the creating thread's CPU affinity, scheduling policy and
// floating-point environment (rounding, flush-to-zero) at construction: change those before
// the first solve, or results may differ from one thread's. Solvers that run at once (the
// multi-stage step's parallel solves) should not all use pools: their helpers would
// compete for the same cores (MultiStageSolver gives those solves one thread each).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#if defined(__linux__)
#include <sched.h>
#endif

namespace mintime {

/// CPUs this process may run on (its affinity mask on Linux, so a pinned real-time thread
/// or a 1-CPU container counts 1), at least 1.
inline int available_cpus() {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// The threads a pool for `requested` threads gets: clamped to available_cpus().
inline int effective_threads(int requested) { return std::clamp(requested, 1, available_cpus()); }

class ParallelFor {
 public:
  /// `threads` counts the caller: 1 runs every loop inline, 2 adds one helper thread.
  explicit ParallelFor(int threads, int spin_microseconds = 200)
      : spin_microseconds_(std::max(0, spin_microseconds)),
        spin_(std::chrono::microseconds(spin_microseconds_)) {
    const int helpers = threads > 1 ? threads - 1 : 0;
    helpers_.reserve(static_cast<std::size_t>(helpers));
    for (int h = 0; h < helpers; ++h) helpers_.emplace_back([this] { helper_loop(); });
  }
  ~ParallelFor() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      generation_.fetch_add(1, std::memory_order_seq_cst);
    }
    wake_.notify_all();
    for (auto& t : helpers_) t.join();
  }
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  /// Threads working on a loop, the caller included.
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }
  int spin_microseconds() const { return spin_microseconds_; }

  /// Calls body(i) once for every i in [0, count) and returns when all calls have returned.
  template <class Body>
  void run(int count, Body&& body) {
    if (count <= 0) return;
    if (helpers_.empty() || count == 1 || count > kMaxCount) {  // (a ticket holds 16-bit indices)
      for (int i = 0; i < count; ++i) body(i);
      return;
    }
    using B = std::remove_reference_t<Body>;
    bool wake = false;
    std::uint32_t generation = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_.body = const_cast<void*>(static_cast<const void*>(&body));
      job_.call = [](void* b, int i) { (*static_cast<B*>(b))(i); };
      job_.count = count;
      done_.store(0, std::memory_order_relaxed);
      generation = generation_.load(std::memory_order_relaxed) + 1;
      job_.generation = generation;
      ticket_.store(make_ticket(generation, count), std::memory_order_relaxed);
      generation_.store(generation, std::memory_order_seq_cst);
      wake = sleepers_ > 0;
    }
    if (wake) wake_.notify_all();
    work_on(job_.call, job_.body, generation, /*from_front=*/true);
    // A helper holding the last item may have been preempted (or share the caller's CPU):
    // after a short spin, give the CPU away between checks.
    for (int polls = 0; done_.load(std::memory_order_acquire) < count; ++polls) {
      if (polls < 4096) pause();
      else std::this_thread::yield();
    }
    if (failure_) {
      std::exception_ptr failure;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        std::swap(failure, failure_);
      }
      std::rethrow_exception(failure);
    }
  }

 private:
  struct Job {
    void* body = nullptr;
    void (*call)(void*, int) = nullptr;
    int count = 0;
    std::uint32_t generation = 0;
  };

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#else
    std::this_thread::yield();
#endif
  }

  /// Claims indices of `generation` until none is left: the caller from the front, helpers
  /// from the back. The same edge then tends to land on the same core in the next loop
  /// (forward pass, then the Hessian sweep over its tape), and the two ends meet wherever
  /// the work says.
  void work_on(void (*call)(void*, int), void* body, std::uint32_t generation, bool from_front) {
    std::uint64_t ticket = ticket_.load(std::memory_order_acquire);
    for (;;) {
      if (ticket_generation(ticket) != generation) return;  // a later job: not ours
      const std::uint64_t front = (ticket >> 16) & kIndexMask, back = ticket & kIndexMask;
      if (front >= back) return;
      const std::uint64_t claimed = from_front ? ticket + (std::uint64_t(1) << 16) : ticket - 1;
      if (!ticket_.compare_exchange_weak(ticket, claimed, std::memory_order_acq_rel,
                                         std::memory_order_acquire))
        continue;
      try {
        call(body, static_cast<int>(from_front ? front : back - 1));
      } catch (...) {
        // Kept for run() to rethrow on the caller, once every index has finished (the
        // body's captures live on the caller's stack until then).
        std::lock_guard<std::mutex> lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
      done_.fetch_add(1, std::memory_order_release);
      ticket = ticket_.load(std::memory_order_acquire);
    }
  }
  static std::uint64_t make_ticket(std::uint32_t generation, int count) {
    return (std::uint64_t(generation) << 32) | std::uint64_t(count);
  }
  static std::uint32_t ticket_generation(std::uint64_t ticket) { return std::uint32_t(ticket >> 32); }
  static constexpr int kMaxCount = 0xffff;
  static constexpr std::uint64_t kIndexMask = 0xffff;

  void helper_loop() {
    std::uint32_t seen = 0;
    for (;;) {
      // Spin for a while: the next job usually comes within microseconds.
      const auto spin_until = std::chrono::steady_clock::now() + spin_;
      int polls = 0;
      while (generation_.load(std::memory_order_acquire) == seen) {
        pause();
        if (++polls % 64 == 0 && std::chrono::steady_clock::now() >= spin_until) break;
      }
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (generation_.load(std::memory_order_relaxed) == seen) {
          ++sleepers_;
          wake_.wait(lock, [&] { return generation_.load(std::memory_order_relaxed) != seen; });
          --sleepers_;
        }
        if (stop_) return;
        job = job_;  // under the lock: the caller writes it under the lock
      }
      seen = job.generation;
      work_on(job.call, job.body, job.generation, /*from_front=*/false);
    }
  }

  int spin_microseconds_;
  std::chrono::steady_clock::duration spin_;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  Job job_;                     // guarded by mutex_
  int sleepers_ = 0;            // guarded by mutex_
  std::exception_ptr failure_;  // the first exception of the current job; guarded by mutex_
  bool stop_ = false;           // guarded by mutex_
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<std::uint64_t> ticket_{0};  // generation (32 bits) | front (16) | back (16)
  std::atomic<int> done_{0};
};

/// The pool for `threads` evaluation threads in `pool`, (re)built when the count or the spin
/// changes (at set-up, never inside a solve that keeps its options); null for one thread.
/// More threads than the process may use are clamped (effective_threads). A single thread
/// asks the system nothing: reading the affinity mask is a system call, and this runs at
/// every solve and every real-time preparation.
inline ParallelFor* evaluation_pool(std::unique_ptr<ParallelFor>& pool, int threads, int spin_microseconds) {
  if (threads > 1) threads = effective_threads(threads);
  if (threads <= 1) {
    pool.reset();
    return nullptr;
  }
  if (!pool || pool->threads() != threads || pool->spin_microseconds() != spin_microseconds)
    pool = std::make_unique<ParallelFor>(threads, spin_microseconds);
  return pool.get();
}

}  // namespace mintime
