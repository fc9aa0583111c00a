// test_creep.cpp: the creep mode bank follows the log law, and its inverse cancels it.
#include <gtest/gtest.h>

#include <cmath>

#include "hce/creep.hpp"

namespace spmscan {
namespace {

TEST(Creep, ModeBankApproximatesLogLaw) {
  auto c = CreepModel::make({.gamma_per_decade = 0.015, .t0_s = 0.1, .horizon_s = 1e4});
  ASSERT_TRUE(c.ok());
  double worst = 0.0;
  for (double tau = 0.1; tau <= 1000.0; tau *= 1.1) {
    worst = std::max(worst, std::abs(c->log_law(tau) - std::log10(1.0 + tau / 0.1)));
  }
  EXPECT_LT(worst, 0.08) << "deviation from log10(1 + τ/t0), in decades";
}

// After a step the modelled creep grows by γ·Δy per decade between 1 s and 100 s.
TEST(Creep, GrowsByGammaPerDecadeAfterAStep) {
  const double rate = 1000.0;
  auto c = CreepModel::make(
               {.gamma_per_decade = 0.02, .t0_s = 0.1, .horizon_s = 1e4, .sample_rate_hz = rate})
               .value();
  c.reset(0.0);
  double at1 = 0, at100 = 0;
  for (int i = 1; i <= static_cast<int>(100 * rate); ++i) {
    c.step(100.0);  // a step of 100 nm at t = 0, held
    if (i == static_cast<int>(1 * rate)) at1 = c.creep();
    if (i == static_cast<int>(100 * rate)) at100 = c.creep();
  }
  EXPECT_NEAR((at100 - at1) / 2.0, 0.02 * 100.0, 0.2);  // per decade, ±10 %
}

// Feed-forward: commanding compensate(target) and adding the model's own creep gives the target.
TEST(Creep, CompensationCancelsModelledCreep) {
  auto ff = CreepModel::make({.sample_rate_hz = 1000.0}).value();
  auto plant = ff;  // the same law on the plant side
  ff.reset(0.0);
  plant.reset(0.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double target = (i / 2000) % 2 ? 300.0 : -200.0;  // steps every 2 s
    const double h = ff.compensate(target);
    const double y = h + plant.creep();
    plant.step(h);
    worst = std::max(worst, std::abs(y - target));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Creep, RejectsBadParametersByName) {
  EXPECT_EQ(CreepModel::make({.gamma_per_decade = -0.1}).error().field, "gamma_per_decade");
  EXPECT_EQ(CreepModel::make({.t0_s = 0.0}).error().field, "t0_s");
  EXPECT_EQ(CreepModel::make({.horizon_s = 0.5}).error().field, "horizon_s");
  EXPECT_EQ(CreepModel::make({.sample_rate_hz = NAN}).error().field, "sample_rate_hz");
}

}  // namespace
}  // namespace spmscan
