// binomial.hpp: binomial coefficients with the papers' convention C(l,k) = 0 outside 0 ≤ k ≤ l.
#pragma once

namespace spmscan {

/// C(l, k) = l!/(k!(l−k)!) for 0 ≤ k ≤ l, else 0 — the convention the area and Fourier
/// formulas need (2020 text after eq. 3; (1995:27) at m = 1).
constexpr double binomial(int l, int k) {
  if (k < 0 || k > l || l < 0) return 0.0;
  if (k > l - k) k = l - k;
  double r = 1.0;
  for (int i = 1; i <= k; ++i)
    r = r * (l - k + i) / i;
  return r;
}

/// C(l, k/2) for a numerator k that may be odd: a half-integer lower index gives 0 (2020:6, 25).
constexpr double binomial_half(int l, int twice_k) {
  return (twice_k % 2 != 0) ? 0.0 : binomial(l, twice_k / 2);
}

}  // namespace spmscan
