// triple_crossings.cpp: branch crossings by sampling both branches at common heights.
#include "family/triple_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace spmscan {

namespace {

constexpr int kSamples = 2048;

struct Sample {
  double y, x;
};

// The branch starting at b sampled over π of α, sorted by increasing y.
std::vector<Sample> branch(const Curve& c, Branch b) {
  std::vector<Sample> s;
  const double a0 = c.branch_start(b);
  for (int i = 0; i <= kSamples; ++i) {
    const CurvePoint<double> p = c.at(a0 + std::numbers::pi * i / kSamples);
    s.push_back({p.y, p.x});
  }
  std::sort(s.begin(), s.end(), [](Sample u, Sample v) { return u.y < v.y; });
  return s;
}

double x_at(const std::vector<Sample>& s, double y) {
  auto hi = std::lower_bound(s.begin(), s.end(), y, [](Sample u, double v) { return u.y < v; });
  if (hi == s.begin()) return hi->x;
  if (hi == s.end()) return s.back().x;
  const auto lo = hi - 1;
  const double t = hi->y > lo->y ? (y - lo->y) / (hi->y - lo->y) : 0.0;
  return lo->x + t * (hi->x - lo->x);
}

}  // namespace

std::vector<double> branch_crossings(const Curve& c) {
  const std::vector<Sample> up = branch(c, Branch::kAscending);
  const std::vector<Sample> down = branch(c, Branch::kDescending);
  const double lo = std::max(up.front().y, down.front().y);
  const double hi = std::min(up.back().y, down.back().y);
  const double tol = 1e-9 * (std::abs(hi) + std::abs(lo) + 1.0);
  std::vector<double> out;
  int sign = 0;
  double last = lo;
  // Stay clear of the ends, where the branches meet at the saturation points.
  for (int i = 1; i < kSamples; ++i) {
    const double y = lo + (hi - lo) * i / kSamples;
    const double d = x_at(up, y) - x_at(down, y);
    const int s = d > tol ? 1 : (d < -tol ? -1 : 0);
    if (s != 0 && sign != 0 && s != sign) out.push_back(0.5 * (last + y));
    if (s != 0) sign = s, last = y;
  }
  return out;
}

}  // namespace spmscan
