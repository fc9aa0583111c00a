// minor_sequence.cpp: the identification drive as straight segments between reversal levels.
#include "fit/minor_sequence.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan {
namespace {

// Appends the straight segment from the last drive to `to` (excluding the start).
void go(std::vector<double>& v, double to, double span, double per_span) {
  const double from = v.back();
  const int n = std::max(4, static_cast<int>(std::ceil(std::abs(to - from) / span * per_span)));
  for (int i = 1; i <= n; ++i)
    v.push_back(from + (to - from) * i / n);
}

}  // namespace

std::vector<double> minor_law_drive(double v_lo, double v_hi, double samples_per_span) {
  const double span = v_hi - v_lo, mid = 0.5 * (v_lo + v_hi), half = 0.5 * span;
  const double per = std::max(8.0, samples_per_span);
  std::vector<double> v{v_lo};
  auto to = [&](double level) { go(v, level, span, per); };
  // 1. The decaying triangle (first reversal at the upper saturation point).
  double sign = 1.0;
  for (double a : {1.0, 0.85, 0.7, 0.55, 0.4, 0.25, 0.15, 0.08}) {
    to(mid + sign * a * half);
    sign = -sign;
  }
  to(v_lo);
  // 2. FORCs from both saturation points.
  for (double f : {0.1, 0.25, 0.4, 0.55, 0.7, 0.85}) {
    to(v_lo + f * span);
    to(v_lo);
  }
  to(v_hi);
  for (double f : {0.1, 0.25, 0.4, 0.55, 0.7, 0.85}) {
    to(v_hi - f * span);
    to(v_hi);
  }
  // 3. Loops about offset centres, each entered from a saturation point.
  for (double c : {0.3, -0.3, 0.6, -0.6}) {
    for (double a : {0.5, 0.25, 0.1}) {
      const double centre = mid + c * half, h = 0.5 * a * span;
      to(c > 0 ? v_hi : v_lo);
      if (std::abs(c) * half + h > half) continue;
      for (int rep = 0; rep < 2; ++rep) {
        to(centre - h);
        to(centre + h);
      }
    }
  }
  to(v_lo);
  return v;
}

std::vector<double> near_full_targets(double v_lo, double v_hi, double samples_per_span,
                                      double margin) {
  const double span = v_hi - v_lo;
  const double per = std::max(8.0, samples_per_span);
  std::vector<double> v{v_lo};
  for (int c = 0; c < 3; ++c) {
    go(v, v_hi - margin * span, span, per);
    go(v, v_lo + margin * span, span, per);
  }
  go(v, v_lo, span, per);
  return v;
}

}  // namespace spmscan
