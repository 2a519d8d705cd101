#pragma once
// mintime/integrator_kind.hpp — the fixed-step schemes a Problem may integrate its intervals with.
//
//   problem.integrator = mintime::Integrator::RK4;  // integrators/integrator.hpp runs it
//   mintime::Integrator parsed;
//   if (!mintime::parse_integrator("rk5", parsed)) std::cerr << "unknown integrator\n";
//
// Vocabulary only: the Problem names its integrator here, and integrators/ implements it.

#include <string>

namespace mintime {

/// Explicit fixed-step integration schemes.
enum class Integrator {
  Euler,  ///< forward Euler, order 1, one plant evaluation per sub-step (the paper's choice)
  RK4,    ///< classic Runge-Kutta, order 4, four evaluations per sub-step
  RK5,    ///< Dormand-Prince 5th-order weights, fixed step, six evaluations per sub-step
};

inline const char* to_string(Integrator method) {
  switch (method) {
    case Integrator::Euler: return "euler";
    case Integrator::RK4: return "rk4";
    case Integrator::RK5: return "rk5";
  }
  return "unknown";
}

/// Parses "euler", "rk4" or "rk5"; returns false (leaving `out` untouched) otherwise.
inline bool parse_integrator(const std::string& name, Integrator& out) {
  if (name == "euler") out = Integrator::Euler;
  else if (name == "rk4") out = Integrator::RK4;
  else if (name == "rk5") out = Integrator::RK5;
  else return false;
  return true;
}

}  // namespace mintime
