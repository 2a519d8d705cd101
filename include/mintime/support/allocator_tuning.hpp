#pragma once
// mintime/support/allocator_tuning.hpp — opt-in glibc malloc settings for solver loops.
//
//   int main() {
//     mintime::tune_allocator_for_solver();   // once, before the first solve
//     ...
//   }
//
// Ipopt + MUMPS allocate and free their workspaces on every solve. With glibc's defaults
// large blocks are mmap'ed and returned to the kernel each time, so every solve pays page
// faults again. Keeping them in the heap (high mmap and trim thresholds, a top pad) avoids
// that (benchmarks/table1 --no-allocator-tuning measures both).
// It is process-wide, so the library never does it behind your back; a no-op off glibc.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mintime {

/// Returns true if the settings were applied (glibc only).
inline bool tune_allocator_for_solver() {
#if defined(__GLIBC__)
  bool ok = mallopt(M_MMAP_THRESHOLD, 256 << 20) == 1;
  ok = mallopt(M_TRIM_THRESHOLD, 512 << 20) == 1 && ok;
  ok = mallopt(M_TOP_PAD, 64 << 20) == 1 && ok;
  return ok;
#else
  return false;
#endif
}

}  // namespace mintime
