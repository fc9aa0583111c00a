// test_creep_law.cpp: the sim's default creep is a power law, not the compensator's logarithm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "common/alloc_counter.hpp"
#include "sim/creep.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

// The default law's stated form: S(τ) = 1 + K·((τ/t0)^α − 1), K = γ/(α·ln 10) (sim:C1).
double stated(double tau) {
  const double a = 0.04, k = 0.015 / (a * std::log(10.0));
  return 1.0 + k * (std::pow(tau / 0.1, a) - 1.0);
}

TEST(SimCreepLaw, DefaultIsThePowerLaw) {
  const CreepConfig c;
  EXPECT_EQ(c.law, CreepLaw::kPower);
  EXPECT_DOUBLE_EQ(creep_law(c, 3.0), stated(3.0));
}

// The bank's step response follows the stated formula, and its log-log slope d ln(S − S0)/d ln τ
// is α, at several times over 0.01 … 100 s.
TEST(SimCreepLaw, StepResponseFollowsThePowerLaw) {
  const Creep k = Creep::make({}, 1e4).value();
  EXPECT_NEAR(k.step_response(0.1), 1.0, 1e-12) << "anchored at t0";
  double worst = 0.0;
  for (double tau : {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0}) {
    worst = std::max(worst, std::abs(k.step_response(tau) - stated(tau)));
  }
  std::printf("[measured] power-law creep bank: worst |S − formula| over 0.01…100 s: %.2e\n",
              worst);
  EXPECT_LT(worst, 2e-4);  // of a step; the creep itself grows 0.06 of a step over this range
  // S − S0 with S0 = 1 − K is K·(τ/t0)^α: its log-log slope is α.
  const double s0 = 1.0 - 0.015 / (0.04 * std::log(10.0));
  for (double tau : {0.03, 1.0, 30.0}) {
    const double slope =
        std::log((k.step_response(tau * 2.0) - s0) / (k.step_response(tau) - s0)) / std::log(2.0);
    EXPECT_NEAR(slope, 0.04, 0.003) << tau;
  }
  // The growth per decade grows with time: 1–2 % of a step per decade over the range.
  const double early = k.step_response(0.1) - k.step_response(0.01);
  const double late = k.step_response(100.0) - k.step_response(10.0);
  std::printf("[measured] creep per decade: 0.01–0.1 s %.4f, 10–100 s %.4f\n", early, late);
  EXPECT_NEAR(early, 0.01433, 5e-4);
  EXPECT_NEAR(late, 0.01889, 5e-4);
}

// Fails if the default reverts to a logarithmic bank: the best fit a + b·log10 τ over
// 0.01 … 100 s (least squares, log-spaced τ) leaves more than 1e-3 of a step (a log bank: ~1e-5).
double worst_deviation_from_log_fit(const Creep& k) {
  std::vector<double> x, y;
  for (double lt = -2.0; lt <= 2.0 + 1e-9; lt += 0.05) {
    x.push_back(lt);
    y.push_back(k.step_response(std::pow(10.0, lt)));
  }
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - a - b * x[i]));
  return worst;
}

TEST(SimCreepLaw, IsNotALogLaw) {
  const double power = worst_deviation_from_log_fit(Creep::make({}, 1e4).value());
  const double log =
      worst_deviation_from_log_fit(Creep::make({.law = CreepLaw::kLog}, 1e4).value());
  std::printf("[measured] deviation from the best log fit, 0.01…100 s: power %.2e, log bank %.2e\n",
              power, log);
  EXPECT_GT(power, 1e-3);
  EXPECT_LT(log, 1e-4);
}

// The piezo with its default creep: a step of the drive creeps as the power law, sample by sample.
TEST(SimCreepLaw, PiezoStepCreepsAsThePowerLaw) {
  PiezoConfig c;
  c.sample_rate_Hz = 1e4;
  c.drift.enabled = false;
  c.noise.enabled = false;
  SimPiezo s = SimPiezo::make(c).value();
  s.reset(-1);
  const double rest = s.step(-300.0);
  const double dh = 2.0 * 955.0;
  double at[4] = {};
  for (int i = 1; i <= 1000000; ++i) {
    const double y = s.step(300.0);
    if (i == 100) at[0] = y;      // 0.01 s
    if (i == 1000) at[1] = y;     // t0
    if (i == 100000) at[2] = y;   // 10 s
    if (i == 1000000) at[3] = y;  // 100 s
  }
  // The rest at −300 V carries its own settled creep; relative to it the step creeps as S.
  EXPECT_NEAR((at[1] - rest) / dh, 1.0, 2e-3);
  EXPECT_NEAR((at[3] - at[2]) / dh, stated(100.0) - stated(10.0), 3e-4);
  EXPECT_NEAR((at[1] - at[0]) / dh, stated(0.1) - stated(0.01), 3e-4);
}

TEST(SimCreepLaw, SteppingNeverAllocatesAndBadExponentIsNamed) {
  Creep k = Creep::make({}, 1e4).value();
  k.reset(0.0);
  const std::uint64_t before = test::total_allocations();
  double y = 0.0;
  for (int i = 0; i < 10000; ++i)
    y += k.step(i % 100 < 50 ? 1.0 : -1.0);
  EXPECT_EQ(test::total_allocations(), before);
  EXPECT_TRUE(std::isfinite(y));
  const auto e = Creep::make({.exponent = 0.7}, 1e4);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "exponent");
  EXPECT_EQ(e.error().allowed, "0.02 … 0.5");
  EXPECT_EQ(Creep::make({.exponent = NAN}, 1e4).error().field, "exponent");
  EXPECT_TRUE(Creep::make({.law = CreepLaw::kLog, .exponent = NAN}, 1e4).ok()) << "log ignores α";
  PiezoConfig c;
  c.creep.exponent = 0.01;
  EXPECT_EQ(SimPiezo::make(c).error().field, "creep.exponent");
}

}  // namespace
}  // namespace spmscan
