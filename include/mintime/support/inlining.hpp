#pragma once
// mintime/support/inlining.hpp — MINTIME_FLATTEN: inline a hot function's whole call tree.
//
//   template <class Method, class Plant, class T>
//   MINTIME_FLATTEN void runge_kutta_step(...);   // the plant and every jet operation inlined
//
// Why: a stage of the integrator is a handful of small calls (the user's plant, then dual-number
// operations on its results). Inside the large translation units of a solver, GCC stops
// inlining them and passes every jet through memory. Flattening the stage loop (GCC and
// Clang's `flatten`) keeps them in registers (docs/derivatives.md has the gain). It costs
// compile time in proportion to the plant's size, once per plant and number type. Other
// compilers get plain functions.
//
// Not flattened: unoptimised builds (nothing to gain) and sanitizer builds (ASan and TSan
// instrument every inlined access, and the flattened test builds take several times longer).
// Flattening changes no number, so those builds still test the same arithmetic. Define
// MINTIME_NO_FLATTEN to switch it off elsewhere.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MINTIME_SANITIZED_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MINTIME_SANITIZED_BUILD 1
#endif
#endif
#if defined(__GNUC__) && defined(__OPTIMIZE__) && !defined(MINTIME_SANITIZED_BUILD) && \
    !defined(MINTIME_NO_FLATTEN)
#define MINTIME_FLATTEN __attribute__((flatten))
#else
#define MINTIME_FLATTEN
#endif
