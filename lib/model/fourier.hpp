// fourier.hpp: the spectral view of a loop's generating function x(α) (2020:3–12, 24–25).
#pragma once

#include <array>
#include <complex>

#include "model/curve.hpp"
#include "model/loop_params.hpp"

namespace spmscan {

/// Highest harmonic a FourierSeries holds: enough for m, n up to kMaxPower.
inline constexpr int kMaxHarmonic = 128;

/// x(α) = A0/2 + Σ_{k=1}^{order} (A_k cos kα + B_k sin kα) (2020:5). Fixed capacity, no allocation.
struct FourierSeries {
  std::array<double, kMaxHarmonic + 1> A{};  ///< A_k, k = 0 … order (A[0] is A0, so x has A0/2)
  std::array<double, kMaxHarmonic + 1> B{};  ///< B_k, k = 0 … order (B[0] is always 0)
  int order = 0;                             ///< highest k held

  /// Amplitude Am_k = √(A_k² + B_k²) (2020:8).
  double amplitude(int k) const;
  /// Phase φ_k with x = Σ Am_k cos(kα − φ_k) (2020:7): φ_k = atan2(B_k, A_k).
  double phase(int k) const;
  /// Complex coefficient C_k of x = Σ C_k e^{ikα} (2020:9–10), for −order ≤ k ≤ order.
  std::complex<double> complex_coefficient(int k) const;
};

/// The exact spectrum of a loop's x(α) by the algebraic formulas: (2020:6) with zero phase shifts,
/// (2020:25) with shifts, for odd and even n (even n adds the constant and even harmonics of sinⁿ).
/// Covers the plain loop (2020:13) with shift x0; tilt, skew and Bat terms are not included —
/// use fourier_numeric for those.
FourierSeries fourier_closed(const LoopParams& p);

/// The spectrum of any curve's x(α) by the discrete Fourier transform on `samples` points
/// (exact for trigonometric polynomials of order < samples/2). The order is clamped to
/// min(order, kMaxHarmonic, (samples − 1)/2).
FourierSeries fourier_numeric(const Curve& c, int order, int samples = 1024);

/// x(α) synthesized from a spectrum (2020:5; 2020 Fig. 2): A0/2 + Σ A_k cos kα + B_k sin kα.
double fourier_synthesize(const FourierSeries& s, double alpha);

}  // namespace spmscan
