// test_segmented.cpp: the smooth loop sampled at k steps of α and joined by lines (Fig. 10).
#include "family/segmented.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "family/pulse.hpp"

namespace spmscan {
namespace {

constexpr double T = kPulsePeriod;

FamilySpec smooth(int n) {
  return {"smooth", {{"a", 0.2}, {"bx", 0.6}, {"by", 0.8}, {"m", 3}, {"n", n}}, {}};
}

FamilySpec segmented(int k, FamilySpec part) {
  return {"segmented", {{"k", k}}, {std::move(part)}};
}

double shoelace(const std::vector<AlphaPoint>& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const AlphaPoint& q = p[(i + 1) % p.size()];
    s += p[i].x * q.y - q.x * p[i].y;
  }
  return 0.5 * s;
}

TEST(Segmented, TwelveStepsGiveTwelveVerticesOnTheSmoothLoop) {
  for (int n : {1, 2, 3}) {
    auto c = make_family(segmented(12, smooth(n)));
    ASSERT_TRUE(c.ok()) << c.error().message();
    auto s = make_family(smooth(n));
    const auto k = c.value()->corners();
    ASSERT_EQ(k.size(), 12u) << n;
    for (const AlphaPoint& p : k) {
      const double j = p.alpha / (T / 12);
      EXPECT_NEAR(j, std::round(j), 1e-12);
      EXPECT_NEAR(p.x, s.value()->at(p.alpha).x, 1e-14);
      EXPECT_NEAR(p.y, s.value()->at(p.alpha).y, 1e-14);
    }
    // Straight between the samples, linear in α.
    const CurvePoint<double> mid = c.value()->at(T / 24), p0 = s.value()->at(0.0),
                             p1 = s.value()->at(T / 12);
    EXPECT_NEAR(mid.x, 0.5 * (p0.x + p1.x), 1e-15);
    EXPECT_NEAR(mid.y, 0.5 * (p0.y + p1.y), 1e-15);
    EXPECT_TRUE(c.value()->piecewise_linear());
    // The saturation points are the samples at ±π/2 (12 steps hit them).
    EXPECT_NEAR(c.value()->saturation().upper.alpha, T / 4, 1e-12);
    EXPECT_NEAR(c.value()->saturation().upper.y, 0.8, 1e-15);
    EXPECT_NEAR(c.value()->branch_start(Branch::kAscending), -T / 4, 1e-12);
  }
}

TEST(Segmented, ApproachesTheSmoothLoopAsKGrows) {
  auto s = make_family(smooth(3));
  double last = 1.0;
  for (int k : {12, 48, 192, 768}) {
    auto c = make_family(segmented(k, smooth(3)));
    double worst = 0.0;
    for (int i = 0; i < 3000; ++i) {
      const double al = T * i / 3000.0;
      worst = std::max(worst, std::hypot(c.value()->at(al).x - s.value()->at(al).x,
                                         c.value()->at(al).y - s.value()->at(al).y));
    }
    EXPECT_LT(worst, last / 10) << k;  // O(1/k²): a factor 16 per step
    last = worst;
    const double area = s.value()->area_closed()->value;
    EXPECT_NEAR(shoelace(c.value()->corners()), area, 60.0 / (k * k)) << k;
  }
  EXPECT_LT(last, 1e-4);
}

TEST(Segmented, ErrorsNameTheField) {
  auto odd = make_family(segmented(7, smooth(3)));
  ASSERT_FALSE(odd.ok());
  EXPECT_EQ(odd.error().field, "/k");
  auto few = make_family(segmented(2, smooth(3)));
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().field, "/k");
  auto none = make_family({"segmented", {{"k", 12}}, {}});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().field, "/parts");
  FamilySpec bad = smooth(3);
  bad.values["bx"] = -1.0;
  auto part = make_family(segmented(12, bad));
  ASSERT_FALSE(part.ok());
  EXPECT_EQ(part.error().field, "/parts/0/bx");
}

}  // namespace
}  // namespace spmscan
