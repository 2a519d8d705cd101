#pragma once
// mintime/solvers/native/iteration_summary.hpp — what the interior point reports after each
// iteration, to a callback or (print_level > 0, no callback) as lines on stderr.
//
//   void log(void* context, const mintime::IterationSummary& s) {
//     static_cast<std::vector<double>*>(context)->push_back(s.optimality_error);
//   }
//   ipm.set_iteration_callback(&log, &errors);   // a plain function: no allocation, no virtual call
//
// The callback runs once per iteration, after the step (or the re-centring); a nested solve
// of the elastic restoration problem reports its iterations with restoration_problem = true.

#include <cstdio>

namespace mintime {

/// What happened in an iteration besides a plain line-search step.
enum class IterationEvent {
  None,
  SecondOrderCorrection,  ///< the step taken is a second-order correction
  Recentring,             ///< the line search failed: μ raised, multipliers re-centred
  Restoration,            ///< the line search failed: feasibility restoration
  TinyStepRestoration,    ///< crawling (tiny accepted steps far from feasibility): restoration
  WatchdogStep,           ///< a full step taken without the filter's verdict (watchdog.hpp)
};

inline const char* to_string(IterationEvent e) {
  switch (e) {
    case IterationEvent::None: return "";
    case IterationEvent::SecondOrderCorrection: return "soc";
    case IterationEvent::Recentring: return "line search failed: re-centring";
    case IterationEvent::Restoration: return "line search failed: restoration";
    case IterationEvent::TinyStepRestoration: return "tiny steps: restoration";
    case IterationEvent::WatchdogStep: return "watchdog";
  }
  return "";
}

struct IterationSummary {
  int iteration = 0;                 ///< this iteration's number
  int iterations = 0;                ///< iterations so far, its restoration steps included
  bool restoration_problem = false;  ///< from the nested solver of the elastic restoration problem
  IterationEvent event = IterationEvent::None;
  bool elastic_restoration = false;  ///< the restoration went on to the elastic problem
  double restoration_theta = 0.0;    ///< θ where the restoration started

  double mu = 0.0;                ///< barrier parameter of the step
  double theta = 0.0;             ///< ‖c(x, s)‖₁ at the new iterate
  double objective = 0.0;         ///< f at the new iterate, in the problem's units
  double optimality_error = 0.0;  ///< the NLP's scaled error E_0 at the new iterate
  double delta_w = 0.0;           ///< the last Newton step's primal regularisation
  double alpha = 0.0;             ///< primal step of the last accepted line-search point

  // The search direction (print level 2).
  double step_x = 0.0, step_lambda = 0.0;  ///< ‖Δx‖∞, ‖Δλ‖∞
  double alpha_max = 0.0;                  ///< fraction-to-the-boundary primal step

  // The optimality error's parts at the new iterate (print level 3).
  double dual_infeasibility = 0.0, primal_infeasibility = 0.0, complementarity = 0.0, s_d = 1.0, s_c = 1.0;
};

using IterationCallback = void (*)(void* context, const IterationSummary& summary);

/// The default report on `out`: one line per iteration (and one per event), more at higher levels.
inline void print_iteration(std::FILE* out, const IterationSummary& s, int print_level) {
  if (print_level <= 0) return;
  const char* who = s.restoration_problem ? "native resto" : "native";
  if (s.event == IterationEvent::Restoration || s.event == IterationEvent::TinyStepRestoration)
    std::fprintf(out, "%s it %3d  %s (theta %.3e)%s\n", who, s.iteration, to_string(s.event),
                 s.restoration_theta, s.elastic_restoration ? ", elastic" : "");
  else if (s.event == IterationEvent::Recentring)
    std::fprintf(out, "%s it %3d  %s\n", who, s.iteration, to_string(s.event));
  if (print_level > 1)
    std::fprintf(out, "%s step: dx %.2e dlambda %.2e alpha_max %.2e%s\n", who, s.step_x, s.step_lambda,
                 s.alpha_max,
                 s.event == IterationEvent::SecondOrderCorrection ? " (second-order correction taken)"
                 : s.event == IterationEvent::WatchdogStep        ? " (watchdog: full step unchecked)"
                                                                  : "");
  std::fprintf(out, "%s it %3d  mu %.1e  theta %.3e  f %.8e  err %.2e  dw %.1e  alpha %.2e\n", who,
               s.iterations, s.mu, s.theta, s.objective, s.optimality_error, s.delta_w, s.alpha);
  if (print_level > 2)
    std::fprintf(out, "  error parts: dual %.2e (s_d %.2e) primal %.2e compl %.2e (s_c %.2e)\n",
                 s.dual_infeasibility, s.s_d, s.primal_infeasibility, s.complementarity, s.s_c);
}

}  // namespace mintime
