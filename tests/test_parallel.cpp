// The evaluation pool (support/parallel_for.hpp): every index runs exactly once, whatever
// the number of threads, the size of the job, and whether the helpers spin or sleep.
// Runs under the thread sanitizer in CI.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <mintime/support/parallel_for.hpp>
#include <thread>
#include <vector>

namespace {
/// Runs `jobs` loops of `count` on `pool` and checks that each index ran once per loop.
void check_each_index_once(mintime::ParallelFor& pool, int count, int jobs, std::chrono::microseconds pause = {}) {
  std::vector<std::atomic<int>> calls(static_cast<std::size_t>(count));
  for (int j = 0; j < jobs; ++j) {
    pool.run(count, [&](int i) { calls[static_cast<std::size_t>(i)].fetch_add(1, std::memory_order_relaxed); });
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  }
  int wrong = 0;
  for (auto& c : calls) wrong += c.load() != jobs;
  CHECK(wrong == 0);
}
}  // namespace

TEST_CASE("ParallelFor runs every index exactly once", "[parallel]") {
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

TEST_CASE("ParallelFor balances uneven items and waits for all of them", "[parallel]") {
  mintime::ParallelFor pool(2);
  std::atomic<int> finished{0};
  pool.run(3, [&](int i) {
    if (i == 2) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the helper's item
    finished.fetch_add(1);
  });
  CHECK(finished.load() == 3);  // run() returned only after the slow item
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
