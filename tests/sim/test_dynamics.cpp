// test_dynamics.cpp: the creep bank, the mechanical response, drift and the noise generator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/creep.hpp"
#include "sim/disturbance.hpp"
#include "sim/mechanics.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

// The logarithmic law (the old default, still a choice): the bank's step response grows by γ per
// decade wherever the law is claimed to hold.
TEST(SimCreep, StepResponseGrowsByGammaPerDecade) {
  const CreepConfig c{.law = CreepLaw::kLog, .gamma_per_decade = 0.015};
  const Creep k = Creep::make(c, 1e5).value();
  EXPECT_EQ(k.modes(), 22);  // 1e-3 … 1e4 s, three per decade
  EXPECT_NEAR(k.step_response(c.t0_s), 1.0, 1e-12) << "anchored at t0";
  double worst = 0.0;
  for (double tau = 0.01; tau <= 1000.0; tau *= 1.07) {  // decades from 0.01 s up to 1e4 s
    const double per_decade = k.step_response(10.0 * tau) - k.step_response(tau);
    worst = std::max(worst, std::abs(per_decade / c.gamma_per_decade - 1.0));
  }
  std::printf("[measured] creep bank: worst relative error of γ per decade, 0.01…1e4 s: %.2e\n",
              worst);
  EXPECT_LT(worst, 5e-3) << "0.4 % expected: the refitted slow end";
  // Outside the bank the law stops: bounded at τ → 0 and saturated beyond the horizon.
  EXPECT_LT(k.step_response(0.0), 1.0 - 0.015 * 2.0);  // two decades of modes below t0…
  EXPECT_GT(k.step_response(0.0), 1.0 - 0.015 * 3.0);  // …and their end corrections
  EXPECT_NEAR(k.step_response(1e7), k.static_gain(), 1e-12);
  std::printf("[measured] creep bank: S(0) = %.4f, S(t0) = 1, static gain %.4f\n",
              k.step_response(0.0), k.static_gain());
}

// Any density of the bank keeps the law up to the horizon (the reshaped slow end).
TEST(SimCreep, EveryBankDensityHoldsTheLawToTheHorizon) {
  for (int mpd = 1; mpd <= 8; ++mpd) {
    for (double horizon : {10.0, 1e4, 1e6}) {
      const Creep k = Creep::make({.law = CreepLaw::kLog,
                                   .gamma_per_decade = 0.01,
                                   .horizon_s = horizon,
                                   .modes_per_decade = mpd},
                                  1e5)
                          .value();
      double worst = 0.0;
      for (double tau = 0.01; tau * 10.0 <= horizon * 1.0001; tau *= 1.1) {
        const double per_decade = k.step_response(10.0 * tau) - k.step_response(tau);
        worst = std::max(worst, std::abs(per_decade / 0.01 - 1.0));
      }
      EXPECT_LT(worst, mpd == 1 ? 0.025 : 0.005) << mpd << " per decade, horizon " << horizon;
    }
  }
}

// The recursion reproduces the closed-form step response sample by sample.
TEST(SimCreep, RecursionMatchesStepResponse) {
  const double rate = 1e4;
  Creep k = Creep::make({.gamma_per_decade = 0.02}, rate).value();
  k.reset(0.0);
  for (int i = 0; i <= 200000; ++i) {
    const double y = k.step(1.0);
    if (i % 997 == 0) {
      ASSERT_NEAR(y, k.step_response(i / rate), 1e-12) << i;
    }
  }
}

TEST(SimCreep, DisabledIsIdentityAndBadFieldsAreNamed) {
  Creep k = Creep::make({.enabled = false}, 1e5).value();
  EXPECT_EQ(k.step(12.5), 12.5);
  EXPECT_EQ(k.static_gain(), 1.0);
  EXPECT_EQ(Creep::make({.gamma_per_decade = 0.5}, 1e5).error().field, "gamma_per_decade");
  EXPECT_EQ(Creep::make({.min_time_s = 1.0}, 1e5).error().field, "min_time_s");
  EXPECT_EQ(Creep::make({.horizon_s = 0.5}, 1e5).error().field, "horizon_s");
  const auto e = Creep::make({.min_time_s = 1e-7, .horizon_s = 1e7, .modes_per_decade = 8}, 1e5);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().field, "modes_per_decade");
  EXPECT_NE(e.error().reason.find("113"), std::string::npos) << e.error().message();
}

double second_order_step(double zeta, double w, double t) {
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * w * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

// Exact ZOH: at the sample instants the discrete step response is the continuous one.
TEST(SimMechanics, StepResponseIsExactAtSamples) {
  const double rate = 1e5, f = 1000.0, zeta = 0.2, w = 2.0 * kPi * f;
  Mechanics m = Mechanics::make({.order = 2, .frequency_Hz = f, .damping = zeta}, rate).value();
  m.reset(0.0);
  double peak = 0.0;
  int peak_at = 0, t10 = -1, t90 = -1;
  for (int i = 0; i < 2000; ++i) {
    const double x = m.step(1.0);
    const double t = (i + 1) / rate;  // the position at the end of the held sample
    ASSERT_NEAR(x, second_order_step(zeta, w, t), 1e-10) << i;
    if (x > peak) peak = x, peak_at = i + 1;
    if (t10 < 0 && x >= 0.1) t10 = i + 1;
    if (t90 < 0 && x >= 0.9) t90 = i + 1;
  }
  const double overshoot = std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double peak_time = kPi / (w * std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(peak - 1.0, overshoot, 1e-3);
  EXPECT_NEAR(peak_at / rate, peak_time, 1.0 / rate);
  std::printf(
      "[measured] mechanics f_n = 1 kHz, ζ = 0.2: 10–90 %% rise %.1f µs, overshoot %.1f %%\n",
      (t90 - t10) / rate * 1e6, 100.0 * (peak - 1.0));
}

// Steady-state gain of a sine: |H(j·2πf)| per order, so the bandwidth is as configured.
double sine_gain(const MechanicsConfig& c, double rate, double f) {
  Mechanics m = Mechanics::make(c, rate).value();
  m.reset(0.0);
  const int settle = static_cast<int>(rate * 60.0 / f), measure = static_cast<int>(rate * 10.0 / f);
  double amp = 0.0;
  for (int i = 0; i < settle + measure; ++i) {
    const double x = m.step(std::sin(2.0 * kPi * f * (i + 0.5) / rate));
    if (i >= settle) amp = std::max(amp, std::abs(x));
  }
  return amp;
}

TEST(SimMechanics, BandwidthAsConfigured) {
  const double rate = 1e5;
  // Order 1: −3 dB at the corner.
  EXPECT_NEAR(sine_gain({.order = 1, .frequency_Hz = 1000.0}, rate, 1000.0), 1.0 / std::sqrt(2.0),
              0.01);
  // Order 2: |H(jω_n)| = 1/(2ζ); ζ = 1/√2 makes f_n the −3 dB bandwidth.
  EXPECT_NEAR(sine_gain({.order = 2, .frequency_Hz = 1000.0, .damping = 0.2}, rate, 1000.0), 2.5,
              0.03);
  EXPECT_NEAR(
      sine_gain({.order = 2, .frequency_Hz = 1000.0, .damping = std::sqrt(0.5)}, rate, 1000.0),
      1.0 / std::sqrt(2.0), 0.01);
  EXPECT_NEAR(sine_gain({.order = 2, .frequency_Hz = 1000.0, .damping = 0.2}, rate, 50.0), 1.0,
              0.01);
  // Order 0 passes the input through.
  EXPECT_NEAR(sine_gain({.order = 0}, rate, 1000.0), 1.0, 1e-3);
}

// Stable however coarse the sampling: a lightly damped resonance at the sample rate itself.
TEST(SimMechanics, StableAtAnySampleRate) {
  Mechanics m =
      Mechanics::make({.order = 2, .frequency_Hz = 1000.0, .damping = 0.01}, 1000.0).value();
  m.reset(0.0);
  double x = 0.0, worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    x = m.step(1.0);
    worst = std::max(worst, std::abs(x));
  }
  EXPECT_LT(worst, 2.0);
  EXPECT_NEAR(x, 1.0, 1e-6);
  EXPECT_EQ(Mechanics::make({.order = 3}, 1e5).error().field, "order");
  EXPECT_EQ(Mechanics::make({.damping = 0.0}, 1e5).error().field, "damping");
  EXPECT_EQ(Mechanics::make({.frequency_Hz = -1.0}, 1e5).error().field, "frequency_Hz");
}

TEST(SimDrift, RateAndThermalState) {
  const double rate = 1000.0;
  Drift d({.rate_nm_per_s = 0.2, .thermal_nm = 5.0, .thermal_tau_s = 20.0}, rate);
  double x = 0.0;
  for (int i = 0; i < 20000; ++i)
    x = d.step();
  EXPECT_NEAR(x, 0.2 * 20.0 + 5.0 * (1.0 - std::exp(-1.0)), 1e-9);
  d.reset();
  EXPECT_EQ(d.offset(), 0.0);
  Drift off({.enabled = false, .rate_nm_per_s = 1.0, .thermal_nm = 1.0}, rate);
  EXPECT_EQ(off.step(), 0.0);
  EXPECT_EQ(validate(DriftConfig{.thermal_tau_s = 0.0}, "drift.").error().field,
            "drift.thermal_tau_s");
}

TEST(SimNoise, CounterNormalIsStandardAndSeeded) {
  const CounterNormal g(7), same(7), other(8);
  const int n = 200000;
  double sum = 0.0, sq = 0.0, cross = 0.0, lag = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = g(static_cast<std::uint64_t>(i));
    ASSERT_EQ(x, same(static_cast<std::uint64_t>(i)));
    sum += x;
    sq += x * x;
    cross += x * other(static_cast<std::uint64_t>(i));
    lag += x * g(static_cast<std::uint64_t>(i + 1));
  }
  // Bounds of about 4 standard errors (1/√n ≈ 0.0022; the variance's is √2 times that).
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.013);
  EXPECT_NEAR(cross / n, 0.0, 0.01) << "seeds 7 and 8 must be independent";
  EXPECT_NEAR(lag / n, 0.0, 0.01) << "the cos/sin pair of one draw must be uncorrelated";
}

}  // namespace
}  // namespace spmscan
