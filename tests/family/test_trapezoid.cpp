// test_trapezoid.cpp: loops on trapezoid pulses (2020:31–36) — corners, saturation, areas, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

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

std::string error_field(const std::string& family, std::map<std::string, double> values) {
  auto c = make_family({family, std::move(values), {}});
  return c.ok() ? "(no error)" : c.error().field;
}

// The shoelace area of the polygon through the corners: exact for piecewise-linear loops.
double shoelace(const std::vector<AlphaPoint>& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const AlphaPoint& q = p[(i + 1) % p.size()];
    s += p[i].x * q.y - q.x * p[i].y;
  }
  return 0.5 * s;
}

// A dense polygon's area: an independent reference for curves with corners anywhere.
double dense_area(const Curve& c, int n = 1 << 18) {
  double s = 0.0;
  CurvePoint<double> p = c.at(0.0);
  for (int i = 1; i <= n; ++i) {
    const CurvePoint<double> q = c.at(T * i / n);
    s += p.x * q.y - q.x * p.y;
    p = q;
  }
  return 0.5 * s;
}

TEST(TrapezoidRegistry, EveryFamilyBuildsWithItsDefaults) {
  for (const char* name : {"segmented", "trapezoid", "trapezoid_gain", "trapezoid_rotation",
                           "backlash_backlash_gain", "hybrid", "hybrid_general"}) {
    const FamilyInfo* info = family_by_name(name);
    ASSERT_NE(info, nullptr) << name;
    auto c = make_family(default_family_spec(*info));
    ASSERT_TRUE(c.ok()) << name << ": " << c.error().message();
    EXPECT_FALSE(c.value()->corners().empty()) << name;
  }
}

TEST(Trapezoid, LeafIsTheBacklashParallelogramWithCornersAtOddEighths) {
  const double a = 0.2, bx = 0.6, by = 0.8;
  auto c = make("trapezoid", {{"a", a}, {"bx", bx}, {"by", by}});
  EXPECT_DOUBLE_EQ(c->branch_start(Branch::kAscending), -3 * T / 8);
  EXPECT_DOUBLE_EQ(c->branch_start(Branch::kDescending), T / 8);
  const std::vector<AlphaPoint> k = c->corners();
  ASSERT_EQ(k.size(), 4u);
  const double want[4][3] = {{-3 * T / 8, -bx, -by},
                             {-T / 8, 2 * a - bx, -by},
                             {T / 8, bx, by},
                             {3 * T / 8, bx - 2 * a, by}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(k[i].alpha, want[i][0], 1e-15) << i;
    EXPECT_NEAR(k[i].x, want[i][1], 1e-15) << i;
    EXPECT_NEAR(k[i].y, want[i][2], 1e-15) << i;
  }
  // The split point at α = 0, the saturation points at T/8 and 5T/8 (2020:31).
  EXPECT_NEAR(c->at(0.0).x, a, 1e-15);
  EXPECT_EQ(c->at(0.0).y, 0.0);
  const SaturationPoints s = c->saturation();
  EXPECT_DOUBLE_EQ(s.upper.alpha, T / 8);
  EXPECT_NEAR(s.upper.x, bx, 1e-15);
  EXPECT_EQ(s.upper.y, by);
  EXPECT_DOUBLE_EQ(s.lower.alpha, 5 * T / 8);
  EXPECT_NEAR(s.lower.x, -bx, 1e-15);
  EXPECT_EQ(s.lower.y, -by);
  EXPECT_TRUE(c->piecewise_linear());
  ASSERT_TRUE(c->area_closed());
  EXPECT_STREQ(c->area_closed()->equation, "2020:88");
  EXPECT_NEAR(c->area_closed()->value, 4 * a * by, 1e-15);
  EXPECT_NEAR(shoelace(k), 4 * a * by, 1e-14);
}

TEST(Trapezoid, ShapeDoesNotDependOnMForDEqualsThreeD) {
  auto c1 = make("trapezoid", {{"m", 1}, {"n", 1}});
  auto c5 = make("trapezoid", {{"m", 5}, {"n", 1}});
  const auto k1 = c1->corners(), k5 = c5->corners();
  ASSERT_EQ(k1.size(), k5.size());
  for (std::size_t i = 0; i < k1.size(); ++i) {
    EXPECT_NEAR(k1[i].x, k5[i].x, 1e-15);
    EXPECT_NEAR(k1[i].y, k5[i].y, 1e-15);
  }
  EXPECT_TRUE(c5->piecewise_linear());
  EXPECT_NEAR(shoelace(k5), area_contour(*c5, 1 << 16), 1e-4);
}

TEST(Trapezoid, LeafCrescentAndClassicalHaveTheSameAreaFig11) {
  const double a = 0.25, by = 0.9;
  for (int n : {1, 2, 3, 5}) {
    auto c = make("trapezoid", {{"a", a}, {"bx", 0.7}, {"by", by}, {"n", n}});
    EXPECT_NEAR(area_contour(*c, 1 << 16), 4 * a * by, 2e-4) << n;
    EXPECT_NEAR(dense_area(*c), 4 * a * by, 1e-8) << n;
    EXPECT_NEAR(c->area_closed()->value, 4 * a * by, 1e-15);
    EXPECT_EQ(c->piecewise_linear(), n == 1);
  }
}

TEST(Trapezoid, DegeneratesIntoTheRectangularLoopAtBxEqualA) {
  const double a = 0.3, by = 0.5;
  auto c = make("trapezoid", {{"a", a}, {"bx", a}, {"by", by}, {"n", 3}});
  const auto k = c->corners();
  ASSERT_EQ(k.size(), 4u);
  const double want[4][2] = {{-a, -by}, {a, -by}, {a, by}, {-a, by}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(k[i].x, want[i][0], 1e-15) << i;
    EXPECT_NEAR(k[i].y, want[i][1], 1e-15) << i;
  }
  EXPECT_NEAR(shoelace(k), 4 * a * by, 1e-15);
}

// The rule chosen for α_b: x = a where y = 0 ascending, x = bx where y first reaches by.
TEST(Trapezoid, ShiftedLoopsKeepTheSplitAndTheSaturationPoint) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> shift(-0.5, 0.5), dt(0.08, 0.45);
  int built = 0;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.2, bx = 0.6, by = 0.8;
    const double d1 = shift(rng), d2 = shift(rng), d3 = shift(rng), d_over_t = dt(rng);
    const int m = i % 3 == 0 ? 3 : 1, n = 1 + i % 3;
    auto made = make_family({"trapezoid",
                             {{"a", a},
                              {"bx", bx},
                              {"by", by},
                              {"m", m},
                              {"n", n},
                              {"dalpha1_rad", d1},
                              {"dalpha2_rad", d2},
                              {"dalpha3_rad", d3},
                              {"d_over_T", d_over_t}},
                             {}});
    if (!made) {
      EXPECT_EQ(made.error().field, "/dalpha1_rad");
      continue;
    }
    ++built;
    const FamilyCurve& c = *made.value();
    EXPECT_NEAR(c.at(-d3).y, 0.0, 1e-12);
    EXPECT_NEAR(c.at(-d3).x, a, 1e-12) << i;
    const SaturationPoints s = c.saturation();
    const double alpha_b = (T - 2 * d_over_t * T) / 4 - d3;
    EXPECT_NEAR(std::remainder(s.upper.alpha - alpha_b, T), 0.0, 1e-9) << i;
    EXPECT_NEAR(s.upper.x, bx, 1e-12) << i;
    EXPECT_NEAR(s.upper.y, by, 1e-15) << i;
    EXPECT_NEAR(c.derived()[2].value, alpha_b, 1e-15);
    if (c.piecewise_linear()) {
      EXPECT_NEAR(shoelace(c.corners()), dense_area(c), 1e-8) << i;
    }
  }
  EXPECT_GT(built, 50);
}

TEST(Trapezoid, CrossFieldErrorsNameTheKey) {
  EXPECT_EQ(error_field("trapezoid", {{"a", 0.5}, {"bx", 0.4}}), "/bx");
  // Δα2 = T/8 makes both conditions of (2020:33) the same equation.
  EXPECT_EQ(error_field("trapezoid", {{"dalpha2_rad", T / 8}}), "/dalpha1_rad");
  EXPECT_EQ(error_field("trapezoid", {{"d_over_T", 0.5}}), "/d_over_T");
  EXPECT_EQ(error_field("trapezoid_rotation", {{"a", 0.6}, {"bx", 0.6}}), "/bx");
  EXPECT_EQ(error_field("trapezoid_rotation", {{"gamma_deg", 70}}), "/gamma_deg");
  EXPECT_EQ(error_field("trapezoid_gain", {{"a", 0.7}}), "/bx");
  EXPECT_EQ(error_field("backlash_backlash_gain", {{"a", 0.7}}), "/bx");
}

TEST(TrapezoidRotation, KeepsSplitSaturationAndSlopesAndMatchesArea87) {
  const double a = 0.2, bx = 0.6, by = 0.8;
  // Below tanγ = by/(bx + a) (45° here) the side through the split point stays a side.
  for (double g : {-40.0, -10.0, 0.0, 15.0, 40.0}) {
    auto c = make("trapezoid_rotation", {{"a", a}, {"bx", bx}, {"by", by}, {"gamma_deg", g}});
    const auto k = c->corners();
    ASSERT_EQ(k.size(), 4u) << g;
    // The corner at T/8 is (bx, by); the side through it crosses y = 0 at x = a.
    const AlphaPoint* up = nullptr;
    for (const AlphaPoint& p : k)
      if (std::abs(std::remainder(p.alpha - T / 8, T)) < 1e-12) up = &p;
    ASSERT_NE(up, nullptr);
    EXPECT_NEAR(up->x, bx, 1e-14);
    EXPECT_NEAR(up->y, by, 1e-14);
    const Intercepts xi = x_intercepts(*c);
    ASSERT_EQ(xi.count, 2);
    EXPECT_NEAR(xi.value[1], a, 1e-9);
    // Top slope γ, side slope β.
    const CurvePoint<Jet> top = c->jet_at(T / 4), side = c->jet_at(0.01);
    EXPECT_NEAR(top.y.d / top.x.d, std::tan(g * kRadPerDeg), 1e-12);
    EXPECT_NEAR(side.y.d / side.x.d, by / (bx - a), 1e-12);
    EXPECT_NEAR(c->area_closed()->value, shoelace(k), 1e-14) << g;
    EXPECT_NEAR(c->derived()[0].value, std::atan(by / (bx - a)) / kRadPerDeg, 1e-12);
  }
}

TEST(TrapezoidRotation, AtZeroGainIsTheLeafOf31) {
  auto r = make("trapezoid_rotation", {});
  auto t = make("trapezoid", {});
  for (int i = 0; i < 100; ++i) {
    const double al = 0.0731 * i;
    EXPECT_NEAR(r->at(al).x, t->at(al).x, 1e-14);
    EXPECT_NEAR(r->at(al).y, t->at(al).y, 1e-14);
  }
}

TEST(TrapezoidGain, TiltsTheTopByGammaAndIsExactlyAPolygon) {
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> shift(-0.4, 0.4);
  for (double g : {-30.0, 0.0, 20.0}) {
    auto c = make("trapezoid_gain", {{"gamma_deg", g}});
    const auto k = c->corners();
    ASSERT_EQ(k.size(), 4u);
    // Corners at odd multiples of T/8; the top from T/8 to 3T/8 has slope tanγ. Attenuation
    // lowers the bottom's right end below −by: the ascending branch then starts at −T/8.
    const double first = g < 0.0 ? -T / 8 : -3 * T / 8;
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR(k[i].alpha, first + static_cast<double>(i) * T / 4, 1e-14);
    const CurvePoint<double> t1 = c->at(T / 8), t3 = c->at(3 * T / 8);
    EXPECT_NEAR((t3.y - t1.y) / (t3.x - t1.x), std::tan(g * kRadPerDeg), 1e-12);
    EXPECT_NEAR(c->at(T / 8).x, 0.6, 1e-15);
    EXPECT_NEAR(c->at(T / 8).y, 0.8, 1e-15);
    EXPECT_EQ(c->area_closed().has_value(), g == 0.0);
    for (int i = 0; i < 5; ++i) {
      auto s = make("trapezoid_gain", {{"gamma_deg", g},
                                       {"dalpha1_rad", shift(rng)},
                                       {"dalpha2_rad", shift(rng)},
                                       {"dalpha3_rad", shift(rng)}});
      if (s) {
        EXPECT_NEAR(shoelace(s->corners()), dense_area(*s), 1e-8);
      }
    }
  }
  auto g0 = make("trapezoid_gain", {});
  EXPECT_NEAR(g0->area_closed()->value, shoelace(g0->corners()), 1e-15);
}

TEST(BacklashBacklashGain, BendsAtTheSplitPointFig16) {
  const double a = 0.2, bx = 0.6, by = 0.8, g = 25.0;
  auto c = make("backlash_backlash_gain", {{"a", a}, {"bx", bx}, {"by", by}, {"gamma_deg", g}});
  const auto k = c->corners();
  ASSERT_EQ(k.size(), 6u);  // the four of (2020:31) and the split points at α = 0, T/2
  EXPECT_NEAR(k[2].alpha, 0.0, 1e-15);
  EXPECT_NEAR(k[2].x, a, 1e-15);
  EXPECT_NEAR(k[2].y, 0.0, 1e-15);
  // Below the split the slope is by − 2a·tanγ steeper-or-flatter than above: two backlashes.
  const CurvePoint<Jet> below = c->jet_at(-0.1), above = c->jet_at(0.1);
  EXPECT_NEAR(below.y.d / below.x.d, (by - 2 * a * std::tan(g * kRadPerDeg)) / (bx - a), 1e-12);
  EXPECT_NEAR(above.y.d / above.x.d, by / (bx - a), 1e-12);
  const CurvePoint<Jet> top = c->jet_at(T / 4);
  EXPECT_NEAR(top.y.d / top.x.d, std::tan(g * kRadPerDeg), 1e-12);
  EXPECT_NEAR(shoelace(k), dense_area(*c), 1e-8);
  // At the split point α = T/2 of the descending branch the Jet's slope is the right-hand one.
  const double h = 1e-7;
  const CurvePoint<Jet> at_half = c->jet_at(T / 2);
  EXPECT_NEAR(at_half.y.d, (c->at(T / 2 + h).y - c->at(T / 2).y) / h, 1e-6);
  auto flat = make("backlash_backlash_gain", {{"gamma_deg", 0.0}});
  EXPECT_EQ(flat->corners().size(), 4u);  // no bend at the split without gain
}

}  // namespace
}  // namespace spmscan
