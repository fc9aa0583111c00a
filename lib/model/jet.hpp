// jet.hpp: second-order forward-mode dual numbers, so every loop form has exact dα derivatives.
#pragma once

#include <cmath>

namespace spmscan {

/// A value with its first and second derivative with respect to one parameter (here α).
struct Jet {
  double v = 0.0;   ///< value
  double d = 0.0;   ///< first derivative
  double dd = 0.0;  ///< second derivative

  constexpr Jet() = default;
  constexpr Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly
  constexpr Jet(double value, double d1, double d2) : v(value), d(d1), dd(d2) {}

  /// The independent variable itself: value t, derivative 1.
  static constexpr Jet variable(double t) { return {t, 1.0, 0.0}; }
};

constexpr Jet operator+(Jet a, Jet b) {
  return {a.v + b.v, a.d + b.d, a.dd + b.dd};
}
constexpr Jet operator-(Jet a, Jet b) {
  return {a.v - b.v, a.d - b.d, a.dd - b.dd};
}
constexpr Jet operator-(Jet a) {
  return {-a.v, -a.d, -a.dd};
}
constexpr Jet operator*(Jet a, Jet b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
constexpr Jet& operator+=(Jet& a, Jet b) {
  return a = a + b;
}
constexpr Jet& operator*=(Jet& a, Jet b) {
  return a = a * b;
}

/// Chain rule for a scalar function f with f(v), f'(v), f''(v).
constexpr Jet jet_chain(Jet a, double f, double f1, double f2) {
  return {f, f1 * a.d, f2 * a.d * a.d + f1 * a.dd};
}
inline Jet sin(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return jet_chain(a, s, c, -s);
}
inline Jet cos(Jet a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return jet_chain(a, c, -s, -c);
}
/// |a|; at a = 0 the one-sided derivative of the positive side is taken.
inline Jet abs(Jet a) {
  return a.v < 0.0 ? -a : a;
}

/// x^k for an integer k ≥ 0 by repeated multiplication: exact for negative bases, no pow() call.
template <class T>
constexpr T ipow(T x, int k) {
  T r = T(1.0);
  for (int i = 0; i < k; ++i)
    r = r * x;
  return r;
}

}  // namespace spmscan
