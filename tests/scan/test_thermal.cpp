// test_thermal.cpp: the 1995 self-heating estimate — power, exact first-order step, Δl = β·l·ΔT.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "model/properties.hpp"
#include "scan/thermal.hpp"

namespace spmscan {
namespace {

ThermalAxisConfig axis(double j, double r, double tau, double beta, double l, int dir = 1) {
  return {.joule_per_v_nm = j,
          .resistance_k_per_w = r,
          .time_constant_s = tau,
          .beta_per_k = beta,
          .length_m = l,
          .direction = dir};
}

// The fast axis of a 1995 Fig. 4 scanner (Leaf 32.6 V; 300 V; 955 nm; m = 3; n = 1): its loop's
// area (2020:82) run at 10 Hz with 1e-8 J/(V·nm) heats by S·f·k.
TEST(Thermal, PowerIsAreaTimesRateTimesConversion) {
  EXPECT_DOUBLE_EQ(hysteresis_power_w(2.0e4, 5.0, 1e-8), 1e-3);
  EXPECT_EQ(hysteresis_power_w(2.0e4, 0.0, 1e-8), 0.0);  // not scanning: no heat
  LoopParams p;
  p.a = 32.6;
  p.bx = 300.0;
  p.by = 955.0;
  p.m = 3;
  p.n = 1;
  const auto area = area_closed(p);
  ASSERT_TRUE(area.has_value());
  EXPECT_NEAR(area->value, std::numbers::pi * 32.6 * 955.0 * 3.0 / 4.0, 1e-6);
  EXPECT_NEAR(hysteresis_power_w(area->value, 10.0, 1e-8), area->value * 1e-7, 1e-15);
}

// Constant heating: ΔT rises as R·P·(1 − e^(−t/τ)) and Δl reaches β·l·R·P.
TEST(Thermal, StepResponseReachesBetaLDeltaTWithTheTimeConstant) {
  const double r_th = 5.0, tau = 30.0, beta = 4e-6, len = 0.02;
  ThermalConfig c;
  c.ambient_k = 295.0;
  c.x = axis(1e-8, r_th, tau, beta, len, +1);
  c.y = axis(1e-8, r_th, tau, beta, len, -1);
  ThermalModel m = ThermalModel::make(c).value();
  EXPECT_EQ(m.x().temperature_k, 295.0);
  const LoopHeat heat{.area_v_nm = 2.0e5, .cycle_rate_hz = 10.0};  // 20 mW → ΔT∞ = 0.1 K
  const double dt = 0.01;
  for (int i = 0; i < 3000; ++i)  // t = τ
    m.step(heat, heat, dt);
  EXPECT_NEAR(m.x().power_w, 0.02, 1e-15);
  EXPECT_NEAR(m.x().delta_k, 0.1 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(m.x().temperature_k, 295.0 + m.x().delta_k, 1e-12);
  for (int i = 0; i < 57000; ++i)  // t = 20 τ
    m.step(heat, heat, dt);
  const double dl_nm = beta * len * 0.1 * 1e9;  // β·l·ΔT (1995:46) = 8 nm
  EXPECT_NEAR(m.x().delta_k, 0.1, 1e-9);
  EXPECT_NEAR(m.x().expansion_nm, dl_nm, 1e-7);
  EXPECT_NEAR(m.y().expansion_nm, -dl_nm, 1e-7);  // a manipulator mounted the other way
  // The compensating offset moves the window against the expansion.
  EXPECT_NEAR(m.offset().x, -dl_nm, 1e-7);
  EXPECT_NEAR(m.offset().y, dl_nm, 1e-7);
}

// Cooling once the scan stops follows the same time constant.
TEST(Thermal, CoolsWithTheSameTimeConstant) {
  ThermalConfig c;
  c.x = axis(1e-8, 2.0, 12.0, 1e-5, 0.01);
  ThermalModel m = ThermalModel::make(c).value();
  m.step({.area_v_nm = 1e5, .cycle_rate_hz = 20.0}, {}, 1e4);  // steady: 20 mW · 2 K/W
  EXPECT_NEAR(m.x().delta_k, 0.04, 1e-15);
  m.step({}, {}, 12.0);
  EXPECT_NEAR(m.x().delta_k, 0.04 * std::exp(-1.0), 1e-15);
  EXPECT_EQ(m.x().power_w, 0.0);
  EXPECT_EQ(m.y().delta_k, 0.0);  // y had no heat
}

// The exponential discretization is exact: how time is split does not change the result
// (an explicit Euler step would drift by ~dt/τ).
TEST(Thermal, StepsAreExactWhateverTheirLength) {
  ThermalConfig c;
  c.x = axis(1e-8, 3.0, 7.0, 5e-6, 0.03);
  c.y = axis(2e-8, 1.0, 50.0, 5e-6, 0.03);
  const LoopHeat hx{.area_v_nm = 5e4, .cycle_rate_hz = 8.0};
  const LoopHeat hy{.area_v_nm = 5e4, .cycle_rate_hz = 0.05};
  ThermalModel one = ThermalModel::make(c).value();
  ThermalModel many = one;
  one.step(hx, hy, 20.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.0, 0.2);
  double t = 0.0;
  while (t < 20.0) {
    const double dt = std::min(uni(rng), 20.0 - t);
    many.step(hx, hy, dt);
    t += dt;
  }
  EXPECT_NEAR(many.x().delta_k, one.x().delta_k, 1e-13);
  EXPECT_NEAR(many.y().delta_k, one.y().delta_k, 1e-13);
  const double exact = 3.0 * 4e-3 * (1.0 - std::exp(-20.0 / 7.0));
  EXPECT_NEAR(one.x().delta_k, exact, 1e-15);
}

TEST(Thermal, IgnoresEmptyStepsAndNonPhysicalPower) {
  ThermalConfig c;
  c.x = axis(1e-8, 3.0, 7.0, 5e-6, 0.03);
  ThermalModel m = ThermalModel::make(c).value();
  const LoopHeat heat{.area_v_nm = 5e4, .cycle_rate_hz = 8.0};
  m.step(heat, {}, 0.0);
  m.step(heat, {}, -1.0);
  m.step(heat, {}, NAN);
  EXPECT_EQ(m.x().delta_k, 0.0);
  m.step({.area_v_nm = NAN, .cycle_rate_hz = 1.0}, {.area_v_nm = -5.0, .cycle_rate_hz = 1.0}, 1.0);
  EXPECT_EQ(m.x().power_w, 0.0);
  EXPECT_EQ(m.y().power_w, 0.0);
  EXPECT_EQ(m.x().delta_k, 0.0);
}

TEST(Thermal, ValidationNamesTheField) {
  struct Case {
    void (*mutate)(ThermalConfig&);
    const char* field;
  };
  const Case cases[] = {
      {[](ThermalConfig& c) { c.ambient_k = 20.0 - 293.15; }, "ambient_k"},
      {[](ThermalConfig& c) { c.x.joule_per_v_nm = -1e-9; }, "x.joule_per_v_nm"},
      {[](ThermalConfig& c) { c.y.resistance_k_per_w = NAN; }, "y.resistance_k_per_w"},
      {[](ThermalConfig& c) { c.x.time_constant_s = 0.0; }, "x.time_constant_s"},
      {[](ThermalConfig& c) { c.y.beta_per_k = 4.0; }, "y.beta_per_k"},  // ppm/K, not 1/K
      {[](ThermalConfig& c) { c.x.length_m = 20.0; }, "x.length_m"},     // mm, not m
      {[](ThermalConfig& c) { c.y.direction = 0; }, "y.direction"},
  };
  for (const Case& k : cases) {
    ThermalConfig c;
    k.mutate(c);
    const auto r = ThermalModel::make(c);
    ASSERT_FALSE(r.ok()) << k.field;
    EXPECT_EQ(r.error().field, k.field);
    EXPECT_FALSE(r.error().value.empty());
    EXPECT_FALSE(r.error().allowed.empty());
  }
  EXPECT_TRUE(ThermalModel::make(ThermalConfig{}).ok());
}

}  // namespace
}  // namespace spmscan
