// test_shifted.cpp: shifted, three-level, double and triple shifted loops (2020:58–61).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "family/shifted.hpp"
#include "family/shifted_solved_loop.hpp"
#include "family/sum.hpp"
#include "model/units.hpp"
#include "test_double_trace.hpp"

namespace spmscan {
namespace {

using trace::build;

std::map<std::string, double> derived(const FamilyCurve& c) {
  std::map<std::string, double> d;
  for (const auto& v : c.derived())
    d[v.key] = v.value;
  return d;
}

// The six corners of the ascending branch: (−bx, −by), foot of side 1, d1, e2 − T/2, top of
// side 2 (d2), (bx, by) — read off the built sum, independent of the solver's α formulas.
std::vector<AlphaPoint> ascending(const FamilyCurve& c) {
  std::vector<AlphaPoint> up;
  for (const AlphaPoint& p : c.corners())
    if (p.alpha <= std::numbers::pi / 2 + 1e-12) up.push_back(p);
  return up;
}

TEST(Shifted, SolvedLoopsMeetTheGeometryOf58To60) {
  std::mt19937 rng(20200058);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int built = 0;
  for (int i = 0; i < 24; ++i) {
    const ShiftedGeometry g{0.1 + 0.3 * u(rng),
                            0.15 + 0.2 * u(rng),
                            (72 + 12 * u(rng)) * kRadPerDeg,
                            (-10 + 30 * u(rng)) * kRadPerDeg,
                            1.0,
                            1.0,
                            0.05 + 0.25 * u(rng)};
    const FamilySpec spec{"shifted",
                          {{"w", g.w},
                           {"h", g.h},
                           {"beta_deg", g.beta / kRadPerDeg},
                           {"gamma_deg", g.gamma / kRadPerDeg},
                           {"bx", g.bx},
                           {"by", g.by},
                           {"a_h", g.a_h}},
                          {}};
    const auto c = make_family(spec);
    if (!c) continue;
    ++built;
    auto d = derived(*c.value());
    const ShiftedSolution s{d["a"], d["a1"], d["a2"], d["b1y"], d["beta1_deg"] * kRadPerDeg};
    // (2020:60) itself, through the solver's own residuals.
    const auto r = shifted_residuals(g, s);
    ASSERT_TRUE(r);
    for (double v : *r)
      EXPECT_LT(std::abs(v), 1e-9);
    // The same from the corners of the curve.
    const auto up = ascending(*c.value());
    ASSERT_EQ(up.size(), 6u);
    EXPECT_NEAR(up[3].x - up[2].x, g.w, 1e-9);
    EXPECT_NEAR((up[3].y - up[2].y) / (up[3].x - up[2].x), std::tan(g.gamma), 1e-9);
    EXPECT_NEAR((up[4].y - up[3].y) / (up[4].x - up[3].x), std::tan(g.beta), 1e-9);
    EXPECT_NEAR((up[2].y - up[1].y) / (up[2].x - up[1].x), std::tan(g.beta), 1e-9);
    EXPECT_NEAR(0.5 * (up[2].x + up[3].x), g.a_h, 1e-9);
    EXPECT_NEAR(0.5 * (up[2].y + up[3].y), g.h, 1e-9);
    // (2020:58): the first side crosses y = 0 at x = a (its foot is below, d1 above).
    ASSERT_LT(up[1].y, 0.0);
    ASSERT_GT(up[2].y, 0.0);
    const double t = -up[1].y / (up[2].y - up[1].y);
    EXPECT_NEAR(up[1].x + t * (up[2].x - up[1].x), d["a"], 1e-9);
    // (2020:59): at d1 loop 1 ends its side of slope β1 through its split (a1, 0).
    const auto& sum =
        dynamic_cast<const SumFamily&>(dynamic_cast<const SolvedLoop&>(*c.value()).inner());
    const auto p1 = sum.parts().front()->at(up[2].alpha);
    EXPECT_NEAR(p1.x - p1.y / std::tan(s.beta1), d["a1"], 1e-9);
    // A negative split puts the ascending side left of the descending one at y = 0: the middle
    // runs clockwise and the loop crosses itself (the triple loop of §II.D.5).
    EXPECT_EQ(trace::winding_range(*c.value(), 512, 40).first, d["a"] < 0.0 ? -1 : 0) << d["a"];
    const double g1 = trace::max_gap(*c.value(), 4096), g2 = trace::max_gap(*c.value(), 8192);
    EXPECT_NEAR(g1 / g2, 2.0, 0.2);
  }
  EXPECT_GE(built, 18);
}

TEST(Shifted, ImpossibleGeometryNamesTheWidth) {
  const auto c = make_family({"shifted", {{"w", 3.0}}, {}});
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().field, "/w");
}

FamilySpec three_level(double h, double gamma) {
  return {"three_level", {{"a", -0.1}, {"h", h}, {"gamma_deg", gamma}}, {}};
}

TEST(ThreeLevel, Eq61SharesTheSidesAndLeavesAFlatMiddleLevel) {
  for (double gamma : {0.0, 10.0})
    for (double h : {-0.1, 0.0, 0.1}) {
      const auto c = build(three_level(h, gamma));
      ASSERT_TRUE(c);
      auto d = derived(*c);
      const double tb = std::tan(80 * kRadPerDeg), tg = std::tan(gamma * kRadPerDeg);
      EXPECT_NEAR(d["w"], 2 * -0.1 * tb / (tg - tb), 1e-12);
      EXPECT_NEAR(d["a"], -0.1, 1e-12);  // (2020:58) gives back the split
      const auto up = ascending(*c);
      ASSERT_EQ(up.size(), 6u);
      // The shifted segment: width w, slope γ (flat for γ = 0), at height h.
      EXPECT_NEAR(up[3].x - up[2].x, d["w"], 1e-9);
      EXPECT_NEAR(up[3].y - up[2].y, d["w"] * tg, 1e-9);
      // Side 1 of the ascending branch and side 2 of the descending one (its mirror image)
      // lie on one line: no hysteresis outside the middle level.
      for (const AlphaPoint& p : {up[1], up[2]}) {
        const CurvePoint<double> q{-up[4].x, -up[4].y}, r{-up[3].x, -up[3].y};
        EXPECT_NEAR((p.y - q.y) * (r.x - q.x) - (p.x - q.x) * (r.y - q.y), 0.0, 1e-9);
      }
      const auto [lo, hi] = trace::winding_range(*c);
      EXPECT_EQ(lo, h > 0 ? -1 : 0);
      EXPECT_EQ(hi, h < 0 ? 1 : 0);  // h = 0: a single flat middle level, no area
    }
}

TEST(DoubleShifted, WithoutBridgeTheBranchesMeetAtTheOrigin) {
  const auto c = build({"double_shifted", {{"bridge", 0}}, {}});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sub_loops(), 2);
  const auto up = ascending(*c);
  ASSERT_EQ(up.size(), 6u);
  EXPECT_NEAR(up[2].x, 0.0, 1e-9);  // the shifted segment starts at the origin
  EXPECT_NEAR(up[2].y, 0.0, 1e-9);
  EXPECT_NEAR(c->at(std::numbers::pi + up[2].alpha).x, 0.0, 1e-9);
  EXPECT_EQ(trace::winding_range(*c).first, 0);
  // With a bridge the split a = 0: both branches pass the origin on a common side.
  const auto b = build({"double_shifted", {{"bridge", 1}, {"h", 0.2}}, {}});
  ASSERT_TRUE(b);
  EXPECT_NEAR(derived(*b)["a"], 0.0, 1e-12);
  EXPECT_GT(ascending(*b)[2].y, 0.0);
  EXPECT_EQ(trace::winding_range(*b).first, 0);
  const auto bad = make_family({"double_shifted", {{"bridge", 1}, {"h", 0.01}}, {}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "/h");
}

TEST(TripleShifted, BeyondEq61ItCrossesItselfAndTheShiftedLoopDoesNot) {
  const auto t = build({"triple_shifted", {}, {}});
  ASSERT_TRUE(t);
  EXPECT_EQ(t->sub_loops(), 3);
  EXPECT_EQ(trace::winding_range(*t).first, -1);
  const double g1 = trace::max_gap(*t, 4096), g2 = trace::max_gap(*t, 8192);
  EXPECT_NEAR(g1 / g2, 2.0, 0.2);
  const auto s = build({"shifted", {}, {}});
  ASSERT_TRUE(s);
  EXPECT_EQ(trace::winding_range(*s).first, 0);
  const auto bad = make_family({"triple_shifted", {{"w", 0.2}}, {}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "/w");
}

}  // namespace
}  // namespace spmscan
