// test_double.cpp: double loops joined at the saturation point (2020:62–63) and at x_max (64–66).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "family/double_join.hpp"
#include "model/loop.hpp"
#include "test_double_trace.hpp"

namespace spmscan {
namespace {

using trace::build;
constexpr double kPi = std::numbers::pi;

FamilySpec classical() {
  return {"smooth", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"m", 3}, {"n", 3}}, {}};
}
FamilySpec backlash() {
  return {"backlash_gain",
          {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 80}, {"gamma_deg", 15}},
          {}};
}
FamilySpec joined(const char* family, FamilySpec part, bool self) {
  return {family, {{"self_intersecting", self ? 1.0 : 0.0}}, {std::move(part)}};
}

// No jump anywhere, the wrap included: the largest step between samples halves with the step.
void expect_traced_without_lifting(const FamilyCurve& c) {
  const double g1 = trace::max_gap(c, 4096), g2 = trace::max_gap(c, 8192);
  EXPECT_GT(g1 / g2, 1.8) << c.info().name;
  EXPECT_LT(g1 / g2, 2.2) << c.info().name;
  EXPECT_LT(g1, 0.01) << c.info().name;
}

void expect_continuous_at_joins(const JoinedLoop& c) {
  for (double j : c.joins()) {
    for (double eps : {1e-6, 1e-8}) {
      const auto l = c.at(j - eps), r = c.at(j + eps);
      EXPECT_LT(std::hypot(l.x - r.x, l.y - r.y), 100.0 * eps) << c.info().name << " at " << j;
    }
  }
}

TEST(DoubleSaturation, ContinuousAtJoinsAndTracedWithoutLifting) {
  for (const FamilySpec& part : {classical(), backlash()})
    for (bool self : {false, true}) {
      const auto c = build(joined("double_saturation", part, self));
      ASSERT_TRUE(c);
      expect_traced_without_lifting(*c);
      expect_continuous_at_joins(dynamic_cast<const JoinedLoop&>(*c));
      EXPECT_EQ(c->sub_loops(), 2);
    }
}

TEST(DoubleSaturation, JoinsAtTheOriginAndReachesTwiceTheSaturationPoint) {
  // A part whose saturation point is not at α = π/2: y = by·sin(α + Δα3).
  FamilySpec part = classical();
  part.values["dalpha3_rad"] = 0.4;
  const auto c = build(joined("double_saturation", part, false));
  ASSERT_TRUE(c);
  for (double a : {0.0, kPi, 2.0 * kPi - 1e-12}) {
    EXPECT_NEAR(c->at(a).x, 0.0, 1e-9);
    EXPECT_NEAR(c->at(a).y, 0.0, 1e-9);
  }
  const SaturationPoints s = c->saturation();
  EXPECT_NEAR(s.upper.x, 1.2, 1e-9);
  EXPECT_NEAR(s.upper.y, 1.6, 1e-9);
  EXPECT_NEAR(s.lower.x, -1.2, 1e-9);
  EXPECT_NEAR(s.lower.y, -1.6, 1e-9);
}

TEST(DoubleSaturation, EightCrossesItselfAndZeroDoesNot) {
  // Smooth parts: a proper segment crossing at the join; the "0" only touches there.
  for (bool self : {false, true}) {
    const auto c = build(joined("double_saturation", classical(), self));
    ASSERT_TRUE(c);
    EXPECT_EQ(trace::proper_crossings(trace::polygon(*c, 2000)) > 0, self) << self;
  }
  // Piecewise parts meet along a common whisker line (collinear, no proper crossing): the "8"
  // shows as its second sub-loop traced clockwise (winding number −1).
  for (const FamilySpec& part : {classical(), backlash()})
    for (bool self : {false, true}) {
      const auto c = build(joined("double_saturation", part, self));
      ASSERT_TRUE(c);
      const auto [lo, hi] = trace::winding_range(*c);
      EXPECT_EQ(hi, 1);
      EXPECT_EQ(lo, self ? -1 : 0) << part.family << " " << self;
    }
}

TEST(DoubleSaturation, CornersAreTheJoinsAndThePartsCornersInAlphaOrder) {
  const auto c = build(joined("double_saturation", backlash(), false));
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->piecewise_linear());
  const auto corners = c->corners();
  ASSERT_GE(corners.size(), 10u);
  const double a0 = c->branch_start(Branch::kAscending);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    EXPECT_GE(corners[i].alpha, a0);
    EXPECT_LT(corners[i].alpha, a0 + 2.0 * kPi);
    if (i > 0) {
      EXPECT_GT(corners[i].alpha, corners[i - 1].alpha);
    }
    // A corner is a slope jump: the loop is straight on each side (piecewise linear).
    const auto p = c->at(corners[i].alpha);
    EXPECT_NEAR(p.x, corners[i].x, 1e-12);
  }
  // The polygon through the corners is the loop.
  for (int i = 0; i < 500; ++i) {
    const double a = a0 + 2.0 * kPi * (i + 0.37) / 500;
    std::size_t k = 0;
    while (k + 1 < corners.size() && corners[k + 1].alpha <= a)
      ++k;
    const AlphaPoint& u = corners[k];
    const AlphaPoint v = k + 1 < corners.size()
                             ? corners[k + 1]
                             : AlphaPoint{corners[0].alpha + 2.0 * kPi, corners[0].x, corners[0].y};
    const double t = (a - u.alpha) / (v.alpha - u.alpha);
    EXPECT_NEAR(c->at(a).x, u.x + t * (v.x - u.x), 1e-9);
    EXPECT_NEAR(c->at(a).y, u.y + t * (v.y - u.y), 1e-9);
  }
}

// dx/dα of (2020:13) written out as (2020:64), with the corrected â, b̂x.
double eq64(const Loop& l, double a) {
  const LoopParams& p = l.params();
  const double u = a + p.dalpha1_rad, v = a + p.dalpha2_rad;
  return p.m * l.corrected().a_hat * std::sin(u) * std::pow(std::cos(u), p.m - 1) -
         p.n * l.corrected().bx_hat * std::cos(v) * std::pow(std::sin(v), p.n - 1);
}

TEST(DoubleXmax, AlphaMaxSolves64AndIsTheLargestX) {
  // m = 1 loops reach beyond bx near saturation, so x_max is not at the saturation point.
  for (double d1 : {0.0, 0.3, -0.2}) {
    FamilySpec part{
        "smooth",
        {{"a", 0.25}, {"bx", 0.6}, {"by", 0.8}, {"m", 1}, {"n", 3}, {"dalpha1_rad", d1}},
        {}};
    const auto c = build(joined("double_xmax", part, false));
    const auto p = build(part);
    ASSERT_TRUE(c && p);
    const double am = c->derived().front().value;
    EXPECT_LT(std::abs(eq64(*p->smooth_loop(), am)), 1e-9) << d1;
    const double xm = p->at(am).x;
    EXPECT_GT(xm, 0.6 + 1e-3);
    for (int i = 0; i < 1000; ++i)
      EXPECT_LE(p->at(2.0 * kPi * i / 1000).x, xm + 1e-12);
  }
}

TEST(DoubleXmax, JoinedAtXmaxContinuousAndCrossesOnlyWhenSelfIntersecting) {
  FamilySpec part{"smooth", {{"a", 0.25}, {"bx", 0.6}, {"by", 0.8}, {"m", 1}, {"n", 3}}, {}};
  for (bool self : {false, true}) {
    const auto c = build(joined("double_xmax", part, self));
    ASSERT_TRUE(c);
    expect_traced_without_lifting(*c);
    expect_continuous_at_joins(dynamic_cast<const JoinedLoop&>(*c));
    EXPECT_EQ(trace::proper_crossings(trace::polygon(*c, 2000)) > 0, self);
    EXPECT_EQ(trace::winding_range(*c).first, self ? -1 : 0);
    // The sub-loops touch at the origin, where x is largest on one and smallest on the other.
    EXPECT_NEAR(c->at(0.0).x, 0.0, 1e-12);
    EXPECT_NEAR(c->at(kPi).x, 0.0, 1e-12);
    const double d = c->jet_at(kPi).x.d;
    EXPECT_NEAR(d, 0.0, 1e-7);
  }
}

TEST(DoubleJoin, BadPartNamesItsPath) {
  FamilySpec s = joined("double_saturation", classical(), false);
  s.parts[0].values["bx"] = -1.0;
  const auto c = make_family(s);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().field, "/parts/0/bx");
}

}  // namespace
}  // namespace spmscan
