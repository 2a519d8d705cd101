#pragma once
// mintime/solvers/ipopt/mumps_serialization.hpp — makes concurrent Ipopt solves safe.
//
//   if (mintime::mumps_calls_serialized()) { /* two IpoptSolvers may run on two threads */ }
//
// Each IpoptSolver owns its own IpoptApplication, so Ipopt itself is safe to run on several
// threads. MUMPS (5.x sequential, Debian's Ipopt linear solver) is not: its Fortran modules
// keep process-wide state (the load-balancing module, for one), and two factorisations at once
// crash. This header interposes MUMPS's C entry point `dmumps_c`. Ipopt calls it through the
// dynamic linker and finds this definition first, which takes a process-wide lock and forwards
// to the real function. Only MUMPS calls are serialised; plant evaluations, derivatives and
// Ipopt's own linear algebra still run in parallel.
//
// Common mistake: static linking or a visibility script that hides the symbol defeats the
// interposition. mumps_calls_serialized() checks it at run time, and the multi-stage solver
// falls back to sequential solves if it is false.

#include <dlfcn.h>

#include <mutex>

extern "C" {
// Weak, so that every translation unit may carry this definition and the linker keeps one.
__attribute__((weak)) void dmumps_c(void* id) {
  using Entry = void (*)(void*);
  static const Entry real = reinterpret_cast<Entry>(dlsym(RTLD_NEXT, "dmumps_c"));
  static std::mutex lock;
  const std::lock_guard<std::mutex> guard(lock);
  if (real) real(id);
}
}

namespace mintime {

/// True when Ipopt's calls into MUMPS go through the serialising wrapper above.
inline bool mumps_calls_serialized() {
  void* resolved = dlsym(RTLD_DEFAULT, "dmumps_c");
  return resolved != nullptr && resolved == reinterpret_cast<void*>(&dmumps_c) &&
         dlsym(RTLD_NEXT, "dmumps_c") != nullptr;
}

}  // namespace mintime
