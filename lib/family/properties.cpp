// properties.cpp: areas (closed form, polygon, contour), corners and axis crossings of a family
// loop.
#include "family/properties.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/brent.hpp"
#include "model/properties.hpp"

namespace spmscan {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Corners closer in α than this are the two ends of one jump.
constexpr double kSameAlpha = 1e-12;
// A coordinate within this fraction of the loop's extent is on the axis: corners computed from
// exact formulas land there with rounding residue such as sin π ≈ 1.2e-16.
constexpr double kOnAxis = 1e-12;
// A step in α small enough that the curve beside a jump is its one-sided limit there.
constexpr double kLimitStep = 1e-9;
// Fewest midpoint-rule points on one smooth piece, however short.
constexpr int kMinPiecePoints = 16;

// α mapped into [a0, a0 + 2π).
double wrap(double alpha, double a0) {
  double d = std::fmod(alpha - a0, kTwoPi);
  if (d < 0.0) d += kTwoPi;
  return a0 + (d >= kTwoPi ? 0.0 : d);
}

// The corners at one α: one point for a kink, both ends (in travel order) for a jump.
struct Node {
  double alpha;
  std::vector<AlphaPoint> points;
};

std::vector<Node> corner_nodes(const FamilyCurve& c) {
  const double a0 = c.branch_start(Branch::kAscending);
  std::vector<AlphaPoint> cs = c.corners();
  for (AlphaPoint& p : cs)
    p.alpha = wrap(p.alpha, a0);
  std::stable_sort(cs.begin(), cs.end(),
                   [](const AlphaPoint& u, const AlphaPoint& v) { return u.alpha < v.alpha; });
  std::vector<Node> nodes;
  for (const AlphaPoint& p : cs) {
    if (nodes.empty() || p.alpha - nodes.back().alpha > kSameAlpha) nodes.push_back({p.alpha, {}});
    nodes.back().points.push_back(p);
  }
  // A jump's ends in travel order: the first is where the curve arrives from (its left limit).
  // The contract leaves the order at the period's start open; continuity decides it.
  for (Node& n : nodes) {
    if (n.points.size() < 2) continue;
    const CurvePoint<double> left = c.at(n.alpha - kLimitStep), right = c.at(n.alpha + kLimitStep);
    const auto dist = [](const AlphaPoint& p, const CurvePoint<double>& q) {
      return std::hypot(p.x - q.x, p.y - q.y);
    };
    const AlphaPoint &first = n.points.front(), &last = n.points.back();
    if (dist(last, left) + dist(first, right) < dist(first, left) + dist(last, right)) {
      std::reverse(n.points.begin(), n.points.end());
    }
  }
  return nodes;
}

double half_spread(const std::vector<AlphaPoint>& pts, bool of_x) {
  if (pts.empty()) return std::numeric_limits<double>::quiet_NaN();
  double lo = INFINITY, hi = -INFINITY;
  for (const AlphaPoint& p : pts) {
    const double v = of_x ? p.x : p.y;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return 0.5 * (hi - lo);
}

// The smooth loop's crossings by lib/model, which also finds touching zeros.
std::vector<AlphaPoint> smooth_crossings(const FamilyCurve& c, bool zero_y) {
  const Intercepts r = zero_y ? x_intercepts(c) : y_intercepts(c);
  std::vector<AlphaPoint> out;
  for (int i = 0; i < r.count; ++i) {
    const double a = r.alpha[static_cast<std::size_t>(i)];
    const double v = r.value[static_cast<std::size_t>(i)];
    out.push_back(zero_y ? AlphaPoint{a, v, 0.0} : AlphaPoint{a, 0.0, v});
  }
  return out;
}

}  // namespace

std::vector<AlphaPoint> loop_outline(const FamilyCurve& c, int samples) {
  const std::vector<Node> nodes = corner_nodes(c);
  std::vector<AlphaPoint> out;
  if (c.piecewise_linear() && !nodes.empty()) {
    for (const Node& n : nodes)
      out.insert(out.end(), n.points.begin(), n.points.end());
    return out;
  }
  const double a0 = c.branch_start(Branch::kAscending);
  out.reserve(static_cast<std::size_t>(samples) + 2 * nodes.size());
  std::size_t next = 0;
  for (int k = 0; k < samples; ++k) {
    const double alpha = a0 + kTwoPi * k / samples;
    bool on_corner = false;
    for (; next < nodes.size() && nodes[next].alpha < alpha + kSameAlpha; ++next) {
      on_corner = on_corner || nodes[next].alpha > alpha - kSameAlpha;
      out.insert(out.end(), nodes[next].points.begin(), nodes[next].points.end());
    }
    if (on_corner) continue;
    const CurvePoint<double> p = c.at(alpha);
    out.push_back({alpha, p.x, p.y});
  }
  for (; next < nodes.size(); ++next)
    out.insert(out.end(), nodes[next].points.begin(), nodes[next].points.end());
  return out;
}

double family_area_polygon(const FamilyCurve& c, int samples) {
  return polygon_area(loop_outline(c, samples));
}

double family_area_contour(const FamilyCurve& c, int samples) {
  const std::vector<Node> nodes = corner_nodes(c);
  const double a0 = c.branch_start(Branch::kAscending);
  // The smooth pieces between corners, where x·dy/dα is smooth: the midpoint rule never
  // evaluates the derivative at a corner, where it has two values.
  std::vector<std::pair<double, double>> pieces;
  if (nodes.empty()) pieces.emplace_back(a0, a0 + kTwoPi);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double hi = i + 1 < nodes.size() ? nodes[i + 1].alpha : nodes.front().alpha + kTwoPi;
    pieces.emplace_back(nodes[i].alpha, hi);
  }
  double s = 0.0;
  for (const auto& [lo, hi] : pieces) {
    if (!(hi - lo > kSameAlpha)) continue;
    const int n =
        std::max(kMinPiecePoints, static_cast<int>(std::ceil(samples * (hi - lo) / kTwoPi)));
    const double h = (hi - lo) / n;
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const CurvePoint<Jet> p = c.jet_at(lo + (j + 0.5) * h);
      sum += p.x.v * p.y.d;  // (2020:78)
    }
    s += sum * h;
  }
  // A jump is the straight segment between its ends: ∫ x dy over it is the trapezoid.
  for (const Node& n : nodes) {
    for (std::size_t k = 0; k + 1 < n.points.size(); ++k) {
      const AlphaPoint &p = n.points[k], &q = n.points[k + 1];
      s += 0.5 * (p.x + q.x) * (q.y - p.y);
    }
  }
  return s;
}

std::vector<AlphaPoint> axis_crossings(const FamilyCurve& c, bool zero_y) {
  const double a0 = c.branch_start(Branch::kAscending);
  std::vector<AlphaPoint> out;
  if (c.smooth_loop() != nullptr) {
    out = smooth_crossings(c, zero_y);
  } else {
    const std::vector<AlphaPoint> v = loop_outline(c);
    const std::size_t n = v.size();
    const auto coord = [zero_y](const AlphaPoint& p) { return zero_y ? p.y : p.x; };
    double scale = 0.0;
    for (const AlphaPoint& p : v)
      scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
    const double tol = kOnAxis * scale;
    const auto sign = [&](std::size_t i) {
      const double f = coord(v[i % n]);
      return std::abs(f) <= tol ? 0 : (f < 0.0 ? -1 : 1);
    };
    const auto on_axis = [zero_y](AlphaPoint p) {
      (zero_y ? p.y : p.x) = 0.0;
      return p;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const int si = sign(i), sj = sign(i + 1);
      if (si == 0) {
        // An isolated zero, or an end of a stretch lying on the axis.
        if (sign(i + n - 1) != 0 || sj != 0) out.push_back(on_axis(v[i]));
        continue;
      }
      if (sj == 0 || si == sj) continue;
      const AlphaPoint& p = v[i];
      const AlphaPoint& q = v[(i + 1) % n];
      const double alpha_q = i + 1 < n ? q.alpha : q.alpha + kTwoPi;
      const double fp = coord(p), fq = coord(q);
      if (alpha_q - p.alpha <= kSameAlpha) {  // a jump: its straight segment crosses the axis
        const double t = fp / (fp - fq);
        out.push_back(on_axis({p.alpha, p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)}));
        continue;
      }
      const auto f = [&](double a) {
        const CurvePoint<double> r = c.at(a);
        return zero_y ? r.y : r.x;
      };
      const double root = brent_root(f, p.alpha, alpha_q, fp, fq, 1e-15);
      const CurvePoint<double> r = c.at(root);
      out.push_back(on_axis({root, r.x, r.y}));
    }
  }
  for (AlphaPoint& p : out)
    p.alpha = wrap(p.alpha, a0);
  std::stable_sort(out.begin(), out.end(),
                   [](const AlphaPoint& u, const AlphaPoint& v) { return u.alpha < v.alpha; });
  return out;
}

FamilyProperties family_properties(const FamilyCurve& c) {
  FamilyProperties r;
  r.area_closed = c.area_closed();
  for (const Node& n : corner_nodes(c))
    r.corners.insert(r.corners.end(), n.points.begin(), n.points.end());
  r.polygon_exact = c.piecewise_linear() && !r.corners.empty();
  const std::vector<AlphaPoint> outline = loop_outline(c);
  r.polygon_vertices = static_cast<int>(outline.size());
  r.area_polygon = polygon_area(outline);
  r.area_contour = family_area_contour(c);
  r.split_points = axis_crossings(c, true);
  r.remanence_points = axis_crossings(c, false);
  r.saturation = c.saturation();
  r.coercivity = half_spread(r.split_points, true);
  r.remanence = half_spread(r.remanence_points, false);
  r.hysteresis_percent = hysteresis_percent(r.remanence, c.y_scale());
  r.sub_loops = c.sub_loops();
  r.derived = c.derived();
  return r;
}

}  // namespace spmscan
