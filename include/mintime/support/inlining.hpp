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
#if defined(__GNUC__)
#define MINTIME_FLATTEN __attribute__((flatten))
#else
#define MINTIME_FLATTEN
#endif
