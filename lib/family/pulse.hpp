// pulse.hpp: unit-amplitude trapezoid, triangle and rectangle pulses (1995 appendix A1).
#pragma once

#include <cmath>
#include <numbers>

#include "model/jet.hpp"

namespace spmscan {

/// The period every family uses for its pulses: T = 2π, so α means the same as for sin, cos.
inline constexpr double kPulsePeriod = 2.0 * std::numbers::pi;

/// A pulse's value and its slope in α (the slope of the side a corner is approached from the
/// right; 0 on a flat part).
struct PulseValue {
  double v;      ///< value, −1 … 1
  double slope;  ///< d/dα
};

/// The triangle wave of period T: 0 at α = 0 rising with slope 4/T, +1 at T/4, 0 at T/2, −1 at
/// 3T/4. tri = 4·|frac(α/T − 1/4) − 1/2| − 1, exact at the corners when α/T is.
inline PulseValue pulse_triangle(double alpha, double T = kPulsePeriod) {
  const double u = alpha / T - 0.25;
  const double g = (u - std::floor(u)) - 0.5;
  return {4.0 * std::abs(g) - 1.0, (g < 0.0 ? -4.0 : 4.0) / T};
}

/// trp_s (1995:A1): the odd trapezoid of bases d (top) and D = T − d (bottom): it rises through 0
/// at α = 0 with slope 4/(D − d), is +1 on [(D − d)/4, (D − d)/4 + d], falls through 0 at T/2.
/// It is the triangle wave scaled by T/(D − d) and clipped to ±1. d = 0 gives tri_s; d = T/2
/// (D = d) gives rect_s. Requires 0 ≤ d ≤ T/2.
inline PulseValue pulse_trp_s(double alpha, double d, double T = kPulsePeriod) {
  const PulseValue t = pulse_triangle(alpha, T);
  const double rise = T - 2.0 * d;                                              // D − d
  if (!(rise > 0.0)) return {t.v > 0.0 ? 1.0 : (t.v < 0.0 ? -1.0 : 0.0), 0.0};  // rect_s
  const double k = T / rise;
  const double v = t.v * k;
  if (v >= 1.0) return {1.0, 0.0};
  if (v <= -1.0) return {-1.0, 0.0};
  return {v, t.slope * k};
}

/// trp_s(α) for double or Jet (dα derivatives; the second derivative is 0 between corners).
template <class V>
V trp_s(V alpha, double d, double T = kPulsePeriod);
template <>
inline double trp_s(double alpha, double d, double T) {
  return pulse_trp_s(alpha, d, T).v;
}
template <>
inline Jet trp_s(Jet alpha, double d, double T) {
  const PulseValue p = pulse_trp_s(alpha.v, d, T);
  return jet_chain(alpha, p.v, p.slope, 0.0);
}

/// trp_c(α) = trp_s(α + T/4) (1995:A1): the even trapezoid, +1 at α = 0.
template <class V>
V trp_c(V alpha, double d, double T = kPulsePeriod) {
  return trp_s<V>(alpha + T / 4.0, d, T);
}
/// tri_s(α) = lim d→0 trp_s: the triangle pulse.
template <class V>
V tri_s(V alpha, double T = kPulsePeriod) {
  return trp_s<V>(alpha, 0.0, T);
}
/// tri_c(α) = tri_s(α + T/4).
template <class V>
V tri_c(V alpha, double T = kPulsePeriod) {
  return trp_s<V>(alpha + T / 4.0, 0.0, T);
}
/// rect_s(α) = lim d→D trp_s: +1 on (0, T/2), −1 on (T/2, T), 0 at the jumps.
template <class V>
V rect_s(V alpha, double T = kPulsePeriod) {
  return trp_s<V>(alpha, T / 2.0, T);
}
/// rect_c(α) = rect_s(α + T/4).
template <class V>
V rect_c(V alpha, double T = kPulsePeriod) {
  return trp_s<V>(alpha + T / 4.0, T / 2.0, T);
}

}  // namespace spmscan
