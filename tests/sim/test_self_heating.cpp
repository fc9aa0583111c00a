// test_self_heating.cpp: the sim's self-heating — loss from the traversed loop, the two-node
// network's steady state, the expansion's sign, and the sensor's bandwidth and offset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/alloc_counter.hpp"
#include "sim/piezo.hpp"
#include "sim/self_heating.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

// A fast network (τ of a second or two) so that steady state comes within a minute.
SelfHeatingConfig fast_network() {
  return {.enabled = true,
          .joule_per_nm_V = 1e-6,
          .tube_heat_capacity_J_per_K = 0.1,
          .tube_to_housing_W_per_K = 0.1,
          .housing_heat_capacity_J_per_K = 1.0,
          .housing_to_ambient_W_per_K = 0.5,
          .tube_nm_per_K = 10.0,
          .housing_nm_per_K = -4.0};
}

TEST(SimSelfHeating, ConstantDriveGivesNoHeat) {
  SelfHeating s = SelfHeating::make(fast_network(), 1e3, 3.0).value();
  s.reset(120.0, 400.0);
  for (int i = 0; i < 5000; ++i)
    EXPECT_EQ(s.step(120.0, 400.0), 0.0);
  EXPECT_EQ(s.power_W(), 0.0);
  EXPECT_EQ(s.tube_K(), 0.0);
  // A reversible sweep on the linear part (h = g·V) heats nothing either: an exact differential.
  s.reset(0.0, 0.0);
  for (int i = 0; i < 5000; ++i) {
    const double v = 200.0 * std::sin(2 * kPi * i / 1000.0);
    s.step(v, 3.0 * v);
  }
  EXPECT_NEAR(s.energy_J(), 0.0, 1e-12);  // a ±300 V loop loses ~0.1 J here
}

// Mean temperatures at steady state: T₂ = P̄/G₂, T₁ = P̄·(1/G₁₂ + 1/G₂), P̄ = κ·area·f, for an
// elliptic loop V = V̂ sin θ, h = g·V − Ĥ cos θ of area π·V̂·Ĥ, at two rates and two areas.
TEST(SimSelfHeating, SteadyRiseIsProportionalToLoopAreaTimesRate) {
  const SelfHeatingConfig c = fast_network();
  const double rate = 1e3, g = 3.0;
  for (double f : {2.0, 4.0}) {
    for (double hh : {50.0, 100.0}) {
      SelfHeating s = SelfHeating::make(c, rate, g).value();
      s.reset(0.0, -hh);
      double t1 = 0, t2 = 0, x = 0;
      int n = 0;
      for (int i = 1; i <= static_cast<int>(60 * rate); ++i) {
        const double th = 2 * kPi * f * i / rate, v = 100.0 * std::sin(th);
        s.step(v, g * v - hh * std::cos(th));
        if (i > 50 * rate) {
          t1 += s.tube_K();
          t2 += s.housing_K();
          x += s.expansion();
          ++n;
        }
      }
      const double p = c.joule_per_nm_V * kPi * 100.0 * hh * f;
      const double want2 = p / c.housing_to_ambient_W_per_K;
      const double want1 = p / c.tube_to_housing_W_per_K + want2;
      std::printf("[measured] f %.0f Hz, area %.0f nm·V: T1 %.5f K (want %.5f), T2 %.5f (%.5f)\n",
                  f, kPi * 100 * hh, t1 / n, want1, t2 / n, want2);
      EXPECT_NEAR(t1 / n, want1, 0.01 * want1);
      EXPECT_NEAR(t2 / n, want2, 0.01 * want2);
      EXPECT_NEAR(x / n, 10.0 * want1 - 4.0 * want2, 0.01 * (10.0 * want1));
    }
  }
}

// The sim's own loop heats it: its true displacement is the unheated one plus the expansion,
// whose sign follows tube_nm_per_K; a full-range 2 Hz cycle loses about its loop area per cycle.
TEST(SimSelfHeating, PiezoExpandsWithTheSignOfItsCoefficients) {
  for (double sign : {1.0, -1.0}) {
    PiezoConfig c;
    c.sample_rate_Hz = 1e4;
    c.creep.enabled = false;
    c.drift.enabled = false;
    c.noise.enabled = false;
    PiezoConfig hot = c;
    hot.self_heating = fast_network();
    hot.self_heating.tube_nm_per_K *= sign;
    hot.self_heating.housing_nm_per_K = 0.0;
    SimPiezo a = SimPiezo::make(c).value(), b = SimPiezo::make(hot).value();
    a.reset(0);
    b.reset(0);
    const std::uint64_t before = test::total_allocations();
    for (int i = 0; i < 100000; ++i) {  // 10 s of 2 Hz full-range cycles
      const double v = 300.0 * std::sin(2 * kPi * 2.0 * i / 1e4);
      const double ya = a.step(v), yb = b.step(v);
      ASSERT_NEAR(yb - ya, b.heating().expansion(), 1e-9) << i;
    }
    EXPECT_EQ(test::total_allocations(), before);
    EXPECT_GT(sign * b.heating().expansion(), 0.0);
    EXPECT_GT(b.heating().tube_K(), 0.0);
    const double per_cycle = b.heating().energy_J() / 20.0 / hot.self_heating.joule_per_nm_V;
    std::printf(
        "[measured] sim loop ±300 V: loss %.0f nm·V per cycle (≈ loop area), "
        "tube %.4f K\n",
        per_cycle, b.heating().tube_K());
    EXPECT_GT(per_cycle, 0.5 * 0.11 * 1910 * 600);  // H_y ≈ 11 %: area ≈ 0.7·H_y·span·ΔV
    EXPECT_LT(per_cycle, 1.0 * 0.11 * 1910 * 600);
  }
}

// The defaults: a few nm over minutes of continuous full-range scanning at 2 lines per second.
TEST(SimSelfHeating, DefaultsMoveATubeScannerByAFewNanometres) {
  PiezoConfig c;
  c.sample_rate_Hz = 2e3;
  c.creep.enabled = false;
  c.drift.enabled = false;
  c.noise.enabled = false;
  c.mechanics.order = 0;
  c.self_heating.enabled = true;
  SimPiezo s = SimPiezo::make(c).value();
  s.reset(0);
  double at60 = 0;
  for (int i = 1; i <= 300 * 2000; ++i) {  // five minutes
    s.step(300.0 * std::sin(2 * kPi * 2.0 * i / 2e3));
    if (i == 60 * 2000) at60 = s.heating().expansion();
  }
  const double at300 = s.heating().expansion();
  std::printf(
      "[measured] default self-heating: %.2f nm after 1 min, %.2f nm after 5 min "
      "(tube %.4f K, housing %.4f K)\n",
      at60, at300, s.heating().tube_K(), s.heating().housing_K());
  EXPECT_GT(at300, 1.0);
  EXPECT_LT(at300, 10.0);
  EXPECT_GT(at300, at60);
}

TEST(SimSelfHeating, BadFieldsAreNamed) {
  PiezoConfig c;
  c.self_heating.tube_to_housing_W_per_K = 0.0;
  EXPECT_EQ(SimPiezo::make(c).error().field, "self_heating.tube_to_housing_W_per_K");
  c = {};
  c.self_heating.joule_per_nm_V = NAN;
  EXPECT_EQ(SimPiezo::make(c).error().field, "self_heating.joule_per_nm_V");
  c = {};
  c.self_heating.housing_nm_per_K = -2e6;
  const ParamError e = SimPiezo::make(c).error();
  EXPECT_EQ(e.field, "self_heating.housing_nm_per_K");
  EXPECT_EQ(e.allowed, "−1e6 … 1e6 nm/K");
  c = {};
  c.noise.bandwidth_Hz = 0.01;
  EXPECT_EQ(SimPiezo::make(c).error().field, "noise.bandwidth_Hz");
  c = {};
  c.noise.offset_nm = 1e7;
  EXPECT_EQ(SimPiezo::make(c).error().field, "noise.offset_nm");
}

// The sensor carries an offset and a first-order bandwidth: a step reaches 1 − 1/e of its
// height after 1/(2π·f_c), and the reading settles at true + offset.
TEST(SimSensor, HasBandwidthAndOffset) {
  PiezoConfig c;
  c.sample_rate_Hz = 1e5;
  c.creep.enabled = false;
  c.drift.enabled = false;
  c.mechanics.order = 0;
  c.noise = {.enabled = true, .sigma_nm = 0.0, .bandwidth_Hz = 100.0, .offset_nm = 2.5};
  SimPiezo s = SimPiezo::make(c).value();
  s.reset(-1);
  const double lo = s.true_displacement();
  EXPECT_DOUBLE_EQ(s.sensor(), lo + 2.5) << "at rest the sensor has settled";
  const int tau = static_cast<int>(1e5 / (2 * kPi * 100.0));
  for (int i = 0; i < tau; ++i)
    s.step(300.0);
  const double hi = s.true_displacement();
  EXPECT_NEAR((s.sensor() - 2.5 - lo) / (hi - lo), 1.0 - std::exp(-1.0), 0.01);
  for (int i = 0; i < 20 * tau; ++i)
    s.step(300.0);
  EXPECT_NEAR(s.sensor(), s.true_displacement() + 2.5, 1e-5);
}

}  // namespace
}  // namespace spmscan
