// test_fig20.cpp: the twelve loops of Fig. 20 as restrictions of (2020:47), and their limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "family/family.hpp"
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

// The largest |difference| of x and y over one period, away from the given jump α's.
double max_diff(const FamilyCurve& p, const FamilyCurve& q, std::vector<double> jumps = {}) {
  double m = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double al = -kT / 4 + kT * (i + 0.37) / 2000;
    if (std::any_of(jumps.begin(), jumps.end(),
                    [&](double j) { return std::abs(std::remainder(al - j, kT / 2)) < 1e-3; }))
      continue;
    const CurvePoint<double> u = p.at(al), v = q.at(al);
    m = std::max({m, std::abs(u.x - v.x), std::abs(u.y - v.y)});
  }
  return m;
}

const double kA = 0.2, kBx = 0.6, kBy = 0.8;

TEST(Fig20, TwelveLoopsWithTheirKeys) {
  const std::map<std::string, std::set<std::string>> keys{
      {"backlash_gain", {"a", "bx", "by", "beta_deg", "gamma_deg"}},
      {"backlash_gain_no_whiskers", {"a", "bx", "by", "gamma_deg"}},
      {"backlash_attenuation", {"a", "bx", "by", "beta_deg", "gamma_deg"}},
      {"backlash_attenuation_no_whiskers", {"a", "bx", "by", "gamma_deg"}},
      {"backlash", {"a", "bx", "by", "beta_deg"}},
      {"backlash_no_whiskers", {"a", "bx", "by"}},
      {"relay_gain", {"a", "bx", "by", "gamma_deg"}},
      {"relay_gain_no_whiskers", {"a", "by", "gamma_deg"}},
      {"relay_attenuation", {"a", "bx", "by", "gamma_deg"}},
      {"relay_attenuation_no_whiskers", {"a", "by", "gamma_deg"}},
      {"relay", {"a", "bx", "by"}},
      {"relay_no_whiskers", {"a", "by"}}};
  for (const auto& [name, want] : keys) {
    const FamilyInfo* f = family_by_name(name);
    ASSERT_NE(f, nullptr) << name;
    std::set<std::string> got;
    for (const FamilyParam& p : f->params)
      got.insert(p.key);
    EXPECT_EQ(got, want) << name;
    // The defaults are loops, straight between exact corners, with the closed-form area.
    auto c = make_family(default_family_spec(*f));
    ASSERT_TRUE(c.ok()) << name << ": " << c.error().message();
    EXPECT_TRUE(c.value()->piecewise_linear());
    const auto s = c.value()->area_closed();
    ASSERT_TRUE(s) << name;
    EXPECT_NEAR(s->value, polygon_area(c.value()->corners()), 1e-13) << name;
  }
  // Gain and attenuation are enforced by the sign of γ.
  auto e = make_family({"relay_gain", {{"gamma_deg", -5}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/gamma_deg");
  e = make_family({"backlash_attenuation", {{"gamma_deg", 5}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/gamma_deg");
  e = make_family({"relay", {{"beta_deg", 80}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/beta_deg");
}

TEST(Fig20, GammaToZeroIsBacklash) {
  auto b = make("backlash", {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 75}});
  auto g0 = make("backlash_gain",
                 {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 75}, {"gamma_deg", 0}});
  auto g = make("backlash_gain",
                {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 75}, {"gamma_deg", 1e-6}});
  ASSERT_TRUE(b && g0 && g);
  EXPECT_LT(max_diff(*b, *g0), 1e-15);  // (50–51) is (47–48) at γ = 0
  EXPECT_LT(max_diff(*b, *g), 1e-7);
  EXPECT_GT(max_diff(*b, *g), 0.0);
  EXPECT_STREQ(b->area_closed()->equation, "2020:88");
}

TEST(Fig20, BetaToNinetyIsRelayGain) {
  auto r = make("relay_gain", {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"gamma_deg", 20}});
  auto g90 = make("backlash_gain",
                  {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 90}, {"gamma_deg", 20}});
  auto g = make("backlash_gain",
                {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 90 - 1e-6}, {"gamma_deg", 20}});
  ASSERT_TRUE(r && g90 && g);
  EXPECT_LT(max_diff(*r, *g90), 1e-15);  // (52) is (47) at β = 90°
  const double alpha_a = kA * kT / (4 * kBx);
  EXPECT_LT(max_diff(*r, *g, {alpha_a}), 1e-6);
  EXPECT_NEAR(r->area_closed()->value, g->area_closed()->value, 1e-6);
}

TEST(Fig20, RelayGainWithGammaToZeroIsRelay) {
  auto r = make("relay", {{"a", kA}, {"bx", kBx}, {"by", kBy}});
  auto g = make("relay_gain", {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"gamma_deg", 1e-7}});
  auto u = make("backlash_gain",
                {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", 90}, {"gamma_deg", 0}});
  ASSERT_TRUE(r && g && u);
  EXPECT_LT(max_diff(*r, *g), 1e-8);
  EXPECT_LT(max_diff(*r, *u), 1e-15);  // (53) is (47) at β = 90°, γ = 0
  // The Schmitt trigger jumps at x = ±a: both limits are corners.
  const std::vector<AlphaPoint> k = r->corners();
  ASSERT_EQ(k.size(), 6u);
  EXPECT_DOUBLE_EQ(k[1].x, kA);
  EXPECT_DOUBLE_EQ(k[1].y, -kBy);
  EXPECT_DOUBLE_EQ(k[2].x, kA);
  EXPECT_DOUBLE_EQ(k[2].y, kBy);
  EXPECT_DOUBLE_EQ(r->area_closed()->value, 4 * kA * kBy);  // (2020:88)
}

TEST(Fig20, NoWhiskersIsTheUniversalFormWithTanBetaFromTheSplit) {
  const double beta = std::atan(kBy / (kBx - kA)) * kDegPerRad;  // text after (2020:53)
  const std::map<std::string, double> gamma{{"backlash_gain_no_whiskers", 20},
                                            {"backlash_attenuation_no_whiskers", -20},
                                            {"backlash_no_whiskers", 0}};
  for (const auto& [name, g] : gamma) {
    std::map<std::string, double> v{{"a", kA}, {"bx", kBx}, {"by", kBy}};
    if (g != 0) v["gamma_deg"] = g;
    auto c = make(name, v);
    auto u = make("backlash_gain",
                  {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", beta}, {"gamma_deg", g}});
    ASSERT_TRUE(c && u);
    EXPECT_LT(max_diff(*c, *u), 1e-12) << name;
    EXPECT_EQ(c->corners().size(), 4u) << name;  // no whiskers: a parallelogram
    bool has_beta = false;
    for (const DerivedValue& d : c->derived())
      if (d.key == "beta_deg") {
        has_beta = true;
        EXPECT_NEAR(d.value, beta, 1e-12);
      }
    EXPECT_TRUE(has_beta) << name;
  }
  // A relay without whiskers has bx = a (β = 90° in tanβ = by/(bx − a)).
  const std::map<std::string, double> relay{{"relay_gain_no_whiskers", 20},
                                            {"relay_attenuation_no_whiskers", -20},
                                            {"relay_no_whiskers", 0}};
  for (const auto& [name, g] : relay) {
    std::map<std::string, double> v{{"a", kA}, {"by", kBy}};
    if (g != 0) v["gamma_deg"] = g;
    auto c = make(name, v);
    auto u = make("backlash_gain",
                  {{"a", kA}, {"bx", kA}, {"by", kBy}, {"beta_deg", 90}, {"gamma_deg", g}});
    ASSERT_TRUE(c && u);
    EXPECT_LT(max_diff(*c, *u), 1e-15) << name;
    const std::vector<AlphaPoint> k = c->corners();
    ASSERT_EQ(k.size(), 4u) << name;
    for (const AlphaPoint& p : k)
      EXPECT_DOUBLE_EQ(std::abs(p.x), kA) << name;  // vertical sides at x = ±a = ±bx
    const double cc = kBy - kA * std::tan(g / kDegPerRad);
    EXPECT_NEAR(polygon_area(k), 4 * kA * cc, 1e-14) << name;
    EXPECT_NEAR(c->area_closed()->value, 4 * kA * cc, 1e-14) << name;
  }
  // The rectangular loop (20к): corners (−a, −by), (a, −by), (a, by), (−a, by).
  auto rect = make("relay_no_whiskers", {{"a", kA}, {"by", kBy}});
  const std::vector<AlphaPoint> k = rect->corners();
  ASSERT_EQ(k.size(), 4u);
  EXPECT_DOUBLE_EQ(k[1].y, -kBy);
  EXPECT_DOUBLE_EQ(k[2].y, kBy);
  EXPECT_DOUBLE_EQ(k[3].x, -kA);
  EXPECT_DOUBLE_EQ(k[3].y, kBy);
}

TEST(Fig20, AttenuationIsTheUniversalFormWithNegativeGamma) {
  const std::map<std::string, std::string> same{{"backlash_attenuation", "backlash_gain"},
                                                {"relay_attenuation", "relay_gain"}};
  for (const auto& [att, gain] : same) {
    std::map<std::string, double> v{{"a", kA}, {"bx", kBx}, {"by", kBy}, {"gamma_deg", -30}};
    if (att == "backlash_attenuation") v["beta_deg"] = 80;
    auto c = make(att, v);
    v["beta_deg"] = att == "backlash_attenuation" ? 80 : 90;
    auto u = make("backlash_gain", v);
    ASSERT_TRUE(c && u);
    EXPECT_LT(max_diff(*c, *u), 1e-15) << att;
    // Attenuation: the whiskers fall short of the line through the saturation points.
    const CurvePoint<Jet> j = c->jet_at(kT / 4 - 0.01);
    EXPECT_NEAR(j.y.d / j.x.d, std::tan(-30 / kDegPerRad), 1e-12) << att;
  }
}

TEST(Fig20, TriangleBacklashGainEq46IsTheUniversalFormAtDQuarterT) {
  for (double beta : {64.0, 68.0, 75.0, 85.0}) {
    auto t =
        make("triangle_backlash_gain", {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", beta}});
    ASSERT_TRUE(t);
    const double g =
        std::atan(2 * kBy / kBx - std::tan(beta / kDegPerRad)) * kDegPerRad;  // after (46)
    auto u = make("backlash_gain",
                  {{"a", kA}, {"bx", kBx}, {"by", kBy}, {"beta_deg", beta}, {"gamma_deg", g}});
    ASSERT_TRUE(u);
    EXPECT_LT(max_diff(*t, *u), 1e-14) << beta;
    for (const DerivedValue& d : u->derived())
      if (d.key == "d") {
        EXPECT_NEAR(d.value, kT / 4, 1e-14);  // D = 3d
      }
  }
  auto e = make_family({"triangle_backlash_gain", {{"beta_deg", 60}}, {}});
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/beta_deg");
}

}  // namespace
}  // namespace spmscan
