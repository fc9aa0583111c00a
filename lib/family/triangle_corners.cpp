// triangle_corners.cpp: merging corner lists, the shoelace area.
#include "family/triangle_corners.hpp"

#include <algorithm>
#include <cmath>

#include "family/pulse.hpp"

namespace spmscan {

namespace {

// Two corners closer than this (relative to the loop's size) are one.
constexpr double kSameCorner = 1e-12;

bool same_point(const AlphaPoint& p, const AlphaPoint& q, double scale) {
  return std::abs(p.x - q.x) <= kSameCorner * scale && std::abs(p.y - q.y) <= kSameCorner * scale;
}

}  // namespace

std::vector<AlphaPoint> tidy_corners(std::vector<AlphaPoint> pts) {
  double scale = 1.0;
  for (const AlphaPoint& p : pts)
    scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
  std::vector<AlphaPoint> out;
  for (const AlphaPoint& p : pts)
    if (out.empty() || !same_point(out.back(), p, scale)) out.push_back(p);
  if (out.size() > 1 && same_point(out.back(), out.front(), scale)) out.pop_back();
  return out;
}

double polygon_area(const std::vector<AlphaPoint>& c) {
  double s = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const AlphaPoint& p = c[i];
    const AlphaPoint& q = c[(i + 1) % c.size()];
    s += p.x * q.y - q.x * p.y;
  }
  return 0.5 * s;
}

double alpha_in_period(double alpha, double start) {
  const double r = std::fmod(alpha - start, kPulsePeriod);
  return start + (r < 0.0 ? r + kPulsePeriod : r);
}

std::vector<AlphaPoint> triangle_pulse_corners(const FamilyCurve& c, double start, double d1,
                                               double d2, double d3) {
  // tri_c(α + Δα1) turns at α + Δα1 = 0, T/2; tri_s(α + Δα) at α + Δα = T/4, 3T/4.
  constexpr double kT = kPulsePeriod;
  std::vector<double> alphas;
  for (int k = 0; k < 2; ++k) {
    alphas.push_back(alpha_in_period(k * kT / 2.0 - d1, start));
    alphas.push_back(alpha_in_period(kT / 4.0 + k * kT / 2.0 - d2, start));
    alphas.push_back(alpha_in_period(kT / 4.0 + k * kT / 2.0 - d3, start));
  }
  std::sort(alphas.begin(), alphas.end());
  std::vector<AlphaPoint> pts;
  for (double al : alphas) {
    const CurvePoint<double> p = c.at(al);
    pts.push_back({al, p.x, p.y});
  }
  return tidy_corners(std::move(pts));
}

}  // namespace spmscan
