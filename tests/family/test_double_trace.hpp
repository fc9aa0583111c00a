// test_double_trace.hpp: test helpers for compound loops — gaps, crossings, winding numbers.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "family/family.hpp"

namespace spmscan::trace {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// The loop sampled at α = (i + offset)·2π/n, i = 0 … n − 1 (a closed polygon).
inline std::vector<CurvePoint<double>> polygon(const Curve& c, int n, double offset = 0.5) {
  std::vector<CurvePoint<double>> p;
  for (int i = 0; i < n; ++i)
    p.push_back(c.at((i + offset) * kTwoPi / n));
  return p;
}

/// The largest distance between consecutive samples α = 2πi/n, i = 0 … n (the last step wraps
/// from just below 2π to 2π ≡ 0).
inline double max_gap(const Curve& c, int n) {
  double g = 0.0;
  CurvePoint<double> prev = c.at(0.0);
  for (int i = 1; i <= n; ++i) {
    const CurvePoint<double> q = c.at(kTwoPi * i / n);
    g = std::max(g, std::hypot(q.x - prev.x, q.y - prev.y));
    prev = q;
  }
  return g;
}

/// Sign of the turn a → b → c.
inline int orient(CurvePoint<double> a, CurvePoint<double> b, CurvePoint<double> c) {
  const double v = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double s = 1e-15 * (std::abs(b.x - a.x) + std::abs(b.y - a.y)) *
                   (std::abs(c.x - a.x) + std::abs(c.y - a.y));
  return v > s ? 1 : (v < -s ? -1 : 0);
}

/// Pairs of non-adjacent edges of the closed polygon that cross properly (each separates the
/// other's ends).
inline int proper_crossings(const std::vector<CurvePoint<double>>& p) {
  const std::size_t n = p.size();
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = p[i], b = p[(i + 1) % n];
    const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
    const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the wrap
      const auto c = p[j], d = p[(j + 1) % n];
      if (std::max(c.x, d.x) < x0 || std::min(c.x, d.x) > x1 || std::max(c.y, d.y) < y0 ||
          std::min(c.y, d.y) > y1)
        continue;
      if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0) ++count;
    }
  }
  return count;
}

/// The winding number of the closed polygon around q.
inline int winding(const std::vector<CurvePoint<double>>& p, CurvePoint<double> q) {
  int w = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto a = p[i], b = p[(i + 1) % p.size()];
    if (a.y <= q.y) {
      if (b.y > q.y && orient(a, b, q) > 0) ++w;
    } else if (b.y <= q.y && orient(a, b, q) < 0) {
      --w;
    }
  }
  return w;
}

/// The lowest and highest winding numbers over a grid of points inside the loop's bounding box:
/// {0, 1} for loops traced counter-clockwise without crossing; a negative one where a sub-loop
/// is traced clockwise, i.e. the loop crosses itself.
inline std::pair<int, int> winding_range(const Curve& c, int n = 1024, int grid = 60) {
  const auto p = polygon(c, n, 0.0);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& q : p)
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  int lo = 0, hi = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      // Irrational offsets keep the grid off the loop's own lines (e.g. through the origin).
      const CurvePoint<double> q{x0 + (x1 - x0) * (i + 0.5 + 0.0123) / grid,
                                 y0 + (y1 - y0) * (j + 0.5 + 0.0321) / grid};
      const int w = winding(p, q);
      lo = std::min(lo, w), hi = std::max(hi, w);
    }
  return {lo, hi};
}

/// Built, or the test fails with the error.
inline std::shared_ptr<const FamilyCurve> build(const FamilySpec& s) {
  auto c = make_family(s);
  if (!c) ADD_FAILURE() << s.family << ": " << c.error().message();
  return c ? c.value() : nullptr;
}

}  // namespace spmscan::trace
