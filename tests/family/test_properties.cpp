// test_properties.cpp: family properties — areas three ways, corners, crossings, saturation.
#include "family/properties.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "family/smooth.hpp"
#include "model/loop.hpp"
#include "model/properties.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

std::shared_ptr<const FamilyCurve> build(const FamilySpec& s) {
  auto c = make_family(s);
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message());
  return c.ok() ? c.value() : nullptr;
}

// A rectangular relay (Реле) in a triangle-wave (or cosine) drive: y jumps from −by to +by at
// x = a on the way up and back at x = −a; corners are the turning points and both ends of each
// jump. S = 2a·2by exactly. Test-only: it exercises jumps, which no smooth loop has.
class Relay final : public FamilyCurve {
 public:
  Relay(const FamilyInfo& info, double a, double bx, double by, bool smooth_x)
      : FamilyCurve(info, FamilySpec{info.name, {}, {}}),
        a_(a),
        bx_(bx),
        by_(by),
        smooth_x_(smooth_x) {}
  CurvePoint<double> at(double alpha) const override {
    const CurvePoint<Jet> p = jet_at(alpha);
    return {p.x.v, p.y.v};
  }
  CurvePoint<Jet> jet_at(double alpha) const override {
    const double t = std::fmod(std::fmod(alpha, 2 * kPi) + 2 * kPi, 2 * kPi);
    Jet x(0.0);
    if (smooth_x_) {
      x = Jet(-bx_ * std::cos(t), bx_ * std::sin(t), bx_ * std::cos(t));
    } else {
      const double slope = 2 * bx_ / kPi;
      x = t <= kPi ? Jet(-bx_ + slope * t, slope, 0) : Jet(bx_ - slope * (t - kPi), -slope, 0);
    }
    const bool low = t < kPi ? x.v < a_ : x.v <= -a_;
    return {x, Jet(low ? -by_ : by_, 0, 0)};
  }
  double branch_start(Branch b) const override { return b == Branch::kAscending ? 0 : kPi; }
  double y_scale() const override { return by_; }
  bool piecewise_linear() const override { return !smooth_x_; }
  SaturationPoints saturation() const override { return {{kPi, bx_, by_}, {0, -bx_, -by_}}; }
  std::vector<AlphaPoint> corners() const override {
    // α where x = ±a on each branch.
    const double up = smooth_x_ ? std::acos(-a_ / bx_) : kPi * (a_ + bx_) / (2 * bx_);
    const double down =
        smooth_x_ ? 2 * kPi - std::acos(a_ / bx_) : kPi + kPi * (bx_ + a_) / (2 * bx_);
    std::vector<AlphaPoint> c{{up, a_, -by_}, {up, a_, by_}, {down, -a_, by_}, {down, -a_, -by_}};
    if (!smooth_x_) {
      c.insert(c.begin(), {0, -bx_, -by_});
      c.insert(c.begin() + 3, {kPi, bx_, by_});
    }
    return c;
  }

 private:
  double a_, bx_, by_;
  bool smooth_x_;
};

const FamilyInfo kRelayInfo{"relay_test", "test relay", "", "", {}, 0, 0, nullptr};

TEST(FamilyProperties, RelayJumpsGiveExactAreasAndCrossings) {
  for (bool smooth_x : {false, true}) {
    SCOPED_TRACE(smooth_x ? "cosine drive" : "triangle drive");
    const Relay r(kRelayInfo, 0.3, 1.0, 0.5, smooth_x);
    const FamilyProperties p = family_properties(r);
    const double s = 4 * 0.3 * 0.5;
    EXPECT_NEAR(p.area_polygon, s, 1e-12);
    EXPECT_NEAR(p.area_contour, s, 1e-12);
    EXPECT_EQ(p.polygon_exact, !smooth_x);
    EXPECT_EQ(p.corners.size(), smooth_x ? 4u : 6u);
    // The jumps cross y = 0 on their vertical segments at x = ±a.
    ASSERT_EQ(p.split_points.size(), 2u);
    EXPECT_NEAR(p.split_points[0].x, 0.3, 1e-12);
    EXPECT_NEAR(p.split_points[1].x, -0.3, 1e-12);
    EXPECT_NEAR(p.coercivity, 0.3, 1e-12);
    ASSERT_EQ(p.remanence_points.size(), 2u);
    EXPECT_NEAR(p.remanence_points[0].y, -0.5, 1e-12);
    EXPECT_NEAR(p.remanence_points[1].y, 0.5, 1e-12);
    EXPECT_NEAR(p.remanence, 0.5, 1e-12);
    EXPECT_NEAR(p.hysteresis_percent, 100.0, 1e-9);
  }
}

TEST(FamilyProperties, SmoothLoopsAgreeWithTheModelsClosedForms) {
  LoopParams leaf;
  leaf.n = 1;
  LoopParams shifted;
  shifted.dalpha1_rad = 0.2;
  shifted.dalpha2_rad = -0.1;
  LoopParams tilted;
  tilted.skew_kappa_rad = 0.3;
  LoopParams m5;
  m5.m = 5;
  m5.n = 5;
  for (const LoopParams& lp : {LoopParams{}, leaf, shifted, tilted, m5}) {
    const auto c = build(smooth_spec(lp));
    ASSERT_TRUE(c);
    const FamilyProperties p = family_properties(*c);
    const auto closed = area_closed(lp);
    ASSERT_TRUE(closed && p.area_closed);
    EXPECT_EQ(p.area_closed->value, closed->value);
    EXPECT_STREQ(p.area_closed->equation, area_formula_name(closed->formula));
    // The polygon's error is O(h²) with h = 2π/65536; the midpoint rule is spectral here.
    EXPECT_NEAR(p.area_polygon, closed->value, 1e-8 * closed->value);
    EXPECT_NEAR(p.area_contour, closed->value, 1e-12 * closed->value);
    const Loop loop = Loop::make(lp).value();
    EXPECT_NEAR(p.remanence, remanence(loop), 1e-12);
    EXPECT_NEAR(p.coercivity, lp.a, 1e-12);
    EXPECT_TRUE(p.corners.empty());
    EXPECT_NEAR(p.saturation.upper.y, lp.by, 1e-12);
    EXPECT_NEAR(p.saturation.lower.y, -lp.by, 1e-12);
  }
  // m = n: the remanence by (1995:11).
  LoopParams mn;
  const auto c = build(smooth_spec(mn));
  EXPECT_NEAR(family_properties(*c).remanence, remanence_closed(mn).value(), 1e-12);
}

TEST(FamilyProperties, SumOfSmoothLoopsPolygonEqualsContour) {
  LoopParams second;
  second.n = 1;
  second.a = 0.1;
  second.dalpha3_rad = 0.4;
  const FamilySpec spec{"sum", {}, {smooth_spec(LoopParams{}), smooth_spec(second)}};
  const auto c = build(spec);
  ASSERT_TRUE(c);
  const FamilyProperties p = family_properties(*c);
  const double s = area_contour(*c, 4096);  // lib/model's trapezoidal rule, spectral here
  EXPECT_NEAR(p.area_contour, s, 1e-12 * std::abs(s));
  EXPECT_NEAR(p.area_polygon, s, 1e-8 * std::abs(s));
  // Every split point lies on y = 0 of the curve at its α.
  ASSERT_GE(p.split_points.size(), 2u);
  for (const AlphaPoint& q : p.split_points) {
    EXPECT_NEAR(c->at(q.alpha).y, 0.0, 1e-12);
    EXPECT_NEAR(c->at(q.alpha).x, q.x, 1e-12);
  }
}

TEST(FamilyProperties, EveryRegisteredFamilysAreasAgree) {
  for (const FamilyInfo& f : families()) {
    SCOPED_TRACE(f.name);
    const auto c = build(default_family_spec(f));
    ASSERT_TRUE(c);
    const FamilyProperties p = family_properties(*c);
    double extent = 0.0;  // the loop's bounding box, for absolute tolerances
    for (const AlphaPoint& q : loop_outline(*c, 4096))
      extent = std::max({extent, std::abs(q.x), std::abs(q.y)});
    const double unit = extent * extent;
    // Piecewise linear: the shoelace is exact and the midpoint rule integrates x·ẏ on straight
    // pieces within rounding, unless α runs nonlinearly along a piece (O(h²) ≈ 1e-9).
    const double tol = (p.polygon_exact ? 1e-9 : 1e-7) * unit;
    EXPECT_NEAR(p.area_polygon, p.area_contour, tol);
    if (p.area_closed) {
      EXPECT_NEAR(p.area_closed->value, p.area_polygon, tol) << p.area_closed->equation;
    }
    for (const AlphaPoint& q : p.split_points)
      EXPECT_EQ(q.y, 0.0);
    for (const AlphaPoint& q : p.remanence_points)
      EXPECT_EQ(q.x, 0.0);
    EXPECT_GE(p.saturation.upper.y, p.saturation.lower.y);
    EXPECT_EQ(p.sub_loops, c->sub_loops());
  }
}

}  // namespace
}  // namespace spmscan
