#pragma once
// mintime/solvers/native/linear/kkt_backend.hpp — which sparse factorisation the native solver uses.
//
//   mintime::SolverOptions options(mintime::SolverBackend::Native);
//   options.native.linear_solver = mintime::KktBackend::Klu;   // pivoting LU, no inertia
//   assert(mintime::kkt_backend_available(options.native.linear_solver));
//
//   EigenLdlt  Eigen SimplicialLDLT, no pivoting, inertia from D          (default)
//   Cholmod    CHOLMOD simplicial LDLᵀ, no pivoting, inertia from D
//   Klu        KLU LU with partial pivoting, no inertia (curvature test)   (robust fallback)
//   Umfpack    UMFPACK LU, no inertia, allocates per factorisation         (comparison)
// CHOLMOD (as Debian builds it) and UMFPACK carry GPL code in SuiteSparse 5.x: defining
// MINTIME_WITHOUT_GPL_SUITESPARSE (CMake: MINTIME_GPL_SUITESPARSE=OFF) leaves them out.

namespace mintime {

enum class KktBackend { EigenLdlt, Cholmod, Klu, Umfpack };

inline const char* to_string(KktBackend b) {
  switch (b) {
    case KktBackend::EigenLdlt: return "eigen_ldlt";
    case KktBackend::Cholmod: return "cholmod";
    case KktBackend::Klu: return "klu";
    case KktBackend::Umfpack: return "umfpack";
  }
  return "unknown";
}

/// True when `b` is compiled into this build.
constexpr bool kkt_backend_available(KktBackend b) {
#ifdef MINTIME_WITHOUT_GPL_SUITESPARSE
  return b == KktBackend::EigenLdlt || b == KktBackend::Klu;
#else
  return b == KktBackend::EigenLdlt || b == KktBackend::Klu || b == KktBackend::Cholmod ||
         b == KktBackend::Umfpack;
#endif
}

}  // namespace mintime
