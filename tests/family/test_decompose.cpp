// test_decompose.cpp: the decompositions of Fig. 21 sum back; the compositions of Fig. 22.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "family/decompose.hpp"
#include "family/family.hpp"
#include "family/triangle_corners.hpp"

namespace spmscan {
namespace {

constexpr double kT = 2.0 * std::numbers::pi;

FamilySpec sum_of(const std::array<FamilySpec, 2>& parts) {
  return {"sum", {}, {parts[0], parts[1]}};
}

// The loop and the sum of its parts agree in value and slope everywhere (off the jumps).
void expect_sums_back(const FamilySpec& loop, const std::array<FamilySpec, 2>& parts) {
  auto c = make_family(loop);
  auto s = make_family(sum_of(parts));
  ASSERT_TRUE(c.ok()) << c.error().message();
  ASSERT_TRUE(s.ok()) << s.error().message();
  for (int i = 0; i < 1000; ++i) {
    const double al = kT * (i + 0.29) / 1000;
    const CurvePoint<Jet> p = c.value()->jet_at(al), q = s.value()->jet_at(al);
    EXPECT_NEAR(p.x.v, q.x.v, 1e-14) << loop.family << " α = " << al;
    EXPECT_NEAR(p.y.v, q.y.v, 1e-14) << loop.family << " α = " << al;
    EXPECT_NEAR(p.y.d, q.y.d, 1e-12) << loop.family << " α = " << al;
  }
  // The sum's corners are one point per α, so only loops without jumps give its polygon.
  if (loop.family.rfind("relay", 0) != 0) {
    EXPECT_NEAR(polygon_area(s.value()->corners()), c.value()->area_closed()->value, 1e-13);
  }
}

TEST(Decompose, Fig21SumsBackForEveryFig20Loop) {
  const std::vector<FamilySpec> loops{
      {"backlash_gain",
       {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 75}, {"gamma_deg", 20}},
       {}},
      {"backlash", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 70}}, {}},
      {"relay_gain", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", 20}}, {}},
      {"relay", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}}, {}},
      {"backlash_attenuation_no_whiskers",
       {{"a", 0.3}, {"bx", 0.6}, {"by", 0.8}, {"gamma_deg", -10}},
       {}},
      {"relay_no_whiskers", {{"a", 0.3}, {"by", 0.8}}, {}}};
  for (const FamilySpec& loop : loops) {
    for (double a1 : {0.05, 0.12}) {
      auto parts = decompose(loop, a1);
      ASSERT_TRUE(parts.ok()) << loop.family << ": " << parts.error().message();
      EXPECT_EQ(parts.value()[0].family, loop.family);
      EXPECT_DOUBLE_EQ(parts.value()[0].get("a"), a1);
      EXPECT_DOUBLE_EQ(parts.value()[1].get("a"), loop.get("a") - a1);
      if (loop.values.count("bx")) {
        EXPECT_DOUBLE_EQ(parts.value()[0].get("bx"), a1 * loop.get("bx") / loop.get("a"));
      }
      expect_sums_back(loop, parts.value());
    }
  }
}

TEST(Decompose, Fig21FreeB1yWithThePrintedBeta) {
  // Backlash: tanβ_i = T·b_iy/((T − 2d)·b_ix) keeps d of (2020:51) in both parts.
  const FamilySpec backlash{
      "backlash", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 70}}, {}};
  auto parts = decompose(backlash, 0.08, 0.5);
  ASSERT_TRUE(parts.ok()) << parts.error().message();
  EXPECT_NE(parts.value()[0].get("beta_deg"), 70.0);
  expect_sums_back(backlash, parts.value());
  for (const char* f : {"relay_gain", "relay"}) {
    FamilySpec relay{f, {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}}, {}};
    if (relay.family == "relay_gain") relay.values["gamma_deg"] = 15;
    auto p = decompose(relay, 0.08, 0.5);
    ASSERT_TRUE(p.ok()) << f << ": " << p.error().message();
    expect_sums_back(relay, p.value());
  }
}

TEST(Decompose, ErrorsNameTheArgument) {
  const FamilySpec loop{"backlash", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"beta_deg", 70}}, {}};
  auto e = decompose(loop, 0.2);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "a1");
  e = decompose(loop, 0.1, 0.9);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "b1y");
  e = decompose({"smooth", {}, {}}, 0.1);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "/family");
  e = decompose({"backlash_gain", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}}, {}}, 0.1, 0.3);
  ASSERT_FALSE(e.ok());  // b1y is fixed by a1 there
  EXPECT_EQ(e.error().field, "/family");
}

TEST(Decompose, Fig22BacklashBacklashBacklash) {
  const double p = 2.4;  // as drawn
  const FamilySpec gain{"backlash_gain",
                        {{"a", 0.3}, {"bx", 1.0}, {"by", 0.8}, {"beta_deg", 80}, {"gamma_deg", 15}},
                        {}};
  const FamilySpec plain{"backlash", {{"a", 0.3}, {"bx", 1.0}, {"by", 0.8}, {"beta_deg", 80}}, {}};
  for (const FamilySpec& loop : {gain, plain}) {
    auto parts = backlash_backlash_backlash(loop, 0.06, p);
    ASSERT_TRUE(parts.ok()) << loop.family << ": " << parts.error().message();
    EXPECT_DOUBLE_EQ(parts.value()[0].get("bx"), 1.0 / p);
    EXPECT_DOUBLE_EQ(parts.value()[1].get("by"), 0.8 - 0.8 / p);
    auto s = make_family(sum_of(parts.value()));
    ASSERT_TRUE(s.ok());
    // The saturation points stay; three sides of rise: two more corners per branch than (47).
    EXPECT_NEAR(s.value()->at(kT / 4).x, 1.0, 1e-15);
    EXPECT_NEAR(s.value()->at(kT / 4).y, 0.8, 1e-15);
    auto c = make_family(loop);
    EXPECT_EQ(s.value()->corners().size(), c.value()->corners().size() + 4) << loop.family;
    // x_i = b_ix·tri_s α, so ∮ȳ dx̄ = bx·(S1/b1x + S2/b2x).
    auto c1 = make_family(parts.value()[0]), c2 = make_family(parts.value()[1]);
    const double S = 1.0 * (c1.value()->area_closed()->value / (1.0 / p) +
                            c2.value()->area_closed()->value / (1.0 - 1.0 / p));
    EXPECT_NEAR(polygon_area(s.value()->corners()), S, 1e-13) << loop.family;
    // a1 = a/p is the proportional split of Fig. 21: the loop itself.
    auto same = backlash_backlash_backlash(loop, 0.3 / p, p);
    ASSERT_TRUE(same.ok());
    expect_sums_back(loop, same.value());
  }
  auto e = backlash_backlash_backlash(gain, 0.06, 1.0);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "p");
}

}  // namespace
}  // namespace spmscan
