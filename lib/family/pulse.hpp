// pulse.hpp: unit-amplitude trapezoid, triangle and rectangle pulses (1995 appendix A1).
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>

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

/// u rounded to the nearest integer (ties to even) by adding and subtracting 1.5·2^52: exact for
/// |u| < 2^51 and, unlike std::floor or std::nearbyint, vectorized by GCC on baseline x86-64
/// (SSE2 has no rounding instruction).
inline double round_by_constant(double u) {
  constexpr double kRound = 6755399441055744.0;  // 1.5·2^52: u + kRound keeps no fraction bits
  return (u + kRound) - kRound;
}

/// The triangle wave's value: 0 at α = 0 rising with slope 4/T, +1 at T/4, 0 at T/2, −1 at
/// 3T/4. tri = 1 − 4·|u − round(u)| with u = α/T − 1/4: u − round(u) is exact, so the value is
/// exact at the corners when α/T is. Branch-free; valid for |α/T| < 2^51.
inline double triangle_value(double alpha, double T = kPulsePeriod) {
  const double u = alpha / T - 0.25;
  return 1.0 - 4.0 * std::abs(u - round_by_constant(u));
}

/// The triangle wave with its slope (the right-hand slope at a corner: −4/T at the top).
inline PulseValue pulse_triangle(double alpha, double T = kPulsePeriod) {
  const double u = alpha / T - 0.25;
  const double e = u - round_by_constant(u);  // in [−1/2, 1/2]; ≥ 0 on the falling side
  return {1.0 - 4.0 * std::abs(e), (e >= 0.0 && e < 0.5 ? -4.0 : 4.0) / T};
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
  // At a corner of the top (bottom) the right side is flat while the triangle climbs further.
  if (v > 1.0 || (v == 1.0 && t.slope > 0.0)) return {1.0, 0.0};
  if (v < -1.0 || (v == -1.0 && t.slope < 0.0)) return {-1.0, 0.0};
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

/// trp_s(α)'s value without branches on α: pulse_trp_s(α, d, T).v bit for bit; k = T/(T − 2d)
/// (> 0) is precomputed by the caller.
inline double trp_s_value(double alpha, double k, double T) {
  return std::min(std::max(triangle_value(alpha, T) * k, -1.0), 1.0);
}

/// rect_s(α)'s value without branches on α: the sign of the triangle, as pulse_trp_s(α, T/2, T).v
/// bit for bit. A nonzero triangle value is at least 2^−53 in size, so scaling it by 2^60 and
/// clipping gives ±1 exactly.
inline double rect_s_value(double alpha, double T) {
  constexpr double kHuge = 1152921504606846976.0;  // 2^60
  return std::min(std::max(triangle_value(alpha, T) * kHuge, -1.0), 1.0);
}

/// Samples a block computes per vectorized step: the inner loop's trip count is a compile-time
/// constant and it writes a local buffer, so GCC's -O2 (very cheap) cost model vectorizes it
/// without alias checks or epilogues; in-place use (out aliasing alpha) stays correct.
inline constexpr std::size_t kPulseLanes = 8;

/// out[i] = trp_s(alpha[i] + shift, d, T) for every i (out.size() ≥ alpha.size()); shift = T/4
/// gives trp_c. Bit for bit the scalar trp_s / trp_c for |α/T| < 2^51.
inline void trp_block(std::span<const double> alpha, std::span<double> out, double d, double shift,
                      double T) {
  assert(out.size() >= alpha.size());
  const std::size_t n = alpha.size();
  const double rise = T - 2.0 * d;
  const bool rect = !(rise > 0.0);
  const double k = rect ? 1.0 : T / rise;
  std::size_t i = 0;
  double buf[kPulseLanes];
  for (; i + kPulseLanes <= n; i += kPulseLanes) {
    if (rect) {
      for (std::size_t j = 0; j < kPulseLanes; ++j)
        buf[j] = rect_s_value(alpha[i + j] + shift, T);
    } else {
      for (std::size_t j = 0; j < kPulseLanes; ++j)
        buf[j] = trp_s_value(alpha[i + j] + shift, k, T);
    }
    for (std::size_t j = 0; j < kPulseLanes; ++j)
      out[i + j] = buf[j];
  }
  for (; i < n; ++i)
    out[i] = rect ? rect_s_value(alpha[i] + shift, T) : trp_s_value(alpha[i] + shift, k, T);
}

/// trp_s over a block: out[i] = trp_s(alpha[i], d, T).
inline void trp_s_block(std::span<const double> alpha, std::span<double> out, double d,
                        double T = kPulsePeriod) {
  trp_block(alpha, out, d, 0.0, T);
}
/// trp_c over a block: out[i] = trp_c(alpha[i], d, T).
inline void trp_c_block(std::span<const double> alpha, std::span<double> out, double d,
                        double T = kPulsePeriod) {
  trp_block(alpha, out, d, T / 4.0, T);
}
/// tri_s over a block: out[i] = tri_s(alpha[i], T).
inline void tri_s_block(std::span<const double> alpha, std::span<double> out,
                        double T = kPulsePeriod) {
  trp_block(alpha, out, 0.0, 0.0, T);
}
/// tri_c over a block: out[i] = tri_c(alpha[i], T).
inline void tri_c_block(std::span<const double> alpha, std::span<double> out,
                        double T = kPulsePeriod) {
  trp_block(alpha, out, 0.0, T / 4.0, T);
}
/// rect_s over a block: out[i] = rect_s(alpha[i], T).
inline void rect_s_block(std::span<const double> alpha, std::span<double> out,
                         double T = kPulsePeriod) {
  trp_block(alpha, out, T / 2.0, 0.0, T);
}
/// rect_c over a block: out[i] = rect_c(alpha[i], T).
inline void rect_c_block(std::span<const double> alpha, std::span<double> out,
                         double T = kPulsePeriod) {
  trp_block(alpha, out, T / 2.0, T / 4.0, T);
}

}  // namespace spmscan
