#pragma once
// mintime/support/chunked_for.hpp — a loop over work items, on a pool only where that pays.
//
//   mintime::ParallelFor pool(2);
//   // 40 intervals of 200 plant evaluations each, in chunks of at least 100 evaluations:
//   mintime::chunked_for(&pool, 40, 200, 100, [&](int k) { edges[k].evaluate(...); });
//   mintime::chunked_for(nullptr, 40, 200, 100, body);  // no pool: a plain loop
//
// A hand-over to another core costs about as much as ten derivative stages of a plant, or a
// hundred value stages, so a job is cut into contiguous chunks of at least `min_stages`
// stage evaluations, at most four per thread; a job too small for two chunks runs on the
// calling thread. Each index still runs exactly once, so the results do not depend on the
// number of threads.

#include <algorithm>

#include "parallel_for.hpp"

namespace mintime {

/// body(i) for i in [0, count), on `pool` (may be null) in contiguous chunks of at least
/// `min_stages` stage evaluations (`stages_per_item` each), at most 4 per thread.
template <class Body>
void chunked_for(ParallelFor* pool, int count, int stages_per_item, int min_stages, Body&& body) {
  const long long total = static_cast<long long>(count) * std::max(1, stages_per_item);
  const int chunks =
      pool == nullptr
          ? 1
          : static_cast<int>(std::min<long long>({count, 4LL * pool->threads(), total / min_stages}));
  if (chunks < 2) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  pool->run(chunks, [&](int chunk) {
    const int first = static_cast<int>(static_cast<long long>(count) * chunk / chunks);
    const int last = static_cast<int>(static_cast<long long>(count) * (chunk + 1) / chunks);
    for (int i = first; i < last; ++i) body(i);
  });
}

}  // namespace mintime
