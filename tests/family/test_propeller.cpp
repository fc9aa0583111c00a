// test_propeller.cpp: Propeller double loops (2020:67–72).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "family/propeller_squeeze.hpp"
#include "test_double_trace.hpp"

namespace spmscan {
namespace {

using trace::build;
constexpr double kPi = std::numbers::pi;

std::map<std::string, double> derived(const FamilyCurve& c) {
  std::map<std::string, double> d;
  for (const auto& v : c.derived())
    d[v.key] = v.value;
  return d;
}

void expect_double_without_crossing(const FamilyCurve& c) {
  EXPECT_EQ(c.sub_loops(), 2);
  EXPECT_EQ(trace::proper_crossings(trace::polygon(c, 1500)), 0);
  EXPECT_EQ(trace::winding_range(c).first, 0);
  const double g1 = trace::max_gap(c, 4096), g2 = trace::max_gap(c, 8192);
  EXPECT_NEAR(g1 / g2, 2.0, 0.2);
}

TEST(PropellerSplit, VerticalSplitSolves67And68) {
  for (const auto& [a, ad, n] : {std::tuple{0.0, 0.1, 3}, {0.0, 0.05, 5}, {0.05, 0.12, 1}}) {
    const auto c =
        build({"propeller_split", {{"a", a}, {"a_d", ad}, {"bx", 0.6}, {"by", 0.8}, {"n", n}}, {}});
    ASSERT_TRUE(c);
    auto d = derived(*c);
    // (2020:67): both points at half height; (2020:68): their split is 2a_d.
    EXPECT_NEAR(c->at(d["alpha_d1_rad"]).y, 0.4, 1e-12);
    EXPECT_NEAR(c->at(d["alpha_d2_rad"]).y, 0.4, 1e-12);
    EXPECT_NEAR(c->at(d["alpha_d1_rad"]).x - c->at(d["alpha_d2_rad"]).x, 2.0 * ad, 1e-9);
    EXPECT_LT(d["a_y"], 0.0);  // counter-clockwise: the ascending branch below
    // The ascending branch holds α_d1, the descending one α_d2.
    const double up = c->branch_start(Branch::kAscending);
    EXPECT_LT(std::fmod(d["alpha_d1_rad"] - up + 4 * kPi, 2 * kPi), kPi);
    EXPECT_GT(std::fmod(d["alpha_d2_rad"] - up + 4 * kPi, 2 * kPi), kPi);
    expect_double_without_crossing(*c);
  }
}

// (2020:70) on the curve: x̄(α_d) − x̄(π − α_d) at ȳ(α_d) = by/2 (2020:69).
double split_at_half_height(const FamilyCurve& c, double alpha_d) {
  return 0.5 * (c.at(alpha_d).x - c.at(kPi - alpha_d).x);
}

TEST(PropellerSqueeze, SplitSolves70AndMatches71ForKThree) {
  for (const auto& [ad, m, n, k, l] : {std::tuple{0.05, 1, 3, 3, 3},
                                       {0.02, 3, 3, 3, 3},
                                       {0.08, 1, 1, 3, 5},
                                       {0.05, 1, 3, 5, 3},
                                       {0.03, 3, 2, 7, 3}}) {
    const auto c =
        build({"propeller_squeeze",
               {{"a_d", ad}, {"bx", 0.6}, {"by", 0.8}, {"m", m}, {"n", n}, {"k", k}, {"l", l}},
               {}});
    ASSERT_TRUE(c);
    auto d = derived(*c);
    EXPECT_NEAR(d["alpha_d_rad"], std::asin(std::pow(0.5, 1.0 / l)), 1e-15);
    EXPECT_NEAR(c->at(d["alpha_d_rad"]).y, 0.4, 1e-12);
    EXPECT_NEAR(split_at_half_height(*c, d["alpha_d_rad"]), ad, 1e-9);
    if (k == 3) {
      EXPECT_NEAR(d["a_closed"], d["a"], 1e-9) << m << n << l;
    } else {
      EXPECT_EQ(d.count("a_closed"), 0u);
    }
    EXPECT_NEAR(c->saturation().upper.x, 0.6, 1e-12);
    EXPECT_NEAR(c->saturation().upper.y, 0.8, 1e-12);
    expect_double_without_crossing(*c);
  }
}

TEST(PropellerSqueeze, ClosedForm71IsCardanosRootOf70) {
  // A·u³ + 3A·v²·u = a_d with u = a·cos^m α_d, v = bx·sinⁿ α_d (k = 3).
  const double A = 1.7, bx = 0.6, ad = 0.07, ald = 0.9;
  const double a = squeeze_split_k3(ad, A, bx, 1, 3, ald);
  const double u = a * std::cos(ald), v = bx * std::pow(std::sin(ald), 3);
  EXPECT_NEAR(A * (std::pow(u + v, 3) - std::pow(v - u, 3)), 2.0 * ad, 1e-12);
}

TEST(PropellerShift, ShiftSolves72AndTheLoopPassesTheOrigin) {
  for (const auto& [ad, m, n] : {std::tuple{0.05, 3, 3}, {0.1, 1, 3}, {0.03, 3, 5}}) {
    const auto c =
        build({"propeller_shift", {{"a_d", ad}, {"bx", 0.6}, {"by", 0.8}, {"m", m}, {"n", n}}, {}});
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->at(kPi / 6).y, 0.4, 1e-12);
    EXPECT_NEAR(c->at(kPi / 6).x - c->at(5 * kPi / 6).x, 2.0 * ad, 1e-9);
    EXPECT_NE(derived(*c)["dalpha2_rad"], 0.0);
    // a = 0: both branches pass the origin, squeezing the loop into two.
    EXPECT_NEAR(c->at(0.0).x, 0.0, 1e-12);
    EXPECT_NEAR(c->at(kPi).x, 0.0, 1e-12);
    expect_double_without_crossing(*c);
  }
  const auto leaf = make_family({"propeller_shift", {{"a_d", 0.05}, {"m", 1}, {"n", 1}}, {}});
  ASSERT_FALSE(leaf);
  EXPECT_EQ(leaf.error().field, "/a_d");
}

}  // namespace
}  // namespace spmscan
