#pragma once
// mintime/support/foreign_code.hpp — marks where the library hands control to a third-party solver.
//
//   void* operator new(std::size_t n) {                 // in a test or a profiler
//     (mintime::in_foreign_code() ? foreign : own)++;   // whose allocation is this?
//     ...
//   }
//
// The real-time promise is about the library's own code: after set-up, a warm-started
// controller step allocates nothing. Ipopt allocates internally on every solve, which the
// library cannot change, so the Ipopt adapter marks the calls into Ipopt with a
// ForeignCodeScope and its callbacks (the library's code again) with an OwnCodeScope. An
// allocation counter can then tell the two apart. The marker is one thread-local integer;
// nothing is recorded unless someone reads it.

namespace mintime {

namespace detail {
inline thread_local int foreign_code_depth = 0;
}  // namespace detail

/// True while the current thread runs inside a third-party solver (outside its callbacks).
inline bool in_foreign_code() { return detail::foreign_code_depth > 0; }

/// Marks the enclosed calls as third-party code.
class ForeignCodeScope {
 public:
  ForeignCodeScope() { ++detail::foreign_code_depth; }
  ~ForeignCodeScope() { --detail::foreign_code_depth; }
  ForeignCodeScope(const ForeignCodeScope&) = delete;
  ForeignCodeScope& operator=(const ForeignCodeScope&) = delete;
};

/// Marks a callback from third-party code back into the library as the library's own code.
class OwnCodeScope {
 public:
  OwnCodeScope() : saved_(detail::foreign_code_depth) { detail::foreign_code_depth = 0; }
  ~OwnCodeScope() { detail::foreign_code_depth = saved_; }
  OwnCodeScope(const OwnCodeScope&) = delete;
  OwnCodeScope& operator=(const OwnCodeScope&) = delete;

 private:
  int saved_;
};

}  // namespace mintime
