// test_creep_model.cpp: CreepModel from an explicit bank of modes, beside the log law.
#include <gtest/gtest.h>

#include <cmath>

#include "hce/creep.hpp"

namespace spmscan {
namespace {

CreepParams two_modes() {
  CreepParams p;
  p.law = CreepModelLaw::kModes;
  p.modes = 2;
  p.tau_s[0] = 0.1;
  p.tau_s[1] = 10.0;
  p.weight[0] = 0.02;
  p.weight[1] = 0.05;
  p.sample_rate_hz = 1000.0;
  return p;
}

// A step of the explicit bank follows Σ w_k·(1 − e^{−τ/τ_k}) sample by sample.
TEST(CreepModes, StepFollowsTheModes) {
  auto c = CreepModel::make(two_modes());
  ASSERT_TRUE(c.ok()) << c.error().message();
  CreepModel m = c.value();
  EXPECT_EQ(m.law(), CreepModelLaw::kModes);
  EXPECT_EQ(m.modes(), 2);
  m.reset(0.0);
  for (int i = 1; i <= 5000; ++i) {
    m.step(100.0);
    if (i % 1000 == 0) {
      const double t = i / 1000.0;
      const double want =
          100.0 * (0.02 * (1 - std::exp(-t / 0.1)) + 0.05 * (1 - std::exp(-t / 10.0)));
      EXPECT_NEAR(m.creep(), want, 0.01 * want) << "t = " << t;
    }
  }
  EXPECT_NEAR(m.step_creep(1e9), 0.07, 1e-12);
}

TEST(CreepModes, CompensationCancelsModelledCreep) {
  CreepModel ff = CreepModel::make(two_modes()).value();
  CreepModel plant = ff;
  ff.reset(0.0);
  plant.reset(0.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double target = (i / 2000) % 2 ? 300.0 : -200.0;
    const double h = ff.compensate(target);
    worst = std::max(worst, std::abs(h + plant.creep() - target));
    plant.step(h);
  }
  EXPECT_LT(worst, 1e-9);
}

// The log law as before: step_creep is γ times log_law.
TEST(CreepModes, LogLawStillALogBank) {
  CreepModel m = CreepModel::make({.gamma_per_decade = 0.02}).value();
  EXPECT_EQ(m.law(), CreepModelLaw::kLog);
  EXPECT_NEAR(m.step_creep(10.0), 0.02 * m.log_law(10.0), 1e-15);
  EXPECT_NEAR(m.log_law(10.0), std::log10(1.0 + 10.0 / 0.1), 0.08);
  EXPECT_STREQ(creep_law_name(CreepModelLaw::kModes), "modes");
}

TEST(CreepModes, RejectsBadModesByName) {
  CreepParams p = two_modes();
  p.modes = 0;
  EXPECT_EQ(CreepModel::make(p).error().field, "modes");
  p.modes = kMaxCreepModes + 1;
  EXPECT_EQ(CreepModel::make(p).error().field, "modes");
  p = two_modes();
  p.tau_s[1] = 0.0;
  auto e = CreepModel::make(p);
  EXPECT_EQ(e.error().field, "tau_s[1]");
  EXPECT_EQ(e.error().value, "0");
  p = two_modes();
  p.weight[0] = -0.1;
  EXPECT_EQ(CreepModel::make(p).error().field, "weight[0]");
  p = two_modes();
  p.weight[0] = p.weight[1] = 1.0;
  p.modes = 3;
  p.tau_s[2] = 1.0;
  p.weight[2] = 0.5;
  EXPECT_EQ(CreepModel::make(p).error().field, "weight");
  p = two_modes();
  p.law = static_cast<CreepModelLaw>(7);
  EXPECT_EQ(CreepModel::make(p).error().field, "law");
  p = two_modes();
  p.sample_rate_hz = NAN;
  EXPECT_EQ(CreepModel::make(p).error().field, "sample_rate_hz");
  // The log law's fields are not checked for the explicit bank.
  p = two_modes();
  p.t0_s = 0.0;
  EXPECT_TRUE(CreepModel::make(p).ok());
}

}  // namespace
}  // namespace spmscan
