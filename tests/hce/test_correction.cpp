// test_correction.cpp: the compulsory correction ramps, holds, resets; the error estimate.
#include <gtest/gtest.h>

#include <cmath>

#include "hce/correction.hpp"

namespace spmscan {
namespace {

HceAxis fig4a() {
  return HceAxis::make(Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value())
      .value();
}

TEST(CompulsoryCorrection, RampsAtSlewLimitHoldsAndResetsMemory) {
  HceAxis ax = fig4a();
  ax.reset(-1.0);
  double x = 0;
  for (int i = 0; i <= 100; ++i)
    x = ax.drive(-955 + 1200.0 * i / 100);  // up to 245
  for (int i = 0; i <= 100; ++i)
    x = ax.drive(245 - 500.0 * i / 100);  // down: one open loop
  ASSERT_EQ(ax.memory().depth(), 1);
  const CorrectionParams p{.slew_v_per_s = 1000, .settle_s = 0.01, .sample_rate_hz = 10000};
  auto c = CompulsoryCorrection::make(p).value();
  c.start(ax, x, 1.0);
  EXPECT_FALSE(c.done());
  const int expected = c.samples_left();
  double prev = x;
  int n = 0;
  while (!c.done()) {
    const double xi = c.next(ax);
    EXPECT_LE(std::abs(xi - prev), 1000.0 / 10000 + 1e-12) << "slew limit, sample " << n;
    prev = xi;
    ++n;
    ASSERT_LT(n, 100000);
  }
  EXPECT_EQ(n, expected);
  EXPECT_NEAR(prev, 300.0, 1e-9);  // the upper saturation drive
  EXPECT_EQ(ax.memory().depth(), 0);
  EXPECT_EQ(ax.memory().y_prev(), 955.0);
  EXPECT_EQ(ax.memory().branch().dir, -1.0);  // next move is down the major descending branch
}

TEST(CompulsoryCorrection, ErrorEstimateGrowsWithOpenLoopsAndVanishesWhenTheyClose) {
  HceAxis ax = fig4a();
  ax.reset(-1.0);
  const CorrectionParams p{.error_per_open_span = 0.01};
  for (int i = 0; i <= 100; ++i)
    ax.drive(-955 + 1455.0 * i / 100);               // up to 500
  EXPECT_EQ(correction_error_estimate(ax, p), 0.0);  // on the major branch
  for (int i = 0; i <= 100; ++i)
    ax.drive(500 - 600.0 * i / 100);  // down to −100: open
  EXPECT_NEAR(correction_error_estimate(ax, p), 0.01 * 600, 1e-9);
  for (int i = 0; i <= 100; ++i)
    ax.drive(-100 + 700.0 * i / 100);  // up past 500: closes
  EXPECT_EQ(correction_error_estimate(ax, p), 0.0);
}

TEST(CompulsoryCorrection, RejectsBadSettingsByName) {
  EXPECT_EQ(CompulsoryCorrection::make({.slew_v_per_s = 0}).error().field, "slew_v_per_s");
  EXPECT_EQ(CompulsoryCorrection::make({.settle_s = -1}).error().field, "settle_s");
  EXPECT_EQ(CompulsoryCorrection::make({.sample_rate_hz = 0}).error().field, "sample_rate_hz");
}

}  // namespace
}  // namespace spmscan
