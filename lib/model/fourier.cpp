// fourier.cpp: algebraic and numeric Fourier spectra of a loop's x(α), and synthesis from them.
#include "model/fourier.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/binomial.hpp"

namespace spmscan {

double FourierSeries::amplitude(int k) const {
  if (k < 0 || k > order) return 0.0;
  return std::hypot(A[k], B[k]);  // (2020:8); k = 0 gives |A0|, x itself holds A0/2
}

double FourierSeries::phase(int k) const {
  if (k < 0 || k > order) return 0.0;
  return std::atan2(B[k], A[k]);  // (2020:8, 12): tan φ_k = B_k/A_k, φ_k = −Arg C_k
}

std::complex<double> FourierSeries::complex_coefficient(int k) const {
  // (2020:10), with C_0 = A0/2 for the constant term of Crescent loops and of a shift x0.
  if (k == 0) return {0.5 * A[0], 0.0};
  const int j = k < 0 ? -k : k;
  if (j > order) return {0.0, 0.0};
  return k > 0 ? std::complex<double>{0.5 * A[j], -0.5 * B[j]}
               : std::complex<double>{0.5 * A[j], 0.5 * B[j]};
}

FourierSeries fourier_closed(const LoopParams& p) {
  FourierSeries s;
  // An invalid p has no spectrum; the bound check also keeps every index below kMaxHarmonic.
  if (!validate(p).ok()) return s;
  const CorrectedParams c = corrected_params(p).value();
  s.order = std::max(p.m, p.n);

  // Splitting curve â·cos^m(α+Δα1), m odd: odd harmonics k with C(m, (m−k)/2) (2020:24–25).
  const double a_scale = c.a_hat / std::ldexp(1.0, p.m - 1);
  for (int k = 1; k <= p.m; k += 2) {
    const double w = a_scale * binomial_half(p.m, p.m - k);
    s.A[k] += w * std::cos(k * p.dalpha1_rad);
    s.B[k] -= w * std::sin(k * p.dalpha1_rad);
  }

  // Unsplit curve b̂x·sin^n(α+Δα2). Odd n: sine series with the sign (−1)^⌊(k−1)/2⌋ (2020:25);
  // the printed (2020:3) has the wrong sum limits and sign, (2020:24) is the right one.
  // Even n: sin^n ψ = 2^{1−n}·Σ_{k even, 0…n} (−1)^{k/2}·C(n, (n−k)/2)·cos kψ, halved at k = 0,
  // so Crescent loops get A0 and even harmonics only.
  const double b_scale = c.bx_hat / std::ldexp(1.0, p.n - 1);
  for (int k = p.n % 2; k <= p.n; k += 2) {
    const double w = b_scale * binomial_half(p.n, p.n - k);
    const double ck = std::cos(k * p.dalpha2_rad), sk = std::sin(k * p.dalpha2_rad);
    if (p.n % 2 != 0) {
      const double sw = ((k - 1) / 2) % 2 == 0 ? w : -w;
      s.A[k] += sw * sk;
      s.B[k] += sw * ck;
    } else {
      const double sw = (k / 2) % 2 == 0 ? w : -w;
      s.A[k] += sw * ck;
      s.B[k] -= sw * sk;  // B[0] stays 0: sin(0·Δα2) = 0
    }
  }

  s.A[0] += 2.0 * p.x0;  // x holds A0/2 (2020:5)
  return s;
}

FourierSeries fourier_numeric(const Curve& c, int order, int samples) {
  FourierSeries s;
  samples = std::max(samples, 1);
  // Harmonics at or above samples/2 alias; keep the series within what the samples determine.
  s.order = std::clamp(order, 0, std::min(kMaxHarmonic, (samples - 1) / 2));
  const double step = 2.0 * std::numbers::pi / samples;
  for (int j = 0; j < samples; ++j) {
    const double x = c.at(j * step).x;
    s.A[0] += x;
    for (int k = 1; k <= s.order; ++k) {
      // Reducing k·j modulo samples keeps the angle exact to rounding for every k.
      const double theta = static_cast<double>((static_cast<long long>(k) * j) % samples) * step;
      s.A[k] += x * std::cos(theta);
      s.B[k] += x * std::sin(theta);
    }
  }
  const double norm = 2.0 / samples;
  for (int k = 0; k <= s.order; ++k) {
    s.A[k] *= norm;
    s.B[k] *= norm;
  }
  s.B[0] = 0.0;
  return s;
}

double fourier_synthesize(const FourierSeries& s, double alpha) {
  // (2020:5). cos kα, sin kα by angle addition: two trigonometric calls, error growing only
  // linearly in k (≈ k·ε, below 1e-13 for k ≤ kMaxHarmonic).
  const int order = std::clamp(s.order, 0, kMaxHarmonic);
  const double c1 = std::cos(alpha), s1 = std::sin(alpha);
  double ck = 1.0, sk = 0.0;
  double x = 0.5 * s.A[0];
  for (int k = 1; k <= order; ++k) {
    const double cn = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = cn;
    x += s.A[k] * ck + s.B[k] * sk;
  }
  return x;
}

}  // namespace spmscan
