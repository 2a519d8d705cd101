#pragma once
// mintime/integrators/butcher_tableau.hpp — the coefficients of the explicit Runge-Kutta
// methods the library ships: forward Euler, classic RK4 and Dormand-Prince 5(4) used as a
// fixed-step 5th-order method (its embedded 4th-order error estimate is not needed here).
//
//   using Method = mintime::tableau::RK4;
//   static_assert(Method::stages == 4);
//
// Stored as constexpr arrays so the stepping loop unrolls and works for any scalar type.

namespace mintime::tableau {

struct Euler {
  static constexpr int stages = 1;
  static constexpr double a[1][1] = {{0.0}};
  static constexpr double b[1] = {1.0};
  static constexpr double c[1] = {0.0};
};

struct RK4 {
  static constexpr int stages = 4;
  static constexpr double a[4][4] = {
      {0.0, 0.0, 0.0, 0.0}, {0.5, 0.0, 0.0, 0.0}, {0.0, 0.5, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}};
  static constexpr double b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
};

/// Dormand-Prince 5th-order solution weights (the seventh FSAL stage has weight zero and is
/// dropped, so six stages per step).
struct DormandPrince5 {
  static constexpr int stages = 6;
  static constexpr double a[6][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0}};
  static constexpr double b[6] = {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84};
  static constexpr double c[6] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0};
};

}  // namespace mintime::tableau
