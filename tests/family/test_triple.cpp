// test_triple.cpp: triple loops — joined (2020:73), split (2020:76–77), squeezed (§II.D.4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "family/double_join.hpp"
#include "family/triple_split.hpp"
#include "test_double_trace.hpp"

namespace spmscan {
namespace {

using trace::build;
constexpr double kPi = std::numbers::pi;

FamilySpec smooth(double a, double bx, double by, int m, int n) {
  return {"smooth", {{"a", a}, {"bx", bx}, {"by", by}, {"m", m}, {"n", n}}, {}};
}
FamilySpec backlash(double a, double bx, double by) {
  return {
      "backlash_gain", {{"a", a}, {"bx", bx}, {"by", by}, {"beta_deg", 80}, {"gamma_deg", 20}}, {}};
}
FamilySpec triple(FamilySpec centre, FamilySpec outer, bool self) {
  return {"triple_saturation",
          {{"self_intersecting", self ? 1.0 : 0.0}},
          {std::move(centre), std::move(outer)}};
}

TEST(TripleSaturation, ContinuousAtJoinsAndTracedWithoutLifting) {
  const std::pair<FamilySpec, FamilySpec> cases[] = {
      {smooth(0.2, 0.6, 0.8, 3, 3), smooth(0.1, 0.3, 0.4, 3, 3)},
      {backlash(0.2, 0.6, 0.8), backlash(0.05, 0.2, 0.15)}};
  for (const auto& [centre, outer] : cases)
    for (bool self : {false, true}) {
      const auto c = build(triple(centre, outer, self));
      ASSERT_TRUE(c);
      EXPECT_EQ(c->sub_loops(), 3);
      const double g1 = trace::max_gap(*c, 4096), g2 = trace::max_gap(*c, 8192);
      EXPECT_GT(g1 / g2, 1.8);
      EXPECT_LT(g1 / g2, 2.2);
      for (double j : dynamic_cast<const JoinedLoop&>(*c).joins()) {
        const auto l = c->at(j - 1e-8), r = c->at(j + 1e-8);
        EXPECT_LT(std::hypot(l.x - r.x, l.y - r.y), 1e-6) << j;
      }
      // The outer loops hang on the centre's saturation points ±b1 and reach ±(b1 + 2·b2).
      const SaturationPoints s = c->saturation();
      const auto b1 = make_family(centre).value()->saturation().upper;
      const auto b2 = make_family(outer).value()->saturation().upper;
      EXPECT_NEAR(s.upper.x, b1.x + 2.0 * b2.x, 1e-9);
      EXPECT_NEAR(s.upper.y, b1.y + 2.0 * b2.y, 1e-9);
      EXPECT_NEAR(s.lower.y, -(b1.y + 2.0 * b2.y), 1e-9);
      EXPECT_NEAR(c->at(kPi / 3.0).x, b1.x, 1e-9);
      EXPECT_NEAR(c->at(4.0 * kPi / 3.0).y, -b1.y, 1e-9);
    }
}

TEST(TripleSaturation, SelfIntersectingCrossesItselfAndTheOtherDoesNot) {
  const FamilySpec centre = smooth(0.2, 0.6, 0.8, 3, 3), outer = smooth(0.1, 0.3, 0.4, 3, 3);
  for (bool self : {false, true}) {
    const auto c = build(triple(centre, outer, self));
    ASSERT_TRUE(c);
    EXPECT_EQ(trace::proper_crossings(trace::polygon(*c, 1500)), self ? 2 : 0);
    EXPECT_EQ(trace::winding_range(*c).first, self ? -1 : 0);
  }
}

TEST(TripleSaturation, TangentAnglesOf74) {
  const auto c = build(triple(smooth(0.2, 0.6, 0.8, 3, 3), smooth(0.1, 0.3, 0.2, 3, 1), false));
  ASSERT_TRUE(c);
  std::map<std::string, double> d;
  for (const auto& v : c->derived())
    d[v.key] = v.value;
  EXPECT_NEAR(d["gamma1_deg"], std::atan(0.8 / (3 * 0.6)) * 180 / kPi, 1e-12);
  EXPECT_NEAR(d["gamma2_deg"], std::atan(0.2 / 0.3) * 180 / kPi, 1e-12);
}

FamilySpec split(double alpha_a, double a = 0.2) {
  return {
      "triple_split", {{"a", a}, {"bx", 0.6}, {"by", 0.8}, {"n", 3}, {"alpha_a_rad", alpha_a}}, {}};
}

TEST(TripleSplit, ZeroAlphaAIsTheClassicalLoop) {
  const auto t = build(split(0.0));
  const auto c = build(smooth(0.2, 0.6, 0.8, 1, 3));
  ASSERT_TRUE(t && c);
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * kPi * i / 360;
    EXPECT_NEAR(t->at(a).x, c->at(a).x, 1e-15);
    EXPECT_NEAR(t->at(a).y, c->at(a).y, 1e-15);
  }
  EXPECT_EQ(t->sub_loops(), 1);
  EXPECT_EQ(trace::proper_crossings(trace::polygon(*t, 1500)), 0);
}

TEST(TripleSplit, Coefficients77KeepSplitAndSaturationPoints) {
  for (double aa : {-0.5, -0.3, 0.2, 0.4}) {
    const auto t = build(split(aa));
    ASSERT_TRUE(t);
    // (2020:76) at α_a is the split point (a, 0); at α_a + π/2 the saturation point (bx, by).
    EXPECT_NEAR(t->at(aa).x, 0.2, 1e-12) << aa;
    EXPECT_NEAR(t->at(aa).y, 0.0, 1e-12) << aa;
    EXPECT_NEAR(t->at(aa + kPi / 2.0).x, 0.6, 1e-12) << aa;
    EXPECT_NEAR(t->at(aa + kPi / 2.0).y, 0.8, 1e-12) << aa;
    EXPECT_NEAR(t->saturation().upper.y, 0.8, 1e-12);
    EXPECT_NEAR(t->saturation().upper.alpha, aa + kPi / 2.0, 1e-12);
  }
}

TEST(TripleSplit, NegativeAlphaAOverlapsIntoThreeLoops) {
  const auto t = build(split(-0.4));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->sub_loops(), 3);
  EXPECT_EQ(trace::proper_crossings(trace::polygon(*t, 1500)), 2);
  EXPECT_EQ(trace::winding_range(*t).first, -1);
  // a = 0 degenerates into the double Propeller: it passes through the origin on both branches.
  const auto p = build(split(-0.4, 0.0));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->at(-0.4).x, 0.0, 1e-12);
  EXPECT_NEAR(p->at(-0.4 + kPi).x, 0.0, 1e-12);
}

TEST(TripleSqueeze, NegativeShiftOverlapsLeafWithMOneCannot) {
  const auto t = build({"triple_squeeze", {{"dalpha2_rad", -0.6}}, {}});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->sub_loops(), 3);
  EXPECT_EQ(trace::proper_crossings(trace::polygon(*t, 1500)), 2);
  EXPECT_EQ(trace::winding_range(*t).first, -1);
  // The crossings lie where the derived heights say.
  std::map<std::string, double> d;
  for (const auto& v : t->derived())
    d[v.key] = v.value;
  EXPECT_LT(d["overlap_y_low"], 0.0);
  EXPECT_GT(d["overlap_y_high"], 0.0);
  EXPECT_NEAR(d["overlap_y_low"], -d["overlap_y_high"], 1e-3);
  const auto leaf =
      make_family({"triple_squeeze", {{"m", 1}, {"n", 1}, {"dalpha2_rad", -0.6}}, {}});
  ASSERT_FALSE(leaf);
  EXPECT_EQ(leaf.error().field, "/dalpha2_rad");
}

}  // namespace
}  // namespace spmscan
