// test_hybrid.cpp: hybrid loops on trapezoid pulses (2020:37–38) — tilt, areas (88, 89), limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "family/extremes.hpp"
#include "family/family.hpp"
#include "family/pulse.hpp"
#include "model/properties.hpp"
#include "model/units.hpp"

namespace spmscan {
namespace {

constexpr double T = kPulsePeriod;

std::shared_ptr<const FamilyCurve> make(const std::string& family,
                                        std::map<std::string, double> values) {
  auto c = make_family({family, std::move(values), {}});
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message());
  return c.ok() ? c.value() : nullptr;
}

// ∮ x dy by Simpson's rule on each piece between corners: the pieces are polynomials in α.
double piecewise_area(const FamilyCurve& c) {
  const auto k = c.corners();
  double s = 0.0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double lo = k[i].alpha;
    const double hi = i + 1 < k.size() ? k[i + 1].alpha : k[0].alpha + T;
    constexpr int n = 2000;  // even
    const double h = (hi - lo) / n;
    for (int j = 0; j <= n; ++j) {
      // Inside the piece, so the one-sided slope at a corner does not matter.
      const double al = j == 0 ? lo + 1e-13 : (j == n ? hi - 1e-13 : lo + h * j);
      const CurvePoint<Jet> p = c.jet_at(al);
      const double w = j == 0 || j == n ? 1.0 : (j % 2 ? 4.0 : 2.0);
      s += w * p.x.v * p.y.d * h / 3.0;
    }
  }
  return s;
}

TEST(Hybrid, AreaIsFourABySameForEveryThetaFig17) {
  const double a = 0.2, bx = 0.6, by = 0.8;
  for (int n : {1, 2, 3, 5}) {
    for (double th : {-30.0, 0.0, 10.0, 25.0, 40.0}) {
      auto c = make("hybrid", {{"a", a}, {"bx", bx}, {"by", by}, {"n", n}, {"theta_deg", th}});
      EXPECT_NEAR(c->area_closed()->value, 4 * a * by, 1e-15);
      EXPECT_NEAR(piecewise_area(*c), 4 * a * by, 1e-12) << n << " " << th;
      EXPECT_NEAR(area_contour(*c, 1 << 18), 4 * a * by, 1e-4) << n << " " << th;
    }
  }
}

TEST(Hybrid, SlopeAtTheSplitPointIsBetaNinetyMinusTheta) {
  const double a = 0.2, by = 0.8, th = 20.0;
  auto c = make("hybrid", {{"a", a}, {"by", by}, {"n", 3}, {"theta_deg", th}});
  const CurvePoint<Jet> p = c->jet_at(0.0);
  EXPECT_NEAR(p.x.v, a, 1e-15);
  EXPECT_EQ(p.y.v, 0.0);
  EXPECT_NEAR(std::atan2(p.y.d, p.x.d) / kRadPerDeg, 90.0 - th, 1e-10);
  EXPECT_NEAR(c->derived()[0].value, 70.0, 1e-12);
  const SaturationPoints s = c->saturation();
  EXPECT_DOUBLE_EQ(s.upper.alpha, T / 8);
  EXPECT_NEAR(s.upper.x, 0.6, 1e-15);
  EXPECT_EQ(s.upper.y, by);
  EXPECT_FALSE(c->piecewise_linear());
}

TEST(HybridGeneral, ReducesTo37AtZeroGainAndCurvature) {
  for (int n : {1, 3, 5}) {
    auto g = make("hybrid_general", {{"n", n}, {"k", 4}, {"theta_deg", 25}});
    auto h = make("hybrid", {{"n", n}, {"theta_deg", 25}});
    for (int i = 0; i < 200; ++i) {
      const double al = -4.0 + 0.0517 * i;
      const CurvePoint<Jet> p = g->jet_at(al), q = h->jet_at(al);
      EXPECT_NEAR(p.x.v, q.x.v, 1e-15);
      EXPECT_NEAR(p.y.v, q.y.v, 1e-15);
      EXPECT_NEAR(p.x.d, q.x.d, 1e-14);
      EXPECT_NEAR(p.y.dd, q.y.dd, 1e-14);
    }
  }
}

TEST(HybridGeneral, CorrectedArea89MatchesTheContourIntegral) {
  struct P {
    double a, bx, by;
    int n, k;
    double th, g, ka;
  };
  for (const P& p : {P{0.2, 0.6, 0.8, 3, 2, 17, 11, 6}, P{0.2, 0.6, 0.8, 5, 4, 17, -11, 23},
                     P{0.3, 1.0, 1.0, 3, 2, 29, 17, 0}, P{0.3, 1.0, 1.0, 3, 2, 0, 0, 29},
                     P{0.1, 0.5, 0.4, 7, 6, -20, 30, -10}}) {
    auto c = make("hybrid_general", {{"a", p.a},
                                     {"bx", p.bx},
                                     {"by", p.by},
                                     {"n", p.n},
                                     {"k", p.k},
                                     {"theta_deg", p.th},
                                     {"gamma_deg", p.g},
                                     {"kappa_deg", p.ka}});
    const double s = c->area_closed()->value;
    EXPECT_NEAR(piecewise_area(*c), s, 1e-10) << p.n << " " << p.th << " " << p.g;
    EXPECT_NEAR(area_contour(*c, 1 << 18), s, 1e-4);
    if (p.g == 0.0) {
      EXPECT_NEAR(s, 4 * p.a * p.by, 1e-15);  // (2020:88)
    }
    // The split point and the saturation point stay where they were.
    EXPECT_NEAR(c->at(0.0).x, p.a, 1e-15);
    EXPECT_NEAR(c->at(0.0).y, 0.0, 1e-15);
    EXPECT_NEAR(c->at(T / 8).x, p.bx, 1e-15);
    EXPECT_NEAR(c->at(T / 8).y, p.by, 1e-15);
  }
}

TEST(HybridGeneral, AttenuationMovesTheSaturationToTheEndOfTheTop) {
  // γ < 0: the top rises leftwards from (bx, by) to (bx − 2a, by + 2a·|tanγ|) at α = 3T/8.
  const double a = 0.2, g = -20.0;
  auto c = make("hybrid_general", {{"a", a}, {"gamma_deg", g}, {"theta_deg", 10}});
  const SaturationPoints s = c->saturation(), found = saturation_by_search(*c);
  EXPECT_DOUBLE_EQ(s.upper.alpha, 3 * T / 8);
  EXPECT_NEAR(s.upper.y, 0.8 - 2 * a * std::tan(g * kRadPerDeg), 1e-15);
  EXPECT_NEAR(found.upper.y, s.upper.y, 1e-12);
  EXPECT_NEAR(found.lower.y, s.lower.y, 1e-12);
}

TEST(HybridGeneral, SmoothInteriorExtremesAreFoundExactly) {
  // A strong curvature κ bends the ascending branch above by before the corner: dȳ/ds at s = 1
  // is by + K(1 − n) < 0 for K = (bx − a)·tanκ > by/(n − 1).
  auto c = make("hybrid_general", {{"kappa_deg", 70}, {"n", 3}});
  const SaturationPoints s = c->saturation(), found = saturation_by_search(*c);
  EXPECT_GT(s.upper.y, 0.8);
  EXPECT_NEAR(c->jet_at(s.upper.alpha).y.d, 0.0, 1e-9);
  EXPECT_NEAR(found.upper.y, s.upper.y, 1e-12);
  EXPECT_NEAR(found.lower.y, s.lower.y, 1e-12);
}

TEST(HybridGeneral, OddKIsAnErrorNamingK) {
  auto c = make_family({"hybrid_general", {{"k", 3}}, {}});
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().field, "/k");
  auto n = make_family({"hybrid_general", {{"n", 2}}, {}});
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.error().field, "/n");
}

}  // namespace
}  // namespace spmscan
