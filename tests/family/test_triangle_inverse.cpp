// test_triangle_inverse.cpp: the inverse Leaf on triangle pulses (2020:43–45).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "family/family.hpp"
#include "family/pulse.hpp"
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

std::shared_ptr<const FamilyCurve> inverse(double a, double bx, double by, double d1 = 0,
                                           double d2 = 0, double d3 = 0) {
  return make("triangle_inverse", {{"a", a},
                                   {"bx", bx},
                                   {"by", by},
                                   {"dalpha1_rad", d1},
                                   {"dalpha2_rad", d2},
                                   {"dalpha3_rad", d3}});
}

TEST(TriangleInverse, BxTwiceAIsBacklashWithoutWhiskers) {
  auto c = inverse(0.3, 0.6, 0.8);
  auto b = make("backlash_no_whiskers", {{"a", 0.3}, {"bx", 0.6}, {"by", 0.8}});
  ASSERT_TRUE(c && b);
  for (int i = 0; i < 500; ++i) {
    const double al = kT * (i + 0.5) / 500;
    EXPECT_NEAR(c->at(al).x, b->at(al).x, 1e-15);
    EXPECT_NEAR(c->at(al).y, b->at(al).y, 1e-15) << al;  // (43) at bx = 2a is (50) pointwise
  }
  EXPECT_NEAR(derived(*c, "gamma_deg"), 0.0, 1e-12);
  EXPECT_STREQ(c->area_closed()->equation, "2020:88");
}

TEST(TriangleInverse, GainAboveAndAttenuationBelowBxTwiceA) {
  for (double bx : {0.3, 0.5, 0.7, 1.2}) {
    auto c = inverse(0.25, bx, 0.8);
    ASSERT_TRUE(c);
    const double g = derived(*c, "gamma_deg"), b = derived(*c, "beta_deg");
    EXPECT_EQ(g > 0, bx > 0.5) << bx;
    // The same polygon as the Fig. 20 loop without whiskers of that γ.
    auto u = make("backlash_gain",
                  {{"a", 0.25}, {"bx", bx}, {"by", 0.8}, {"beta_deg", b}, {"gamma_deg", g}});
    ASSERT_TRUE(u);
    const auto kc = c->corners(), ku = u->corners();
    ASSERT_EQ(kc.size(), 4u);
    ASSERT_EQ(ku.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(kc[i].x, ku[i].x, 1e-12) << bx;
      EXPECT_NEAR(kc[i].y, ku[i].y, 1e-12) << bx;
    }
    EXPECT_NEAR(c->area_closed()->value, polygon_area(kc), 1e-13) << bx;
  }
}

TEST(TriangleInverse, Eq44KeepsSplitAndSaturationAndEq45GivesTheSlopes) {
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int i = 0; i < 30; ++i) {
    const double d1 = u(rng), d2 = i % 2 ? u(rng) : 0.0, d3 = i % 3 ? u(rng) : 0.0;
    auto c = inverse(0.2, 0.6, 0.8, d1, d2, d3);
    ASSERT_TRUE(c);
    const CurvePoint<double> top = c->at(kT / 4 - d3);  // x = bx where tri_s(α + Δα3) = 1
    EXPECT_NEAR(top.x, 0.6, 1e-15);
    EXPECT_NEAR(top.y, 0.8, 1e-12) << d1 << " " << d2 << " " << d3;
    // y = 0 on the ascending branch at x = a: α_a − Δα3.
    const double alpha_a = 0.2 * kT / (4 * 0.6);
    EXPECT_NEAR(c->at(alpha_a - d3).x, 0.2, 1e-15);
    EXPECT_NEAR(c->at(alpha_a - d3).y, 0.0, 1e-12) << d1 << " " << d2 << " " << d3;
    if (d2 == 0 && d3 == 0) {
      // (2020:45), last forms, against the first forms held in derived().
      const double aa = derived(*c, "alpha_a_rad");
      const double den = 0.6 * (tri_c(aa + d1) + tri_s(aa) * tri_s(d1));
      EXPECT_NEAR(std::tan(derived(*c, "beta_deg") / kDegPerRad),
                  0.8 * (tri_c(aa + d1) + tri_s(aa)) / den, 1e-12);
      EXPECT_NEAR(std::tan(derived(*c, "gamma_deg") / kDegPerRad),
                  0.8 * (tri_c(aa + d1) - tri_s(aa)) / den, 1e-12);
    }
    const SaturationPoints s = c->saturation();
    EXPECT_NEAR(s.upper.alpha, kT / 4 - d3, 1e-15);
    EXPECT_NEAR(c->at(s.upper.alpha).y, s.upper.y, 1e-12);
    EXPECT_NEAR(c->at(s.lower.alpha).y, -0.8, 1e-12);
    EXPECT_NEAR(c->at(c->branch_start(Branch::kAscending)).x, -0.6, 1e-15);
  }
}

TEST(TriangleInverse, TextAfterEq45GainsAreConsistent) {
  // The text gives γ = 41°, 25°, 0° at Δα1 = −1.0, −0.73, −0.5 for one a, bx, by (bx < 2a).
  // γ = 0 at Δα1 = −0.5 fixes a/bx: tri_c(α_a − 0.5) = tri_s(α_a), α_a = (T + 2)/8 — and
  // 41° at −1.0 fixes by/bx; then −0.73 must give about 25° (read off a figure: ±1.5°).
  const double bx = 1.0, a = bx * (kT + 2) / (2 * kT);
  auto c0 = inverse(a, bx, 1.0, -0.5);
  ASSERT_TRUE(c0);
  EXPECT_NEAR(derived(*c0, "gamma_deg"), 0.0, 1e-9);
  auto unit = inverse(a, bx, 1.0, -1.0);
  ASSERT_TRUE(unit);
  const double by = std::tan(41 / kDegPerRad) / std::tan(derived(*unit, "gamma_deg") / kDegPerRad);
  auto c1 = inverse(a, bx, by, -1.0), c2 = inverse(a, bx, by, -0.73);
  ASSERT_TRUE(c1 && c2);
  EXPECT_NEAR(derived(*c1, "gamma_deg"), 41.0, 1e-9);
  EXPECT_NEAR(derived(*c2, "gamma_deg"), 25.0, 1.5);
  EXPECT_LT(bx, 2 * a);
}

TEST(TriangleInverse, ErrorsNameTheKey) {
  auto e = make_family({"triangle_inverse", {{"a", 0.6}, {"bx", 0.6}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/a");
}

}  // namespace
}  // namespace spmscan
