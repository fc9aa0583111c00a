// test_approximation.cpp: Δ, δ, ⟨δ⟩, σ (1995:40–43, 2020:90) against model and offset data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "loop_support.hpp"
#include "model/approximation.hpp"
#include "model/characteristic.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

using testing_model::make;

// y on branch b, which must be in range.
double branch_y_ok(const Curve& c, Branch b, double x) {
  const BranchValue v = branch_y(c, b, x);
  EXPECT_EQ(v.status, BranchStatus::kOk) << x;
  return v.y;
}

// One measured limit cycle in time order: `cycles` periods of α from the ascending start.
struct Samples {
  std::vector<double> x, y;
};
Samples sample_cycle(const Loop& l, int points, double cycles = 1.0) {
  Samples s;
  const double start = l.branch_start(Branch::kAscending);
  for (int i = 0; i < points; ++i) {
    const auto p = l.at(start + 2 * kPi * cycles * i / points);
    s.x.push_back(p.x);
    s.y.push_back(p.y);
  }
  return s;
}

// Loops whose branches are monotone in x, so the data's direction of x is the model's branch:
// Leaf loops with m ≥ 3 and bx > m·a·max(cos^{m−2}α·sin α), and unsplit loops of odd n.
const LoopParams kMonotoneLoops[] = {
    {.a = 32.6, .bx = 300.0, .by = 955.0, .m = 3, .n = 1},  // the 1995 Fig. 4 scanner (Leaf)
    {.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1},
    {.a = 0.1, .bx = 0.6, .by = 0.8, .m = 5, .n = 1, .dalpha1_rad = 0.05, .x0 = 0.3, .y0 = -0.1},
    {.a = 0.0, .bx = 0.6, .by = 0.8, .m = 3, .n = 3, .skew_theta_rad = 0.2},
};

TEST(Approximation, ModelPointsHaveZeroError) {
  for (const LoopParams& p : kMonotoneLoops) {
    const Loop l = make(p);
    const Samples s = sample_cycle(l, 400, 2.0);
    auto e = approximation_errors(l, s.x, s.y);
    ASSERT_TRUE(e.ok()) << e.error().message();
    EXPECT_EQ(e->points, 400);
    EXPECT_EQ(e->ascending_points, 200);
    EXPECT_EQ(e->beyond_range_points, 0);
    EXPECT_LT(e->max_abs, 1e-11 * p.by);
    EXPECT_LT(e->max_rel_percent, 1e-9);
    EXPECT_LT(e->mean_rel_percent, 1e-9);
    EXPECT_LT(e->rms, 1e-11 * p.by);
  }
}

// A known error pattern: +d on every fourth point, 0 elsewhere. Then Δ = d, δ = d/by·100 %,
// ⟨δ⟩ = (d/4)/(2·by)·100 % (2020:90) and σ = √(d²/4) = d/2.
TEST(Approximation, KnownOffsetGivesExpectedErrors) {
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1};
  const Loop l = make(p);
  Samples s = sample_cycle(l, 400);
  const double d = 0.02;
  for (std::size_t i = 0; i < s.y.size(); i += 4)
    s.y[i] += (i % 8 == 0 ? d : -d);
  auto e = approximation_errors(l, s.x, s.y);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e->max_abs, d, 1e-12);
  EXPECT_NEAR(e->max_rel_percent, d / 0.8 * 100, 1e-9);
  EXPECT_NEAR(e->mean_rel_percent, d / 4 / (2 * 0.8) * 100, 1e-9);
  EXPECT_NEAR(e->rms, d / 2, 1e-12);

  // A constant offset: every estimate is the offset itself.
  s = sample_cycle(l, 400);
  for (double& y : s.y)
    y -= d;
  e = approximation_errors(l, s.x, s.y);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e->max_abs, d, 1e-12);
  EXPECT_NEAR(e->mean_rel_percent, d / (2 * 0.8) * 100, 1e-9);
  EXPECT_NEAR(e->rms, d, 1e-12);
}

// The branch follows the data's direction of x: the same points traversed backwards (clockwise)
// are compared with the other branch and the error is the loop's full width.
TEST(Approximation, BranchFollowsDirectionOfX) {
  const Loop l = make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3});
  Samples s = sample_cycle(l, 400);
  std::reverse(s.x.begin(), s.x.end());
  std::reverse(s.y.begin(), s.y.end());
  auto e = approximation_errors(l, s.x, s.y);
  ASSERT_TRUE(e.ok());
  EXPECT_GT(e->max_rel_percent, 20.0);

  // At a turning point the branch is the side the data leaves to; the last point keeps the
  // direction it arrived with.
  const std::vector<double> x = {-0.6, -0.3, 0.0, 0.3, 0.6, 0.3, 0.0, -0.3, -0.6};
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); ++i) {
    y.push_back(branch_y_ok(l, i < 4 ? Branch::kAscending : Branch::kDescending, x[i]));
  }
  e = approximation_errors(l, x, y);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->ascending_points, 4);
  EXPECT_LT(e->max_abs, 1e-12);

  // A plateau of equal x takes the direction of the next different point.
  const std::vector<double> xp = {0.0, 0.1, 0.1, 0.1, 0.0, -0.1};
  e = approximation_errors(l, xp, std::vector<double>(xp.size(), 0.0));
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->ascending_points, 1);
}

// Points beyond the branch's x range are counted and compared with the clamped end.
TEST(Approximation, PointsBeyondRange) {
  const Loop l = make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3});
  Samples s = sample_cycle(l, 200);
  for (double& x : s.x)
    x *= 1.2;
  auto e = approximation_errors(l, s.x, s.y);
  ASSERT_TRUE(e.ok());
  EXPECT_GT(e->beyond_range_points, 0);
  EXPECT_LT(e->beyond_range_points, 200);
  EXPECT_TRUE(std::isfinite(e->max_abs) && std::isfinite(e->rms));
}

// A Classical loop (n ≥ 2, m ≥ 3, a > 0) is not single-valued in x near the split point: there
// dx/dα = 0 and d²x/dα² = −m·a, so x turns back from a to a local minimum (tan α = a/bx at
// m = n = 3) before rising to bx. Data sampled in α there runs against the branch's direction,
// so only points with x inside that overhang disagree with the model.
TEST(Approximation, ClassicalOverhangIsTheOnlyDisagreement) {
  const double a = 0.2, bx = 0.6;
  const Loop l = make({.a = a, .bx = bx, .by = 0.8, .m = 3, .n = 3});
  const double turn = std::atan2(a, bx);
  const double x_turn = l.at(turn).x;  // the overhang spans x ∈ [x_turn, a]
  EXPECT_NEAR(x_turn, a * std::pow(std::cos(turn), 3) + bx * std::pow(std::sin(turn), 3), 1e-15);
  EXPECT_LT(x_turn, a - 0.01);
  const Samples s = sample_cycle(l, 400);
  Samples outside;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (std::abs(s.x[i]) < x_turn - 1e-3 || std::abs(s.x[i]) > a + 1e-3) {
      outside.x.push_back(s.x[i]);
      outside.y.push_back(s.y[i]);
    }
  }
  auto all = approximation_errors(l, s.x, s.y);
  auto out = approximation_errors(l, outside.x, outside.y);
  ASSERT_TRUE(all.ok() && out.ok());
  EXPECT_GT(all->max_abs, 0.1);
  EXPECT_LT(out->max_abs, 1e-11);
  EXPECT_GT(out->points, 280);
}

TEST(Approximation, RejectsBadInputByField) {
  const Loop l = make({});
  const std::vector<double> ok = {0.0, 0.1, 0.2, 0.1};
  struct Case {
    std::vector<double> x, y;
    const char* field;
    const char* value;  // a piece of the printed value
  } cases[] = {
      {{0.0, 0.1}, {0.0, 0.1}, "x", "2 points"}, {ok, {0.0, 0.1, 0.2}, "y", "3 points"},
      {{0.0, NAN, 0.2, 0.1}, ok, "x", "nan"},    {ok, {0.0, 0.1, INFINITY, 0.1}, "y", "inf"},
      {{0.3, 0.3, 0.3, 0.3}, ok, "x", "0.3"},
  };
  for (const Case& c : cases) {
    auto e = approximation_errors(l, c.x, c.y);
    ASSERT_FALSE(e.ok()) << c.field;
    EXPECT_EQ(e.error().field, c.field);
    EXPECT_NE(e.error().value.find(c.value), std::string::npos) << e.error().value;
    EXPECT_FALSE(e.error().allowed.empty());
    EXPECT_NE(e.error().message().find(c.field), std::string::npos);
  }
  auto e = approximation_errors(l, std::vector<double>{0.0, 0.1, 0.2, 0.1},
                                std::vector<double>{0.0, 0.1, 0.2, NAN});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().reason.find("y[3]"), std::string::npos);
}

}  // namespace
}  // namespace spmscan
