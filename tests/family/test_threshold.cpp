// test_threshold.cpp: the threshold-element loop (2020:54–56): (47) reproduced, Fig. 23 kinks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "family/family.hpp"
#include "family/threshold.hpp"
#include "family/triangle_corners.hpp"
#include "model/units.hpp"

namespace spmscan {
namespace {

constexpr double kT = 2.0 * std::numbers::pi;

std::map<std::string, double> loop(double a, double beta, double gamma) {
  return {{"a", a}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", beta}, {"gamma_deg", gamma}};
}

std::shared_ptr<const FamilyCurve> make(const std::string& family,
                                        std::map<std::string, double> values) {
  auto c = make_family({family, std::move(values), {}});
  EXPECT_TRUE(c.ok()) << family << ": " << (c.ok() ? "" : c.error().message());
  return c.ok() ? c.value() : nullptr;
}

double max_diff(const FamilyCurve& p, const FamilyCurve& q) {
  double m = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double al = kT * (i + 0.37) / 3000.0;  // off the relays' jumps
    m = std::max({m, std::abs(p.at(al).x - q.at(al).x), std::abs(p.at(al).y - q.at(al).y)});
  }
  return m;
}

// Between consecutive corners of different α the loop is the segment joining them.
void expect_polygon_is_loop(const FamilyCurve& c) {
  const std::vector<AlphaPoint> k = c.corners();
  for (std::size_t i = 0; i < k.size(); ++i) {
    const AlphaPoint& p = k[i];
    AlphaPoint q = k[(i + 1) % k.size()];
    if (i + 1 == k.size()) q.alpha += kT;
    if (q.alpha - p.alpha < 1e-12) continue;
    for (double f : {0.21, 0.5, 0.83}) {
      const CurvePoint<double> v = c.at(p.alpha + f * (q.alpha - p.alpha));
      EXPECT_NEAR(v.x, p.x + f * (q.x - p.x), 1e-12);
      EXPECT_NEAR(v.y, p.y + f * (q.y - p.y), 1e-12);
    }
  }
}

TEST(Threshold, ReproducesEq47WhileTheStepLiesInPositiveX) {
  std::mt19937 rng(54);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.05 + 0.4 * u(rng), beta_min = std::atan(0.8 / (0.6 - a)) / kRadPerDeg;
    const double beta = i % 7 == 0 ? 90.0 : beta_min + (90 - beta_min) * 0.95 * u(rng);
    const double gamma = -60 + (std::atan(0.8 / 0.6) / kRadPerDeg + 60) * 0.95 * u(rng);
    auto t = make("threshold", loop(a, beta, gamma));
    auto g = make("backlash_gain", loop(a, beta, gamma));
    ASSERT_TRUE(t && g);
    expect_polygon_is_loop(*t);
    const auto& th = static_cast<const ThresholdFamily&>(*t);
    const double tb = std::tan(beta * kRadPerDeg), tg = std::tan(gamma * kRadPerDeg);
    EXPECT_EQ(th.reproduces_47(), beta == 90.0 || a * tb >= 0.8 - 0.6 * tg);
    if (!th.reproduces_47()) continue;
    ++checked;
    EXPECT_LT(max_diff(*t, *g), 1e-12) << a << " " << beta << " " << gamma;
    EXPECT_EQ(t->corners().size(), g->corners().size());
    EXPECT_NEAR(t->area_closed()->value, polygon_area(t->corners()), 1e-12);
    if (beta < 90.0) {
      for (const DerivedValue& d : t->derived()) {
        if (d.key == "t_f") {
          EXPECT_NEAR(d.value, 2 * (0.6 * tg - 0.8) / ((a - 0.6) * tb + 0.6 * tg), 1e-12);  // (56)
        }
      }
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Threshold, Fig23ExtraKinksAtSmallSplitAndSlope) {
  // a·tanβ < by − bx·tanγ: the step straddles x = 0, where tri_c turns — backlash-backlash.
  const double a = 0.05, beta = 65, gamma = 20;
  auto t = make("threshold", loop(a, beta, gamma));
  auto g = make("backlash_gain", loop(a, beta, gamma));
  ASSERT_TRUE(t && g);
  EXPECT_FALSE(static_cast<const ThresholdFamily&>(*t).reproduces_47());
  EXPECT_GT(max_diff(*t, *g), 1e-3);
  const auto kt = t->corners();
  EXPECT_EQ(kt.size(), g->corners().size() + 2);  // a kink at x = 0 on each branch
  bool at_zero = false;
  for (const AlphaPoint& p : kt)
    at_zero = at_zero || (p.alpha == 0.0 && p.x == 0.0);
  EXPECT_TRUE(at_zero);
  expect_polygon_is_loop(*t);
  EXPECT_FALSE(t->area_closed());
  // Still a loop through the split points and the saturation points.
  EXPECT_NEAR(t->at(a * kT / (4 * 0.6)).y, 0.0, 1e-15);
  EXPECT_NEAR(t->at(kT / 4).y, 0.8, 1e-15);
}

TEST(Threshold, HeavisideAtNinetyDegreesIsTheRelayWithGain) {
  auto t = make("threshold", loop(0.2, 90, 20));
  auto r = make("relay_gain", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", 20}});
  ASSERT_TRUE(t && r);
  EXPECT_LT(max_diff(*t, *r), 1e-15);
  const auto kt = t->corners(), kr = r->corners();
  ASSERT_EQ(kt.size(), kr.size());
  for (std::size_t i = 0; i < kt.size(); ++i) {
    EXPECT_NEAR(kt[i].alpha, kr[i].alpha, 1e-15);
    EXPECT_NEAR(kt[i].y, kr[i].y, 1e-15);
  }
}

}  // namespace
}  // namespace spmscan
