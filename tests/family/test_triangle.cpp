// test_triangle.cpp: loops on triangle pulses (2020:40–42): correction, β and γ, areas, limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "family/family.hpp"
#include "family/pulse.hpp"
#include "family/triangle.hpp"
#include "family/triangle_corners.hpp"
#include "model/units.hpp"

namespace spmscan {
namespace {

constexpr double kT = 2.0 * std::numbers::pi;

std::shared_ptr<const FamilyCurve> make(const std::string& family,
                                        std::map<std::string, double> values) {
  auto c = make_family({family, std::move(values), {}});
  EXPECT_TRUE(c.ok()) << family << ": " << (c.ok() ? "" : c.error().message());
  return c.ok() ? c.value() : nullptr;
}

double derived(const FamilyCurve& c, const std::string& key) {
  for (const DerivedValue& d : c.derived())
    if (d.key == key) return d.value;
  ADD_FAILURE() << "no derived " << key;
  return std::nan("");
}

// Every corner of p is a corner of q (the same polygon traced with another α).
void expect_same_polygon(const FamilyCurve& p, const FamilyCurve& q) {
  const auto kp = p.corners(), kq = q.corners();
  EXPECT_EQ(kp.size(), kq.size());
  for (const AlphaPoint& u : kp) {
    bool found = false;
    for (const AlphaPoint& v : kq)
      found = found || (std::abs(u.x - v.x) < 1e-12 && std::abs(u.y - v.y) < 1e-12);
    EXPECT_TRUE(found) << "(" << u.x << ", " << u.y << ") of " << p.info().name;
  }
  EXPECT_NEAR(polygon_area(kp), polygon_area(kq), 1e-12);
}

TEST(Triangle, CorrectionKeepsSplitAndSaturationPoints) {
  std::mt19937 rng(40);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int i = 0; i < 50; ++i) {
    const int m = 1 + 2 * (i % 3), n = 1 + i % 4;
    const double d1 = u(rng), d2 = u(rng), d3 = u(rng);
    auto c = make("triangle", {{"a", 0.2},
                               {"bx", 0.6},
                               {"by", 0.8},
                               {"m", m},
                               {"n", n},
                               {"dalpha1_rad", d1},
                               {"dalpha2_rad", d2},
                               {"dalpha3_rad", d3}});
    ASSERT_TRUE(c);
    // y = 0 ascending at α = −Δα3 with x = a; (bx, by) at α = T/4 − Δα3 (2020:23 on tri).
    EXPECT_NEAR(c->at(-d3).x, 0.2, 1e-12);
    EXPECT_NEAR(c->at(-d3).y, 0.0, 1e-15);
    const SaturationPoints s = c->saturation();
    EXPECT_NEAR(s.upper.alpha, kT / 4 - d3, 1e-15);
    EXPECT_NEAR(s.upper.x, 0.6, 1e-12);
    EXPECT_NEAR(s.upper.y, 0.8, 1e-15);
    if (n % 2 == 1) {
      EXPECT_NEAR(s.lower.x, -0.6, 1e-12);  // a Crescent (n even) is not odd in α
    }
    EXPECT_EQ(c->piecewise_linear(), m == 1 && n == 1);
  }
}

TEST(Triangle, ZeroShiftsLeafIsAParallelogram) {
  auto c = make("triangle", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}});
  ASSERT_TRUE(c);
  const auto k = c->corners();
  ASSERT_EQ(k.size(), 4u);  // (−bx, −by), (a, 0), (bx, by), (−a, 0)
  EXPECT_NEAR(k[1].x, 0.2, 1e-15);
  EXPECT_NEAR(k[1].y, 0.0, 1e-15);
  EXPECT_NEAR(k[3].x, -0.2, 1e-15);
  EXPECT_NEAR(polygon_area(k), 2 * 0.2 * 0.8, 1e-15);
  EXPECT_NEAR(c->area_closed()->value, 2 * 0.2 * 0.8, 1e-14);  // (2020:87) with (2020:41)
}

TEST(Triangle, BetaGammaOfEq41AndTheArea) {
  const double a = 0.2, bx = 0.6, by = 0.8;
  double last_gamma = 90.0;
  for (double d1 : {-0.5, 0.0, 0.4, 0.8, 1.2, 1.5}) {
    auto c = make("triangle", {{"a", a}, {"bx", bx}, {"by", by}, {"dalpha1_rad", d1}});
    ASSERT_TRUE(c);
    const double tb = std::tan(derived(*c, "beta_deg") / kDegPerRad);
    const double tg = std::tan(derived(*c, "gamma_deg") / kDegPerRad);
    // The last forms of (2020:41).
    const double s1 = tri_s(d1), c1 = tri_c(d1);
    EXPECT_NEAR(tb, by * c1 / (a * (s1 - 1) + bx * c1), 1e-12) << d1;
    EXPECT_NEAR(tg, by * c1 / (a * (s1 + 1) + bx * c1), 1e-12) << d1;
    // The middle forms: tanβ = by·tanγ/(by − 2â·tanγ).
    const double a_hat = derived(*c, "a_hat");
    EXPECT_NEAR(tb, by * tg / (by - 2 * a_hat * tg), 1e-12) << d1;
    // The slopes measured: γ leaving (−bx, −by), β arriving at (bx, by).
    const auto k = c->corners();
    ASSERT_EQ(k.size(), 4u) << d1;
    EXPECT_NEAR((k[1].y - k[0].y) / (k[1].x - k[0].x), tg, 1e-12) << d1;
    EXPECT_NEAR((k[2].y - k[1].y) / (k[2].x - k[1].x), tb, 1e-12) << d1;
    // (2020:87) needs the split on the side of slope β: Δα1 ≥ 0.
    if (d1 >= 0) {
      EXPECT_NEAR(c->area_closed()->value, polygon_area(k), 1e-13) << d1;
    } else {
      EXPECT_FALSE(c->area_closed()) << d1;
    }
    // Fig. 19a: Δα1 controls the gain γ.
    EXPECT_LT(derived(*c, "gamma_deg"), last_gamma) << d1;
    last_gamma = derived(*c, "gamma_deg");
  }
  // Δα1 → T/4 (1.5 in Fig. 19a): γ → 0, backlash without whiskers (Fig. 20е).
  auto e = make("triangle", {{"a", a}, {"bx", bx}, {"by", by}, {"dalpha1_rad", kT / 4 - 1e-4}});
  ASSERT_TRUE(e);
  EXPECT_LT(derived(*e, "gamma_deg"), 0.01);
}

TEST(Triangle, BxEqualsAIsRelayWithGainWithoutWhiskers) {
  const double a = 0.3, by = 0.8;
  auto c = make("triangle", {{"a", a}, {"bx", a}, {"by", by}});
  auto r = make("relay_gain_no_whiskers",
                {{"a", a}, {"by", by}, {"gamma_deg", std::atan(by / (2 * a)) * kDegPerRad}});
  ASSERT_TRUE(c && r);
  expect_same_polygon(*c, *r);
}

TEST(Triangle, SingularCorrectionNamesTheShift) {
  // tri_c(Δα1) = 0 with Δα2 = Δα3 = 0: the denominator of (2020:23) vanishes.
  auto e = make_family({"triangle", {{"dalpha1_rad", kT / 4}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/dalpha1_rad");
}

TEST(TriangleRotation, Eq42IsBacklashGainWithoutWhiskers) {
  for (double g : {-30.0, -5.0, 0.0, 10.0, 35.0}) {
    auto c = make("triangle_rotation", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", g}});
    const char* name = g > 0
                           ? "backlash_gain_no_whiskers"
                           : (g < 0 ? "backlash_attenuation_no_whiskers" : "backlash_no_whiskers");
    std::map<std::string, double> v{{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}};
    if (g != 0) v["gamma_deg"] = g;
    auto u = make(name, v);
    ASSERT_TRUE(c && u);
    expect_same_polygon(*c, *u);
    EXPECT_NEAR(c->area_closed()->value, polygon_area(c->corners()), 1e-13) << g;
    EXPECT_NEAR(derived(*c, "beta_deg"), std::atan(0.8 / 0.4) * kDegPerRad, 1e-12);
  }
  // a = bx: β = 90°, the relay with gain without whiskers (Fig. 20ж).
  auto c = make("triangle_rotation", {{"a", 0.6}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", 20}});
  auto r = make("relay_gain_no_whiskers", {{"a", 0.6}, {"by", 0.8}, {"gamma_deg", 20}});
  ASSERT_TRUE(c && r);
  expect_same_polygon(*c, *r);
  auto e = make_family({"triangle_rotation", {{"a", 0.7}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/a");
}

}  // namespace
}  // namespace spmscan
