// The evaluation pool (support/parallel_for.hpp): every index runs exactly once, whatever
// the number of threads, the size of the job, and whether the helpers spin or sleep.
// Runs under the thread sanitizer in CI.
#include <atomic>
#include <chrono>
#include <mintime/support/parallel_for.hpp>
#include <stdexcept>
#include <thread>
#include <vector>
#include "catch.hpp"

// Every test file has its own namespace: they are compiled together (tests/CMakeLists.txt).
namespace test_parallel {

namespace {
/// Runs `jobs` loops of `count` on `pool` and checks that each index ran once per loop.
void check_each_index_once(mintime::ParallelFor& pool, int count, int jobs,
                           std::chrono::microseconds pause = {}) {
  std::vector<std::atomic<int>> calls(static_cast<std::size_t>(count));
  int wrong = 0;
  for (int j = 0; j < jobs; ++j) {
    pool.run(count,
             [&](int i) { calls[static_cast<std::size_t>(i)].fetch_add(1, std::memory_order_relaxed); });
    // Right after run(): every index exactly once so far, none still to come.
    for (auto& c : calls) wrong += c.load() != j + 1;
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1));  // a late call would land now
  for (auto& c : calls) wrong += c.load() != jobs;
  CHECK(wrong == 0);
}
}  // namespace

TEST_CASE("ParallelFor runs every index exactly once", "[parallel]") {
  CHECK(mintime::available_cpus() >= 1);
  CHECK(mintime::effective_threads(0) == 1);
  CHECK(mintime::effective_threads(1000) == mintime::available_cpus());
  for (int threads : {1, 2, 3}) {
    INFO("threads " << threads);
    mintime::ParallelFor pool(threads);
    CHECK(pool.threads() == threads);
    for (int count : {0, 1, 2, 3, 7, 100}) {
      INFO("count " << count);
      check_each_index_once(pool, count, 500);
    }
  }
}

TEST_CASE("ParallelFor with sleeping helpers: late helpers take nothing twice", "[parallel]") {
  // spin 0: the helper sleeps after every job, so it wakes while the caller is already
  // working, or after the job is over (the generation check); pauses between the jobs let
  // it fall asleep for real.
  mintime::ParallelFor pool(2, /*spin_microseconds=*/0);
  check_each_index_once(pool, 3, 200, std::chrono::microseconds(200));
  check_each_index_once(pool, 5, 2000);
}

TEST_CASE("ParallelFor shares the work with its helper and waits for all items", "[parallel]") {
  mintime::ParallelFor pool(2);
  const auto caller = std::this_thread::get_id();
  bool helper_worked = false;
  // The helper is not guaranteed a CPU at any given moment (CI machines are busy), so give it
  // a number of chances: items of 2 ms leave it ample time to claim the back one.
  for (int attempt = 0; attempt < 50 && !helper_worked; ++attempt) {
    std::atomic<int> finished{0}, by_helper{0};
    pool.run(2, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (std::this_thread::get_id() != caller) by_helper.fetch_add(1);
      finished.fetch_add(1);
    });
    CHECK(finished.load() == 2);  // run() returned only after both items
    helper_worked = by_helper.load() > 0;
  }
  CHECK(helper_worked);
}

TEST_CASE("ParallelFor rethrows a body's exception on the caller after every index ran", "[parallel]") {
  mintime::ParallelFor pool(2);
  for (int thrower : {0, 5}) {  // the caller's first index, and one a helper is likely to take
    std::atomic<int> ran{0};
    CHECK_THROWS_AS(pool.run(6,
                             [&](int i) {
                               ran.fetch_add(1);
                               if (i == thrower) throw std::runtime_error("plant failed");
                             }),
                    std::runtime_error);
    CHECK(ran.load() == 6);
  }
  check_each_index_once(pool, 4, 10);  // and the pool still works
}

TEST_CASE("ParallelFor runs jobs beyond its ticket's range on the caller", "[parallel]") {
  mintime::ParallelFor pool(2);
  check_each_index_once(pool, 70000, 2);  // more than 65535 indices: inline, still each once
}

TEST_CASE("ParallelFor shuts down cleanly whether its helpers spin or sleep", "[parallel]") {
  for (int k = 0; k < 50; ++k) {
    mintime::ParallelFor pool(3, k % 2 == 0 ? 0 : 200);
    if (k % 3 == 0) check_each_index_once(pool, 4, 3);
  }  // every destructor joined its helpers (a hang here would time the test out)
  SUCCEED();
}

}  // namespace test_parallel
