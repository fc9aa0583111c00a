// test_sim.cpp: the simulated piezo axis end to end — loop, calibration, creep, seeds, API.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "common/alloc_counter.hpp"
#include "model/loop.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

// The rate-independent part alone: no creep, no dynamics, no drift, no noise.
PiezoConfig quasi_static() {
  PiezoConfig c;
  c.creep.enabled = false;
  c.mechanics.order = 0;
  c.drift.enabled = false;
  c.noise.enabled = false;
  return c;
}

// Ramps the drive from the last value to `to` in `steps` samples; returns the last output.
double ramp(SimPiezo& s, double& v, double to, int steps, std::vector<double>* out = nullptr) {
  const double from = v;
  double y = s.true_displacement();
  for (int i = 1; i <= steps; ++i) {
    v = from + (to - from) * i / steps;
    y = s.step(v);
    if (out) out->push_back(y);
  }
  return y;
}

// H_y (1995:12) of a symmetric closed cycle: half the spread of y at zero drive over half the
// span, from a cycle −vp → +vp → −vp → +vp after negative saturation (the last two ramps).
struct Cycle {
  double half_span, hy;
};
Cycle measure_cycle(SimPiezo& s, double vp, int steps) {
  double v = -vp;
  s.reset(-1);
  s.step(v);
  ramp(s, v, vp, steps);
  ramp(s, v, 0.0, steps / 2);
  const double y_desc0 = s.true_displacement();
  const double lo = ramp(s, v, -vp, steps / 2);
  ramp(s, v, 0.0, steps / 2);
  const double y_asc0 = s.true_displacement();
  const double hi = ramp(s, v, vp, steps / 2);
  const double half = 0.5 * (hi - lo);
  return {half, 0.5 * (y_desc0 - y_asc0) / half};
}

TEST(SimPiezo, MajorLoopSpanAndHysteresisAsFig4a) {
  SimPiezo s = SimPiezo::make(quasi_static()).value();
  const Cycle c = measure_cycle(s, 300.0, 2000);
  EXPECT_NEAR(c.half_span, 955.0, 1e-9);
  EXPECT_NEAR(c.hy, 0.11, 0.02);
  // Against the published fit (1995 Table II: a = 32.6 V, bx = 300 V, by = 955 nm, m = 3, n = 1):
  // ⟨δ⟩ as spmscan reports it (2020:90), each point on its own branch.
  const Loop fit = Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value();
  double sum = 0.0;
  int count = 0;
  for (int branch : {-1, 1}) {
    s.reset(branch);
    for (int i = 1; i < 1000; ++i) {
      const auto pt = fit.at((branch < 0 ? -kPi / 2 : kPi / 2) + kPi * i / 1000);
      sum += std::abs(s.step(pt.x) - pt.y);
      ++count;
    }
  }
  const double delta = sum / count / (2.0 * 955.0);
  std::printf("[measured] major loop: half span %.6f nm, H_y %.2f %%, <δ> vs 1995 fit %.2f %%\n",
              c.half_span, 100.0 * c.hy, 100.0 * delta);
  EXPECT_LT(delta, 0.01);
}

// With every default on (creep, 1 kHz resonance, drift, noise) a slow cycle stays close.
TEST(SimPiezo, DefaultAxisAtOneHertzStaysCloseToFig4a) {
  PiezoConfig c;
  c.noise.enabled = false;  // H_y from single samples: noise would only blur the number
  SimPiezo s = SimPiezo::make(c).value();
  const Cycle cy = measure_cycle(s, 300.0, 100000);  // 1 s up, 1 s down at 100 kHz
  std::printf("[measured] default axis, 0.5 Hz cycle: half span %.1f nm, H_y %.2f %%\n",
              cy.half_span, 100.0 * cy.hy);
  EXPECT_NEAR(cy.half_span, 955.0, 0.03 * 955.0);
  EXPECT_NEAR(cy.hy, 0.11, 0.03);
}

TEST(SimPiezo, CalibrationScalesTheCycle) {
  const PiezoConfig c = calibrate(quasi_static(), 200.0, 600.0).value();
  SimPiezo s = SimPiezo::make(c).value();
  EXPECT_NEAR(measure_cycle(s, 200.0, 400).half_span, 600.0, 1e-9);
  // The defaults are calibrated already: ±300 V → ±955 nm.
  EXPECT_NEAR(calibrate(PiezoConfig{}, 300.0, 955.0).value().hysteresis.y_sat_nm, 955.0, 1e-9);
  EXPECT_EQ(calibrate(PiezoConfig{}, 0.0, 955.0).error().field, "v_peak_V");
  EXPECT_EQ(calibrate(PiezoConfig{}, 300.0, -1.0).error().field, "y_peak_nm");
}

// Under the logarithmic law, after a step of the drive the displacement grows by γ·Δh per
// decade over 1 … 100 s (the default power law: test_creep_law.cpp).
TEST(SimPiezo, CreepGrowsByGammaPerDecadeAfterAStep) {
  PiezoConfig c;
  c.sample_rate_Hz = 1e4;
  c.creep.law = CreepLaw::kLog;
  c.creep.gamma_per_decade = 0.015;
  c.drift.enabled = false;
  c.noise.enabled = false;
  SimPiezo s = SimPiezo::make(c).value();
  s.reset(-1);  // at rest at −300 V
  const double rest = s.step(-300.0);
  const double dh = 2.0 * 955.0;  // the hysteretic step from −300 V to +300 V
  double at_t0 = 0, at1 = 0, at10 = 0, at100 = 0;
  for (int i = 1; i <= 1000000; ++i) {
    const double y = s.step(300.0);
    if (i == 1000) at_t0 = y;
    if (i == 10000) at1 = y;
    if (i == 100000) at10 = y;
    if (i == 1000000) at100 = y;
  }
  const double d1 = (at10 - at1) / dh, d2 = (at100 - at10) / dh;
  std::printf("[measured] creep per decade: 1–10 s %.6f, 10–100 s %.6f (γ = 0.015)\n", d1, d2);
  // Tolerance 1 % of γ: the bank is good to 1e-3 of γ, the 1 kHz resonance has long settled.
  EXPECT_NEAR(d1, 0.015, 0.00015);
  EXPECT_NEAR(d2, 0.015, 0.00015);
  EXPECT_NEAR((at_t0 - rest) / dh, 1.0, 1e-3) << "the step response equals the step at t0";
}

// Lapshin's rule (1995 Fig. 2, eq. 6) makes a minor loop the major loop scaled onto its
// turning points; the Preisach sim does not obey it, by a measurable amount.
double distance_from_scaled_rule(double x_lo, double x_hi) {
  SimPiezo s = SimPiezo::make(quasi_static()).value();
  auto major_ascending = [&](double x) {
    s.reset(-1);
    return s.step(x);
  };
  SimPiezo m = SimPiezo::make(quasi_static()).value();
  m.step(x_hi);
  const double y_lo = m.step(x_lo);
  std::vector<double> xs, ys;
  for (int i = 1; i <= 200; ++i) {
    xs.push_back(x_lo + (x_hi - x_lo) * i / 200);
    ys.push_back(m.step(xs.back()));
  }
  const double y_hi = ys.back();
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double X = -300.0 + 600.0 * (xs[i] - x_lo) / (x_hi - x_lo);
    const double rule = y_lo + (y_hi - y_lo) * (major_ascending(X) + 955.0) / (2.0 * 955.0);
    worst = std::max(worst, std::abs(ys[i] - rule));
  }
  return worst / (y_hi - y_lo);
}

TEST(SimPiezo, MinorLoopsAreNotTheScaledMajorLoop) {
  EXPECT_LT(distance_from_scaled_rule(-300.0, 300.0), 1e-12) << "the metric is 0 on the rule";
  const double sym100 = distance_from_scaled_rule(-100.0, 100.0);
  const double sym200 = distance_from_scaled_rule(-200.0, 200.0);
  const double offset = distance_from_scaled_rule(0.0, 200.0);
  const double small = distance_from_scaled_rule(-30.0, 30.0);
  std::printf(
      "[measured] minor ascending branch vs Lapshin scaled-loop rule, max |Δy| / minor span: "
      "±30 V %.2f %%, ±100 V %.2f %%, ±200 V %.2f %%, 0…200 V %.2f %%\n",
      100.0 * small, 100.0 * sym100, 100.0 * sym200, 100.0 * offset);
  EXPECT_GT(sym100, 0.01);
  EXPECT_GT(small, 0.01);
  EXPECT_GT(offset, 0.01);
  // The same in the papers' terms: the scaled rule keeps H_y of every symmetric minor loop at
  // the major loop's; the Preisach sim's small loops are relatively slimmer (Rayleigh-like).
  SimPiezo s = SimPiezo::make(quasi_static()).value();
  const double major = measure_cycle(s, 300.0, 600).hy;
  const double minor100 = measure_cycle(s, 100.0, 200).hy;
  const double minor30 = measure_cycle(s, 30.0, 60).hy;
  std::printf("[measured] H_y of symmetric loops: ±300 V %.2f %%, ±100 V %.2f %%, ±30 V %.2f %%\n",
              100.0 * major, 100.0 * minor100, 100.0 * minor30);
  EXPECT_LT(minor100, major - 0.02);
  EXPECT_LT(minor30, minor100);
}

TEST(SimPiezo, DeterministicPerSeedAndDifferentAcrossSeeds) {
  PiezoConfig c;
  c.noise.sigma_nm = 0.2;
  PiezoConfig other = c;
  other.noise.seed = 2;
  SimPiezo a = SimPiezo::make(c).value(), b = SimPiezo::make(c).value();
  SimPiezo d = SimPiezo::make(other).value();
  double sensor_gap = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double v = 250.0 * std::sin(2.0 * kPi * i / 5000.0);
    ASSERT_EQ(a.step(v), b.step(v));
    ASSERT_EQ(a.sensor(), b.sensor());
    ASSERT_EQ(d.step(v), a.true_displacement()) << "noise never touches the true position";
    sensor_gap = std::max(sensor_gap, std::abs(d.sensor() - a.sensor()));
  }
  EXPECT_GT(sensor_gap, 0.2);
  // reset() restarts the sequence.
  const double first = [&] {
    a.reset(-1);
    a.step(0.0);
    return a.sensor();
  }();
  b.reset(-1);
  b.step(0.0);
  EXPECT_EQ(first, b.sensor());
}

TEST(SimPiezo, BlockAndSingleSampleAgreeBitForBit) {
  SimPiezo single = SimPiezo::make({}).value();
  SimPiezo block = single;
  std::vector<double> v(30000), t1(v.size()), s1(v.size()), t2(v.size()), s2(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = 280.0 * std::sin(0.001 * i) * std::cos(0.0073 * i);  // nested minor loops
  for (std::size_t i = 0; i < v.size(); ++i) {
    t1[i] = single.step(v[i]);
    s1[i] = single.sensor();
  }
  for (std::size_t i = 0, len = 1; i < v.size(); i += len, len = len * 3 % 701 + 1) {
    const std::size_t n = std::min(len, v.size() - i);
    ASSERT_EQ(block.step_block({v.data() + i, n}, {t2.data() + i, n}, {s2.data() + i, n}), n);
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_EQ(t1[i], t2[i]) << i;
    ASSERT_EQ(s1[i], s2[i]) << i;
  }
  // Mismatched spans: the shortest decides; an empty sensor span is skipped.
  std::vector<double> out(5);
  EXPECT_EQ(block.step_block({v.data(), 9}, out), 5u);
  EXPECT_EQ(block.step_block({v.data(), 9}, out, {s2.data(), 3}), 3u);
}

TEST(SimPiezo, SteppingNeverAllocates) {
  PiezoConfig c;
  c.hysteresis.max_turning_points = 8;  // the merging path too
  SimPiezo s = SimPiezo::make(c).value();
  std::vector<double> v(20000), t(v.size()), y(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = 290.0 * std::exp(-1e-4 * i) * std::sin(0.01 * i);  // decaying: deep nesting
  const std::uint64_t before = test::total_allocations();
  s.step_block(v, t, y);
  for (double x : v)
    s.step(x);
  const auto merges = s.hysteresis().merges();
  s.reset(0);
  s.step(NAN);
  const std::uint64_t after = test::total_allocations();
  EXPECT_EQ(after, before);
  EXPECT_GT(merges, 0u);
  EXPECT_TRUE(std::isfinite(s.true_displacement()));
}

TEST(SimPiezo, ValidationNamesTheFieldValueAndRange) {
  auto err = [](auto edit) {
    PiezoConfig c;
    edit(c);
    auto r = SimPiezo::make(c);
    EXPECT_FALSE(r.ok());
    return r.ok() ? ParamError{} : r.error();
  };
  const ParamError e = err([](PiezoConfig& c) { c.hysteresis.levels = 2000; });
  EXPECT_EQ(e.field, "hysteresis.levels");
  EXPECT_EQ(e.value, "2000");
  EXPECT_NE(e.allowed.find("1024"), std::string::npos);
  EXPECT_EQ(err([](PiezoConfig& c) { c.sample_rate_Hz = 0; }).field, "sample_rate_Hz");
  EXPECT_EQ(err([](PiezoConfig& c) { c.creep.gamma_per_decade = -0.01; }).field,
            "creep.gamma_per_decade");
  EXPECT_EQ(err([](PiezoConfig& c) { c.creep.min_time_s = 1e-6; }).field, "creep.min_time_s");
  EXPECT_EQ(err([](PiezoConfig& c) { c.mechanics.damping = NAN; }).field, "mechanics.damping");
  EXPECT_EQ(err([](PiezoConfig& c) { c.mechanics.order = 5; }).field, "mechanics.order");
  EXPECT_EQ(err([](PiezoConfig& c) { c.drift.rate_nm_per_s = INFINITY; }).field,
            "drift.rate_nm_per_s");
  EXPECT_EQ(err([](PiezoConfig& c) { c.noise.sigma_nm = -1; }).field, "noise.sigma_nm");
  const ParamError r = err([](PiezoConfig& c) { c.hysteresis.reversible_fraction = 1.5; });
  EXPECT_EQ(r.message(),
            "hysteresis.reversible_fraction = 1.5 is invalid: allowed 0 … 0.99 (the rest is "
            "carried by the relays, which need some weight)");
  EXPECT_TRUE(validate(PiezoConfig{}).ok());
}

}  // namespace
}  // namespace spmscan
