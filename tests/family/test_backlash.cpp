// test_backlash.cpp: the universal backlash-with-gain loop (2020:47–49): shape, corners, area.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "family/backlash.hpp"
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
  EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message());
  return c.ok() ? c.value() : nullptr;
}

// A random loop of (47) with whiskers: β between the no-whisker slope and 90°.
std::map<std::string, double> random_loop(std::mt19937& rng, bool relay = false) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double bx = 0.3 + u(rng), a = bx * (0.05 + 0.6 * u(rng)), by = 0.2 + u(rng);
  const double beta_min = std::atan(by / (bx - a)) / kRadPerDeg;
  const double beta = relay ? 90.0 : beta_min + (90.0 - beta_min) * (0.02 + 0.9 * u(rng));
  const double gmax = std::atan(by / bx) / kRadPerDeg;
  const double gamma = -80.0 + (gmax + 80.0) * 0.95 * u(rng);
  return {{"a", a}, {"bx", bx}, {"by", by}, {"beta_deg", beta}, {"gamma_deg", gamma}};
}

// Between consecutive corners of different α the loop is the straight segment joining them.
void expect_polygon_is_loop(const FamilyCurve& c) {
  const std::vector<AlphaPoint> k = c.corners();
  ASSERT_GE(k.size(), 3u);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const AlphaPoint& p = k[i];
    AlphaPoint q = k[(i + 1) % k.size()];
    if (i + 1 == k.size()) q.alpha += kT;
    if (q.alpha - p.alpha < 1e-12) continue;  // a jump: both limits share α
    for (double f : {0.13, 0.5, 0.91}) {
      const double al = p.alpha + f * (q.alpha - p.alpha);
      const CurvePoint<double> v = c.at(al);
      EXPECT_NEAR(v.x, p.x + f * (q.x - p.x), 1e-12) << c.info().name << " α = " << al;
      EXPECT_NEAR(v.y, p.y + f * (q.y - p.y), 1e-12) << c.info().name << " α = " << al;
    }
  }
}

TEST(BacklashGain, PolygonThroughCornersIsTheLoop) {
  std::mt19937 rng(47);
  for (int i = 0; i < 40; ++i) {
    auto c = make("backlash_gain", random_loop(rng, i % 5 == 0));
    ASSERT_TRUE(c);
    EXPECT_TRUE(c->piecewise_linear());
    expect_polygon_is_loop(*c);
  }
}

TEST(BacklashGain, AreaClosedFormEqualsShoelace) {
  std::mt19937 rng(87);
  for (int i = 0; i < 60; ++i) {
    auto c = make("backlash_gain", random_loop(rng, i % 6 == 0));
    ASSERT_TRUE(c);
    const auto s = c->area_closed();
    ASSERT_TRUE(s);
    EXPECT_STREQ(s->equation, "2020:87");
    EXPECT_NEAR(s->value, polygon_area(c->corners()), 1e-12 * (1.0 + s->value));
  }
  auto flat = make("backlash_gain", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", 0.0}});
  ASSERT_TRUE(flat);
  EXPECT_STREQ(flat->area_closed()->equation, "2020:88");
  EXPECT_NEAR(flat->area_closed()->value, 4 * 0.2 * 0.8, 1e-15);
  EXPECT_NEAR(polygon_area(flat->corners()), 4 * 0.2 * 0.8, 1e-14);
}

TEST(BacklashGain, SplitSlopesAndSaturationAsPrinted) {
  const double a = 0.2, bx = 0.6, by = 0.8, beta = 75.0, gamma = 20.0;
  auto c = make("backlash_gain",
                {{"a", a}, {"bx", bx}, {"by", by}, {"beta_deg", beta}, {"gamma_deg", gamma}});
  ASSERT_TRUE(c);
  const double tb = std::tan(beta * kRadPerDeg), tg = std::tan(gamma * kRadPerDeg);
  // The split point: y = 0 at x = a on the ascending branch, at α = aT/(4bx)·… of (47).
  const double alpha_a = a * kT / (4 * bx);
  EXPECT_NEAR(c->at(alpha_a).x, a, 1e-15);
  EXPECT_NEAR(c->at(alpha_a).y, 0.0, 1e-15);
  EXPECT_NEAR(c->at(alpha_a + kT / 2).x, -a, 1e-15);
  EXPECT_NEAR(c->at(alpha_a + kT / 2).y, 0.0, 1e-15);
  // The rise has slope β, the whiskers γ (dy/dx from the jets).
  auto slope = [&](double al) {
    const CurvePoint<Jet> j = c->jet_at(al);
    return j.y.d / j.x.d;
  };
  EXPECT_NEAR(slope(alpha_a), tb, 1e-12);
  EXPECT_NEAR(slope(-kT / 4 + 0.01), tg, 1e-12);
  EXPECT_NEAR(slope(kT / 4 - 0.01), tg, 1e-12);
  EXPECT_NEAR(slope(kT / 4 + 0.01), tg, 1e-12);
  // The corners: the rise spans shift ± (T − 2d)/4 with d of (2020:48).
  const double d = kT * (bx * tb - by) / (2 * bx * (tb - tg));
  const double shift = alpha_a * tb / (tb - tg);
  const std::vector<AlphaPoint> k = c->corners();
  ASSERT_EQ(k.size(), 6u);  // L, rise start, rise end, U, and the images of the rise ends
  EXPECT_NEAR(k[0].alpha, -kT / 4, 1e-15);
  EXPECT_NEAR(k[1].alpha, shift - (kT - 2 * d) / 4, 1e-15);
  EXPECT_NEAR(k[2].alpha, shift + (kT - 2 * d) / 4, 1e-15);
  EXPECT_NEAR(k[3].alpha, kT / 4, 1e-15);
  const SaturationPoints sat = c->saturation();
  EXPECT_DOUBLE_EQ(sat.upper.x, bx);
  EXPECT_DOUBLE_EQ(sat.upper.y, by);
  EXPECT_NEAR(c->at(sat.upper.alpha).y, by, 1e-15);
  EXPECT_NEAR(c->at(sat.lower.alpha).y, -by, 1e-15);
  EXPECT_DOUBLE_EQ(c->branch_start(Branch::kAscending), -kT / 4);
  bool has_d = false;
  for (const DerivedValue& v : c->derived())
    if (v.key == "d") {
      has_d = true;
      EXPECT_NEAR(v.value, d, 1e-15);
    }
  EXPECT_TRUE(has_d);
}

TEST(BacklashGain, TrapezoidAsTwoTrianglesEq49) {
  // (2020:49): trp_s(u) = [tri_s(u + d/2) + tri_s(u − d/2)] / [tri_c(φ + d/2) + tri_c(φ − d/2)]
  // with φ the trp_s shift of (47); the denominator is 2·tri_c(d/2) because 0 ≤ φ ≤ d/2 exactly
  // when the loop has whiskers, so (49) holds for every u.
  std::mt19937 rng(49);
  for (int i = 0; i < 20; ++i) {
    auto c = make("backlash_gain", random_loop(rng));
    ASSERT_TRUE(c);
    const BacklashShape& s = static_cast<const BacklashFamily&>(*c).shape();
    const double d = s.d(), phi = s.shift();
    const double norm = tri_c(phi + d / 2) + tri_c(phi - d / 2);
    for (int j = 0; j < 64; ++j) {
      const double u = -kT / 2 + kT * j / 64.0 + 0.01;
      EXPECT_NEAR(trp_s(u, d), (tri_s(u + d / 2) + tri_s(u - d / 2)) / norm, 1e-13) << u;
    }
  }
}

TEST(BacklashGain, JetsMatchDifferences) {
  std::mt19937 rng(3);
  auto c = make("backlash_gain", random_loop(rng));
  ASSERT_TRUE(c);
  for (double al : {-1.3, -0.4, 0.2, 1.0, 2.9, 4.0}) {
    const double h = 1e-7;
    const CurvePoint<Jet> j = c->jet_at(al);
    EXPECT_NEAR(j.x.d, (c->at(al + h).x - c->at(al - h).x) / (2 * h), 1e-6);
    EXPECT_NEAR(j.y.d, (c->at(al + h).y - c->at(al - h).y) / (2 * h), 1e-6);
    EXPECT_DOUBLE_EQ(j.y.v, c->at(al).y);
  }
}

TEST(BacklashGain, RelayJumpReportsBothLimits) {
  auto c = make("backlash_gain",
                {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 90}, {"gamma_deg", 20}});
  ASSERT_TRUE(c);
  const double g = std::tan(20 * kRadPerDeg), cc = 0.8 - 0.6 * g, alpha_a = 0.2 * kT / (4 * 0.6);
  const std::vector<AlphaPoint> k = c->corners();
  ASSERT_EQ(k.size(), 6u);  // L, rise start, rise end, U, and the images of the rise ends
  EXPECT_DOUBLE_EQ(k[1].alpha, alpha_a);
  EXPECT_DOUBLE_EQ(k[2].alpha, alpha_a);
  EXPECT_NEAR(k[1].y, 0.2 * g - cc, 1e-15);
  EXPECT_NEAR(k[2].y, 0.2 * g + cc, 1e-15);
  EXPECT_NEAR(c->at(alpha_a - 1e-9).y, k[1].y, 1e-8);
  EXPECT_NEAR(c->at(alpha_a + 1e-9).y, k[2].y, 1e-8);
  EXPECT_NEAR(c->area_closed()->value, 4 * 0.2 * cc, 1e-15);
  EXPECT_NEAR(polygon_area(k), 4 * 0.2 * cc, 1e-14);
}

TEST(BacklashGain, CrossFieldErrorsNameTheKey) {
  auto e =
      make_family({"backlash_gain", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 60}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/beta_deg");  // whiskers need tanβ ≥ by/(bx − a) = 2
  EXPECT_NE(e.error().allowed.find("63.43"), std::string::npos) << e.error().allowed;
  e = make_family({"backlash_gain", {{"gamma_deg", 60}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/gamma_deg");  // tanγ < by/bx
  e = make_family({"backlash_gain", {{"a", 0.7}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/a");
  e = make_family({"backlash_gain", {{"beta_deg", 0}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/beta_deg");
}

}  // namespace
}  // namespace spmscan
