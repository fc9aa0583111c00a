// extremes.cpp: saturation points by sampling, corners and golden-section refinement.
#include "family/extremes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace spmscan {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Golden-section search for the extreme of s·y(α) on [lo, hi] (s = +1 max, −1 min).
double refine(const FamilyCurve& c, double lo, double hi, double s) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = s * c.at(x1).y, f2 = s * c.at(x2).y;
  for (int i = 0; i < 80 && hi - lo > 1e-13; ++i) {
    if (f1 < f2) {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = s * c.at(x2).y;
    } else {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = s * c.at(x1).y;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

SaturationPoints saturation_by_search(const FamilyCurve& c) {
  const double a0 = c.branch_start(Branch::kAscending);
  std::vector<double> alphas;
  alphas.reserve(kExtremeSamples + 16);
  for (int i = 0; i < kExtremeSamples; ++i)
    alphas.push_back(a0 + kTwoPi * i / kExtremeSamples);
  for (const AlphaPoint& p : c.corners())
    alphas.push_back(a0 + std::fmod(std::fmod(p.alpha - a0, kTwoPi) + kTwoPi, kTwoPi));
  std::sort(alphas.begin(), alphas.end());

  std::vector<double> ys(alphas.size());
  double hi = -INFINITY, lo = INFINITY;
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    ys[i] = c.at(alphas[i]).y;
    hi = std::max(hi, ys[i]);
    lo = std::min(lo, ys[i]);
  }
  const double tol = 1e-12 * std::max(1.0, hi - lo);
  const double step = kTwoPi / kExtremeSamples;
  auto pick = [&](std::size_t from, double target, double s) {
    // The first hit at or after `from`, wrapping round the period.
    std::size_t k = from;
    for (std::size_t j = 0; j < alphas.size(); ++j) {
      const std::size_t i = (from + j) % alphas.size();
      if (std::abs(ys[i] - target) <= tol) {
        k = i;
        break;
      }
    }
    // A sampled extreme whose neighbours are lower lies in a smooth hump: refine it.
    const bool hump = k > 0 && k + 1 < alphas.size() && s * (ys[k] - ys[k - 1]) > tol &&
                      s * (ys[k] - ys[k + 1]) > tol;
    double alpha = hump ? refine(c, alphas[k] - step, alphas[k] + step, s) : alphas[k];
    if (hump && s * c.at(alpha).y < s * ys[k]) alpha = alphas[k];
    const CurvePoint<double> p = c.at(alpha);
    return std::pair{k, AlphaPoint{alpha, p.x, p.y}};
  };
  const auto [ku, upper] = pick(0, hi, 1.0);
  return {upper, pick(ku, lo, -1.0).second};
}

}  // namespace spmscan
