#pragma once
// mintime/support/deadline.hpp — a wall-clock budget as a point in time.
//
//   const auto t0 = std::chrono::steady_clock::now();
//   const auto deadline = mintime::deadline_after(t0, options.max_wall_seconds);
//   while (std::chrono::steady_clock::now() < deadline) iterate();
//   const double left = options.max_wall_seconds - mintime::seconds_since(t0);
//
// An infinite budget never expires (time_point::max(), not an overflowing sum), and a negative
// one has expired at t0.

#include <algorithm>
#include <chrono>
#include <cmath>

namespace mintime {

/// The steady-clock time `seconds` after `start`; never for an infinite budget.
inline std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start,
                                                            double seconds) {
  if (!std::isfinite(seconds)) return std::chrono::steady_clock::time_point::max();
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(std::max(0.0, seconds)));
}

/// Seconds since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Milliseconds since `start`.
inline double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace mintime
