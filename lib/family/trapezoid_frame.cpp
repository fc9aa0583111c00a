// trapezoid_frame.cpp: corners by slope jumps, saturation points by corners and bisection.
#include "family/trapezoid_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace spmscan {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double alpha) {
  const double w = std::fmod(alpha, kTwoPi);
  return w < 0.0 ? w + kTwoPi : w;
}

// Unit tangent of (x/sx, y/sy); zero when the curve stands still.
std::pair<double, double> direction(const CurvePoint<Jet>& p, double sx, double sy) {
  const double dx = p.x.d / sx, dy = p.y.d / sy;
  const double r = std::hypot(dx, dy);
  return r > 1e-12 ? std::pair{dx / r, dy / r} : std::pair{0.0, 0.0};
}

// The root of dy/dα between lo and hi, where its sign changes.
double stationary(const Curve& c, double lo, double hi) {
  const bool rising_lo = c.jet_at(lo).y.d > 0.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((c.jet_at(mid).y.d > 0.0) == rising_lo ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The candidates wrapped into [0, 2π), sorted, without duplicates (2π ≡ 0 included).
std::vector<double> wrapped_unique(const std::vector<double>& candidates) {
  std::vector<double> alphas;
  for (double a : candidates)
    alphas.push_back(wrap(a));
  std::sort(alphas.begin(), alphas.end());
  alphas.erase(
      std::unique(alphas.begin(), alphas.end(), [](double u, double v) { return v - u < 1e-12; }),
      alphas.end());
  if (alphas.size() > 1 && alphas.back() - alphas.front() > kTwoPi - 1e-12) alphas.pop_back();
  return alphas;
}

// The curve's extent |x|, |y| over 64 samples (1 where it is 0): the scale of its directions.
std::pair<double, double> extent(const Curve& c) {
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i < 64; ++i) {
    const CurvePoint<double> p = c.at(kTwoPi * i / 64);
    sx = std::max(sx, std::abs(p.x)), sy = std::max(sy, std::abs(p.y));
  }
  return {sx > 0.0 ? sx : 1.0, sy > 0.0 ? sy : 1.0};
}

// A corner: the direction of travel differs on the two sides (a bend or a reversal), or the
// curve stops or starts there.
std::vector<double> corners_among(const Curve& c, const std::vector<double>& alphas) {
  const auto [sx, sy] = extent(c);
  constexpr double h = 1e-8;
  std::vector<double> kinks;
  for (double a : alphas) {
    const auto l = direction(c.jet_at(a - h), sx, sy), r = direction(c.jet_at(a + h), sx, sy);
    const bool still_l = l.first == 0.0 && l.second == 0.0;
    const bool still_r = r.first == 0.0 && r.second == 0.0;
    if (still_l != still_r || std::hypot(l.first - r.first, l.second - r.second) > 1e-5)
      kinks.push_back(a);
  }
  return kinks;
}

// Extreme candidates: the corners and the interior roots of dy/dα between them, sorted.
std::vector<double> extreme_candidates(const Curve& c, const std::vector<double>& kinks) {
  std::vector<double> ext = kinks;
  const std::size_t nk = kinks.size();
  const double span0 = nk > 0 ? 0.0 : kTwoPi;
  for (std::size_t i = 0; i < std::max<std::size_t>(nk, 1); ++i) {
    const double lo = nk > 0 ? kinks[i] : 0.0;
    const double hi = nk > 0 ? (i + 1 < nk ? kinks[i + 1] : kinks[0] + kTwoPi) : span0;
    constexpr int kSteps = 64;
    double prev = c.jet_at(lo + (hi - lo) * 0.5 / kSteps).y.d;
    for (int j = 1; j < kSteps; ++j) {
      const double a1 = lo + (hi - lo) * (j + 0.5) / kSteps;
      const double cur = c.jet_at(a1).y.d;
      if ((prev > 0.0 && cur < 0.0) || (prev < 0.0 && cur > 0.0))
        ext.push_back(wrap(stationary(c, a1 - (hi - lo) / kSteps, a1)));
      prev = cur;
    }
  }
  std::sort(ext.begin(), ext.end());
  return ext;
}

// a moved by whole periods into [from, from + 2π), so corners at T/8 multiples stay exact.
double into(double a, double from) {
  while (a < from - 1e-12)
    a += kTwoPi;
  while (a >= from + kTwoPi - 1e-12)
    a -= kTwoPi;
  return a;
}

// The saturation points among the extreme candidates `ext`: where y arrives at its maximum and
// then at its minimum; sets f's saturation, branch starts and y_scale.
void set_saturation(const Curve& c, const std::vector<double>& ext, CornerFrame& f) {
  std::vector<double> ys;
  for (double a : ext)
    ys.push_back(c.at(a).y);
  const double hi = *std::max_element(ys.begin(), ys.end());
  const double lo = *std::min_element(ys.begin(), ys.end());
  const double tol = 1e-12 * std::max(1.0, hi - lo);
  const std::size_t n = ext.size();
  // The first candidate at the target whose predecessor is not: where y arrives there.
  auto arrival = [&](std::size_t from, double target) {
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = (from + j) % n, p = (i + n - 1) % n;
      if (std::abs(ys[i] - target) <= tol && std::abs(ys[p] - target) > tol) return i;
    }
    return from;
  };
  const std::size_t iu = arrival(0, hi), il = arrival(iu, lo);
  const double up = into(ext[iu], -std::numbers::pi);  // the upper saturation point in [−π, π)
  double down = ext[il];
  while (down <= up)
    down += kTwoPi;
  while (down > up + kTwoPi)
    down -= kTwoPi;
  f.ascending_start = down - kTwoPi;
  f.descending_start = up;
  const CurvePoint<double> pu = c.at(up), pd = c.at(down);
  f.saturation = {{up, pu.x, pu.y}, {down, pd.x, pd.y}};
  f.y_scale = std::max({std::abs(hi), std::abs(lo), 1e-300});
}

}  // namespace

std::vector<double> trp_s_corners(double shift, double d) {
  // trp_s kinks where it reaches ±1 and leaves it: u = ±w and T/2 ± w with w = (D − d)/4.
  const double w = (kPulsePeriod - 2.0 * d) / 4.0, h = kPulsePeriod / 2.0;
  return {wrap(w - shift), wrap(w + d - shift), wrap(h + w - shift), wrap(h + w + d - shift)};
}

std::vector<double> trp_c_corners(double shift, double d) {
  return trp_s_corners(shift + kPulsePeriod / 4.0, d);
}

CornerFrame corner_frame(const Curve& c, const std::vector<double>& candidates) {
  const std::vector<double> kinks = corners_among(c, wrapped_unique(candidates));
  CornerFrame f;
  set_saturation(c, extreme_candidates(c, kinks), f);
  for (double a : kinks) {
    const double k = into(a, f.ascending_start);
    const CurvePoint<double> p = c.at(k);
    f.corners.push_back({k, p.x, p.y});
  }
  std::sort(f.corners.begin(), f.corners.end(),
            [](const AlphaPoint& u, const AlphaPoint& v) { return u.alpha < v.alpha; });
  return f;
}

}  // namespace spmscan
