#pragma once
// mintime/derivatives/jet2.hpp — a second-order forward-mode dual number.
//
//   using J = mintime::Jet2<2>;
//   J x = J::variable(1.5, 0), y = J::variable(-0.5, 1);
//   J f = x * sin(y) + 0.5 * x * x;
//   // f.v = value, f.g = ∇f (2-vector), f.h(i, j) = ∂²f/∂z_i∂z_j, f.hessian() the 2x2 matrix
//
// Carries value, gradient and full Hessian with respect to N seeded inputs through every
// operation (chain rule to second order), so one pass through the integrator yields values,
// Jacobian rows and Hessians of all outputs. Sizes are compile-time; nothing allocates.
//
// Why not Eigen's nested AutoDiffScalar: it computes the same numbers, but its expression
// templates cost about an order of magnitude more instructions per operation on these small
// sizes (benchmarks/derivatives measures both). Eigen's AutoDiff is still used for first
// derivatives, where it is competitive.
//
// Common mistake: a plant that calls a math function not provided here (say `std::erf`)
// fails to compile for Jet2; add it below with its first and second derivative.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

// Every operation below writes each entry of its result once, in plain loops, and is forced
// inline. Why: Eigen's packet operations reading a jet that was just written entry by entry
// stall on store forwarding, and GCC stops inlining small functions into large solver
// translation units (the measurements: docs/derivatives.md).
#if defined(__GNUC__)
#define MINTIME_JET_INLINE __attribute__((always_inline)) inline
#else
#define MINTIME_JET_INLINE inline
#endif

namespace mintime {

namespace detail {
/// tanh through one exp where that is accurate: for |x| >= 0.55, 1 - 2/(e^{2|x|} + 1) stays
/// within 1.5 ulp (measured against long double, as glibc's tanh, which goes through the
/// costlier expm1: docs/derivatives.md). Closer to 0 the subtraction would cancel, so std::tanh.
inline double tanh_by_exp(double x) {
  const double a = std::abs(x);
  if (!(a >= 0.55)) return std::tanh(x);  // also NaN
  return std::copysign(1.0 - 2.0 / (std::exp(2.0 * a) + 1.0), x);
}
}  // namespace detail

template <int N>
struct Jet2 {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  static constexpr int P = N * (N + 1) / 2;  ///< packed upper triangle of the Hessian
  using Packed = Eigen::Matrix<double, P, 1>;
  double v = 0.0;
  Vector g = Vector::Zero();
  /// ∇²f, upper triangle packed row by row: (0,0) (0,1) .. (0,N-1) (1,1) .. (N-1,N-1).
  /// Symmetric storage carries 15 instead of 25 numbers for 5 inputs: the Hessian updates
  /// dominate the cost of a jet operation.
  Packed hp = Packed::Zero();

  Jet2() = default;
  struct Uninitialized {};
  /// Every member left for the caller to write (the operations below write each entry once).
  explicit Jet2(Uninitialized) : g(), hp() {}
  Jet2(double value) : v(value) {}  // NOLINT: implicit, constants mix freely with jets
  Jet2(double value, const Vector& grad, const Packed& hess) : v(value), g(grad), hp(hess) {}
  /// The i-th independent variable with the given value.
  static Jet2 variable(double value, int i) {
    Jet2 j(value);
    j.g(i) = 1.0;
    return j;
  }

  /// ∂²f/∂z_i∂z_j.
  double h(int i, int j) const { return hp[packed_index(std::min(i, j), std::max(i, j))]; }
  /// The full symmetric Hessian.
  Matrix hessian() const {
    Matrix m;
    for (int i = 0; i < N; ++i)
      for (int j = i; j < N; ++j) m(i, j) = m(j, i) = hp[packed_index(i, j)];
    return m;
  }
  static constexpr int packed_index(int i, int j) { return i * N - i * (i - 1) / 2 + (j - i); }
  /// Row and column of each packed entry: flat loops over these unroll completely.
  struct PackedPairs {
    int row[P], col[P];
  };
  static constexpr PackedPairs pairs() {
    PackedPairs p{};
    int k = 0;
    for (int i = 0; i < N; ++i)
      for (int j = i; j < N; ++j, ++k) {
        p.row[k] = i;
        p.col[k] = j;
      }
    return p;
  }
  static constexpr PackedPairs kPairs = pairs();

  MINTIME_JET_INLINE Jet2& operator+=(const Jet2& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) g[i] += b.g[i];
    for (int k = 0; k < P; ++k) hp[k] += b.hp[k];
    return *this;
  }
  MINTIME_JET_INLINE Jet2& operator-=(const Jet2& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) g[i] -= b.g[i];
    for (int k = 0; k < P; ++k) hp[k] -= b.hp[k];
    return *this;
  }
  MINTIME_JET_INLINE Jet2& operator+=(double b) {
    v += b;
    return *this;
  }
  MINTIME_JET_INLINE Jet2& operator-=(double b) {
    v -= b;
    return *this;
  }
  MINTIME_JET_INLINE Jet2& operator*=(double b) {
    v *= b;
    for (int i = 0; i < N; ++i) g[i] *= b;
    for (int k = 0; k < P; ++k) hp[k] *= b;
    return *this;
  }
  MINTIME_JET_INLINE Jet2& operator/=(double b) { return *this *= (1.0 / b); }
  MINTIME_JET_INLINE Jet2& operator*=(const Jet2& b) { return *this = *this * b; }
  MINTIME_JET_INLINE Jet2& operator/=(const Jet2& b) { return *this = *this / b; }

  /// f(a) given f(a.v), f'(a.v), f''(a.v).
  MINTIME_JET_INLINE friend Jet2 chain(const Jet2& a, double f, double df, double d2f) {
    // Every entry is written exactly once: accumulating into r after a vectorised store
    // stalls on store forwarding and cost more than the arithmetic.
    Jet2 r(Uninitialized{});
    r.v = f;
    for (int i = 0; i < N; ++i) r.g[i] = df * a.g[i];
    for (int k = 0; k < P; ++k) r.hp[k] = df * a.hp[k] + (d2f * a.g[kPairs.row[k]]) * a.g[kPairs.col[k]];
    return r;
  }

  /// r = alpha·a with `shift` added to the value, every entry written once.
  MINTIME_JET_INLINE static Jet2 scaled(double alpha, const Jet2& a, double shift) {
    Jet2 r(Uninitialized{});
    r.v = alpha * a.v + shift;
    for (int i = 0; i < N; ++i) r.g[i] = alpha * a.g[i];
    for (int k = 0; k < P; ++k) r.hp[k] = alpha * a.hp[k];
    return r;
  }
  MINTIME_JET_INLINE friend Jet2 operator-(const Jet2& a) { return scaled(-1.0, a, 0.0); }
  MINTIME_JET_INLINE friend Jet2 operator+(const Jet2& a) { return a; }
  /// r = a + sign·b (sign ±1, exact), every entry written once.
  MINTIME_JET_INLINE static Jet2 sum(const Jet2& a, double sign, const Jet2& b) {
    Jet2 r(Uninitialized{});
    r.v = a.v + sign * b.v;
    for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + sign * b.g[i];
    for (int k = 0; k < P; ++k) r.hp[k] = a.hp[k] + sign * b.hp[k];
    return r;
  }
  MINTIME_JET_INLINE friend Jet2 operator+(const Jet2& a, const Jet2& b) { return sum(a, 1.0, b); }
  MINTIME_JET_INLINE friend Jet2 operator-(const Jet2& a, const Jet2& b) { return sum(a, -1.0, b); }
  MINTIME_JET_INLINE friend Jet2 operator+(const Jet2& a, double b) { return scaled(1.0, a, b); }
  MINTIME_JET_INLINE friend Jet2 operator+(double a, const Jet2& b) { return scaled(1.0, b, a); }
  MINTIME_JET_INLINE friend Jet2 operator-(const Jet2& a, double b) { return scaled(1.0, a, -b); }
  MINTIME_JET_INLINE friend Jet2 operator-(double a, const Jet2& b) { return scaled(-1.0, b, a); }
  MINTIME_JET_INLINE friend Jet2 operator*(const Jet2& a, double b) { return scaled(b, a, 0.0); }
  MINTIME_JET_INLINE friend Jet2 operator*(double a, const Jet2& b) { return scaled(a, b, 0.0); }
  MINTIME_JET_INLINE friend Jet2 operator/(const Jet2& a, double b) { return scaled(1.0 / b, a, 0.0); }
  MINTIME_JET_INLINE friend Jet2 operator*(const Jet2& a, const Jet2& b) {
    if (&a == &b) return square(a);
    Jet2 r(Uninitialized{});
    r.v = a.v * b.v;
    for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
    for (int k = 0; k < P; ++k) {
      const int i = kPairs.row[k], j = kPairs.col[k];
      r.hp[k] = (a.v * b.hp[k] + b.v * a.hp[k]) + (a.g[i] * b.g[j] + b.g[i] * a.g[j]);
    }
    return r;
  }
  /// a·a: half the Hessian work of a general product (plants write x * x for squares).
  MINTIME_JET_INLINE friend Jet2 square(const Jet2& a) {
    Jet2 r(Uninitialized{});
    const double twice_v = 2.0 * a.v;
    r.v = a.v * a.v;
    for (int i = 0; i < N; ++i) r.g[i] = twice_v * a.g[i];
    for (int k = 0; k < P; ++k) r.hp[k] = twice_v * a.hp[k] + (2.0 * a.g[kPairs.row[k]]) * a.g[kPairs.col[k]];
    return r;
  }
  MINTIME_JET_INLINE friend Jet2 reciprocal(const Jet2& b) {
    const double inv = 1.0 / b.v;
    return chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
  }
  MINTIME_JET_INLINE friend Jet2 operator/(const Jet2& a, const Jet2& b) { return a * reciprocal(b); }
  MINTIME_JET_INLINE friend Jet2 operator/(double a, const Jet2& b) { return a * reciprocal(b); }

  MINTIME_JET_INLINE friend bool operator<(const Jet2& a, const Jet2& b) { return a.v < b.v; }
  MINTIME_JET_INLINE friend bool operator>(const Jet2& a, const Jet2& b) { return a.v > b.v; }
  MINTIME_JET_INLINE friend bool operator<=(const Jet2& a, const Jet2& b) { return a.v <= b.v; }
  MINTIME_JET_INLINE friend bool operator>=(const Jet2& a, const Jet2& b) { return a.v >= b.v; }
  MINTIME_JET_INLINE friend bool operator==(const Jet2& a, const Jet2& b) { return a.v == b.v; }
  MINTIME_JET_INLINE friend bool operator!=(const Jet2& a, const Jet2& b) { return a.v != b.v; }

  // Elementary functions, found by argument-dependent lookup from `using std::sin; sin(x)`.
  MINTIME_JET_INLINE friend Jet2 sin(const Jet2& a) {
    const double s = std::sin(a.v);
    return chain(a, s, std::cos(a.v), -s);
  }
  MINTIME_JET_INLINE friend Jet2 cos(const Jet2& a) {
    const double c = std::cos(a.v);
    return chain(a, c, -std::sin(a.v), -c);
  }
  MINTIME_JET_INLINE friend Jet2 tan(const Jet2& a) {
    const double t = std::tan(a.v), d = 1.0 + t * t;
    return chain(a, t, d, 2.0 * t * d);
  }
  MINTIME_JET_INLINE friend Jet2 exp(const Jet2& a) {
    const double e = std::exp(a.v);
    return chain(a, e, e, e);
  }
  MINTIME_JET_INLINE friend Jet2 log(const Jet2& a) {
    const double i = 1.0 / a.v;
    return chain(a, std::log(a.v), i, -i * i);
  }
  MINTIME_JET_INLINE friend Jet2 sqrt(const Jet2& a) {
    const double s = std::sqrt(a.v);
    return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
  }
  MINTIME_JET_INLINE friend Jet2 pow(const Jet2& a, double p) {
    const double f = std::pow(a.v, p);
    return chain(a, f, p * std::pow(a.v, p - 1.0), p * (p - 1.0) * std::pow(a.v, p - 2.0));
  }
  MINTIME_JET_INLINE friend Jet2 tanh(const Jet2& a) {
    const double t = detail::tanh_by_exp(a.v), d = 1.0 - t * t;
    return chain(a, t, d, -2.0 * t * d);
  }
  MINTIME_JET_INLINE friend Jet2 sinh(const Jet2& a) {
    const double s = std::sinh(a.v);
    return chain(a, s, std::cosh(a.v), s);
  }
  MINTIME_JET_INLINE friend Jet2 cosh(const Jet2& a) {
    const double c = std::cosh(a.v);
    return chain(a, c, std::sinh(a.v), c);
  }
  MINTIME_JET_INLINE friend Jet2 atan(const Jet2& a) {
    const double d = 1.0 / (1.0 + a.v * a.v);
    return chain(a, std::atan(a.v), d, -2.0 * a.v * d * d);
  }
  MINTIME_JET_INLINE friend Jet2 asin(const Jet2& a) {
    const double d = 1.0 / std::sqrt(1.0 - a.v * a.v);
    return chain(a, std::asin(a.v), d, a.v * d * d * d);
  }
  MINTIME_JET_INLINE friend Jet2 acos(const Jet2& a) {
    const double d = 1.0 / std::sqrt(1.0 - a.v * a.v);
    return chain(a, std::acos(a.v), -d, -a.v * d * d * d);
  }
  /// |a| with the derivative of the active branch (not differentiable at 0).
  MINTIME_JET_INLINE friend Jet2 abs(const Jet2& a) { return a.v < 0 ? -a : a; }
  MINTIME_JET_INLINE friend Jet2 abs2(const Jet2& a) { return a * a; }
  MINTIME_JET_INLINE friend Jet2 atan2(const Jet2& y, const Jet2& x) {
    // atan2(y, x) = atan(y/x) up to a constant branch offset, so derivatives agree.
    Jet2 r = atan(y / x);
    r.v = std::atan2(y.v, x.v);
    return r;
  }
  MINTIME_JET_INLINE friend bool isfinite(const Jet2& a) {
    return std::isfinite(a.v) && a.g.allFinite() && a.hp.allFinite();
  }
};

/// A fixed factor that multiplies many jets, such as the integrator's sub-step h = ΔT/N.
/// When the factor has no curvature and one gradient entry (h depends on ΔT alone), a
/// product only adds to one Hessian row and column: about a fifth of a general product's
/// work. Otherwise it falls back to the general product. Same numbers either way.
///
///   const auto h_times = mintime::step_factor(h);   // once per interval
///   k = h_times * k;                                 // per stage and state
template <int N>
class Jet2Factor {
 public:
  explicit Jet2Factor(const Jet2<N>& a) : a_(a) {
    if (!a.hp.isZero(0.0)) return;
    int nonzeros = 0;
    for (int i = 0; i < N; ++i)
      if (a.g[i] != 0.0) {
        ++nonzeros;
        index_ = i;
      }
    if (nonzeros != 1) index_ = -1;
  }
  MINTIME_JET_INLINE friend Jet2<N> operator*(const Jet2Factor& f, const Jet2<N>& b) {
    if (f.index_ < 0) return f.a_ * b;
    return f.dispatch(b, std::make_integer_sequence<int, N>{});
  }

 private:
  template <int... L>
  MINTIME_JET_INLINE Jet2<N> dispatch(const Jet2<N>& b, std::integer_sequence<int, L...>) const {
    Jet2<N> r;
    static_cast<void>(
        ((index_ == L ? (r = times_unit<L>(b), true) : false) || ...));  // the first l that matches
    return r;
  }
  /// a·b for a = (v, c e_l, 0): (a.g b.gᵀ + b.g a.gᵀ) has row and column l only.
  template <int l>
  MINTIME_JET_INLINE Jet2<N> times_unit(const Jet2<N>& b) const {
    const double v = a_.v, c = a_.g[l];
    Jet2<N> r;
    r.v = v * b.v;
    for (int j = 0; j < N; ++j) r.g[j] = v * b.g[j] + (j == l ? b.v * c : 0.0);
    int k = 0;
    for (int i = 0; i < N; ++i)
      for (int j = i; j < N; ++j, ++k)
        r.hp[k] =
            v * b.hp[k] + (i == l ? (j == l ? 2.0 * c * b.g[l] : c * b.g[j]) : (j == l ? c * b.g[i] : 0.0));
    return r;
  }

  Jet2<N> a_;
  int index_ = -1;
};

template <int N>
Jet2Factor<N> step_factor(const Jet2<N>& h) {
  return Jet2Factor<N>(h);
}

}  // namespace mintime

namespace Eigen {
template <int N>
struct NumTraits<mintime::Jet2<N>> : GenericNumTraits<double> {
  using Real = mintime::Jet2<N>;
  using NonInteger = mintime::Jet2<N>;
  using Nested = mintime::Jet2<N>;
  using Literal = mintime::Jet2<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1 + N + N * (N + 1) / 2,
    AddCost = 1 + N + N * (N + 1) / 2,
    MulCost = 3 * (1 + N + N * (N + 1) / 2),
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen
