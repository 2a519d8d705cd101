#pragma once
// mintime/support/inlining.hpp — MINTIME_FLATTEN: inline a hot function's whole call tree.
//
//   template <class Method, class Plant, class T>
//   MINTIME_FLATTEN void runge_kutta_step(...);   // the plant and every jet operation inlined
//
// Why: a stage of the integrator is a handful of small calls (the user's plant, then dual-number
// operations on its results). Inside the large translation units of a solver, g++ 12 stops
// inlining them and passes every jet through memory. Flattening the stage loop (GCC and
// Clang's `flatten`) makes whole native solves 20–25% faster on the 4-node rockets and Van der
// Pol and 8% on the servo (benchmarks/native_solver; the fixed-start rocket interval alone
// 7.8 -> 5.2 µs). It costs compile time in proportion to the plant's size, once per plant and
// number type. Other compilers get plain functions.
//
// Not flattened: unoptimised builds (nothing to gain) and sanitizer builds (ASan and TSan
// instrument every inlined access: tests/test_derivatives.cpp took 7.8 minutes to build with
// ASan unflattened, 9.8 flattened except Eigen's AutoDiff (see integrators/integrator.hpp),
// over 18 flattened everywhere). Flattening changes no number, so those builds still test the
// same arithmetic. Define MINTIME_NO_FLATTEN to switch it off elsewhere.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MINTIME_SANITIZED_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MINTIME_SANITIZED_BUILD 1
#endif
#endif
#if defined(__GNUC__) && defined(__OPTIMIZE__) && !defined(MINTIME_SANITIZED_BUILD) && !defined(MINTIME_NO_FLATTEN)
#define MINTIME_FLATTEN __attribute__((flatten))
#else
#define MINTIME_FLATTEN
#endif
