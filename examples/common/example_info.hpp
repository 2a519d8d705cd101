#pragma once
// examples/common/example_info.hpp — what an example tells the shared helpers about itself:
// its name, the defaults per grid (the CLI fills in whatever the user did not set) and how
// to label each state and control in tables and figures.

#include <mintime/mintime.hpp>

#include <string>
#include <vector>

namespace examples {

/// Discretisation used when the user does not override it. Kept per grid because the
/// paper's uniform-grid reference uses a different resolution and integrator than the
/// dynamic grid.
struct GridDefaults {
  int nodes = 4;
  mintime::Integrator integrator = mintime::Integrator::RK4;
  int substeps = 50;
  int checks = 0;  ///< interior_checks per interval
};

/// One state or control component.
struct Channel {
  std::string name;   ///< short column name for tables ("v")
  std::string axis;   ///< y-axis label with unit ("v [m/s]")
  std::string title;  ///< figure panel title ("velocity")
};

struct ExampleInfo {
  std::string program;  ///< executable name, used in the usage text
  std::string title;    ///< e.g. "Free-space rocket (paper, Section III-A)"
  GridDefaults dynamic_defaults;
  GridDefaults uniform_defaults;
  std::vector<Channel> states;    ///< Plant::nx entries
  std::vector<Channel> controls;  ///< Plant::nu entries
  /// --nodes default on the dynamic grid for --multi-stage and --single-stage (0: the
  /// grid's default): the reduction wants an oversized grid to start from.
  int multi_stage_nodes = 0;
  /// One line describing the fixed --closed-loop setup for the usage text (empty: the
  /// example has no closed-loop mode).
  std::string closed_loop_setup;
};

}  // namespace examples
