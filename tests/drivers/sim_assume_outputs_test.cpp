// sim_assume_outputs_test.cpp: told the outputs a crashed run left (assume_outputs), the sim
// driver starts its piezo at rest there — not at 0 V — so the true displacement goes on from
// where it was.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "drivers/sim_driver.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kRate = 1e5;

// The true displacement after activate() with (or without) assumed outputs.
double x_after_activate(const std::array<double, kChannels>* assumed, double* y_nm) {
  SimDriver d;
  EXPECT_TRUE(d.configure(nlohmann::json::object(), kRate).ok());
  if (assumed) d.assume_outputs(*assumed);
  EXPECT_EQ(d.activate(), DriverCode::kOk);
  double x = 0, y = 0;
  EXPECT_TRUE(d.true_position(&x, &y));
  d.deactivate();
  *y_nm = y;
  return x;
}

TEST(SimDriver, AssumedOutputsStartThePiezoThere) {
  double y0 = 0;
  const double x0 = x_after_activate(nullptr, &y0);
  EXPECT_NEAR(x0, 0.0, 5.0);  // demagnetized: ≈ 0 nm
  EXPECT_NEAR(y0, 0.0, 5.0);

  const std::array<double, kChannels> at{24.0, -117.0, 0.0};
  double y = 0;
  const double x = x_after_activate(&at, &y);
  // Where a piezo driven from demagnetized 0 V to those volts rests.
  SimDriver probe;
  ASSERT_TRUE(probe.configure(nlohmann::json::object(), kRate).ok());
  auto p = SimPiezo::make(probe.piezo_config());
  ASSERT_TRUE(p.ok());
  SimPiezo ax = p.value();
  ax.reset_at(24.0);
  const double want_x = ax.true_displacement();
  ax.reset_at(-117.0);
  const double want_y = ax.true_displacement();
  EXPECT_GT(want_x, 20.0);
  EXPECT_LT(want_y, -100.0);
  EXPECT_DOUBLE_EQ(x, want_x);
  EXPECT_DOUBLE_EQ(y, want_y);
}

TEST(SimPiezo, ResetAtRestsThereWithoutMovingOnTheNextSample) {
  auto p = SimPiezo::make(PiezoConfig{});
  ASSERT_TRUE(p.ok());
  SimPiezo ax = p.value();
  ax.reset_at(-117.0);
  const double rest = ax.true_displacement();
  const double next = ax.step(-117.0);  // held at the same volts: at rest
  EXPECT_NEAR(next, rest, 1e-6 * std::abs(rest));
  ax.reset_at(0.0);
  SimPiezo zero = p.value();
  zero.reset(0);
  EXPECT_EQ(ax.true_displacement(), zero.true_displacement());
}

}  // namespace
}  // namespace spmscan
