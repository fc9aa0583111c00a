// test_play.cpp: the play (backlash) bank — parallelogram, Prandtl–Ishlinskii loop, memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/alloc_counter.hpp"
#include "sim/piezo.hpp"
#include "sim/play.hpp"

namespace spmscan {
namespace {

constexpr double kVsat = 300.0;

// A Prandtl–Ishlinskii bank with a linear part (r = 0) and four plays of rising threshold.
const PlayConfig kBank{{0.0, 20.0, 50.0, 90.0, 140.0}, {0.5, 0.8, 0.6, 0.4, 0.3}};

// The initial loading curve φ(v) = Σ w_i·(v − r_i)₊ of a bank from the demagnetized state.
double phi(const PlayConfig& c, double v) {
  double y = 0.0;
  for (std::size_t i = 0; i < c.thresholds_V.size(); ++i)
    y += c.weights_nm_per_V[i] * std::max(v - c.thresholds_V[i], 0.0);
  return y;
}

// Steps the bank from its input to `to` in increments of about dv; calls f(v, y) per sample.
template <class F>
void ramp(PlayBank& b, double to, double dv, F f) {
  const double from = b.input();
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(to - from) / dv)));
  for (int i = 1; i <= n; ++i) {
    const double v = i == n ? to : from + (to - from) * i / n;
    f(v, b.step(v));
  }
}
void ramp(PlayBank& b, double to, double dv = 1.0) {
  ramp(b, to, dv, [](double, double) {});
}

TEST(PlayOperator, TriangleTracesAParallelogramOfWidthTwoR) {
  const double r = 40.0, w = 2.0, A = 250.0;
  PlayBank b = PlayBank::make({{r}, {w}}, kVsat).value();
  EXPECT_EQ(b.output(), w * (-kVsat + r));  // reset(−1): at the far edge of the dead band
  ramp(b, A);
  ramp(b, -A);
  // Three cycles of a triangle between ±A, sampled at a step that does not divide 2r.
  double turn = -A;
  int flat = 0, sloped = 0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (double to : {A, -A}) {
      const bool up = to > turn;
      ramp(b, to, 0.7, [&](double v, double y) {
        // Rising: flat at the bottom edge for 2r, then the side y = w·(v − r); falling mirrored.
        const double z = up ? std::max(v - r, turn + r) : std::min(v + r, turn - r);
        ASSERT_EQ(y, w * z) << "v = " << v;
        const bool on_side = up ? v - r > turn + r : v + r < turn - r;
        (on_side ? sloped : flat)++;
      });
      turn = to;
    }
  }
  EXPECT_GT(flat, 0);
  EXPECT_GT(sloped, flat);
  // The corners: the width at any height between the flats is v_rising − v_falling = 2r.
  b.step(A);
  EXPECT_EQ(b.step(A - 2 * r), w * (A - r));
  EXPECT_EQ(b.step(-A), w * (-A + r));
  EXPECT_EQ(b.step(-A + 2 * r), w * (-A + r));
  EXPECT_EQ(b.step(A), w * (A - r));
}

TEST(PlayBank, LoopIsThePrandtlIshlinskiiLoopOfItsInitialLoadingCurve) {
  PlayBank b = PlayBank::make(kBank, kVsat).value();
  b.reset(0);
  EXPECT_EQ(b.output(), 0.0);
  const double A = 250.0;
  double worst = 0.0;
  auto near = [&worst](double y, double expected) {
    worst = std::max(worst, std::abs(y - expected));
  };
  // Initial loading from the virgin state, then Masing branches of the major loop.
  ramp(b, A, 0.9, [&](double v, double y) { near(y, phi(kBank, v)); });
  const double top = b.output();
  EXPECT_NEAR(top, phi(kBank, A), 1e-9);
  ramp(b, -A, 0.9, [&](double v, double y) { near(y, top - 2 * phi(kBank, (A - v) / 2)); });
  const double bottom = b.output();
  EXPECT_NEAR(bottom, -top, 1e-9);  // the loop of a symmetric drive is symmetric
  ramp(b, A, 0.9, [&](double v, double y) { near(y, bottom + 2 * phi(kBank, (v + A) / 2)); });
  EXPECT_NEAR(b.output(), top, 1e-9);
  EXPECT_LT(worst, 1e-9);
}

TEST(PlayBank, MinorLoopsCloseAndAreCongruentWhateverTheHistory) {
  const double v1 = 100.0, v2 = 20.0;
  // Two histories reaching v1 rising: straight from −250, and after a larger inner loop.
  std::vector<std::vector<double>> paths = {{-250.0, v1}, {-250.0, 200.0, -50.0, v1}};
  std::vector<std::vector<double>> shapes;
  std::vector<double> at_v1;
  for (const auto& path : paths) {
    PlayBank b = PlayBank::make(kBank, kVsat).value();
    for (double to : path)
      ramp(b, to);
    const double y1 = b.output();
    at_v1.push_back(y1);
    std::vector<double> shape;
    ramp(b, v2, 1.0, [&](double v, double y) {
      shape.push_back(y - y1);
      EXPECT_NEAR(y - y1, -2 * phi(kBank, (v1 - v) / 2), 1e-9);
    });
    ramp(b, v1, 1.0, [&](double, double y) { shape.push_back(y - y1); });
    EXPECT_EQ(b.output(), y1);  // return-point memory: the minor loop closes exactly
    shapes.push_back(shape);
  }
  EXPECT_GT(std::abs(at_v1[1] - at_v1[0]), 1.0);  // different places …
  ASSERT_EQ(shapes[0].size(), shapes[1].size());
  for (std::size_t i = 0; i < shapes[0].size(); ++i)  // … the same loop
    EXPECT_NEAR(shapes[0][i], shapes[1][i], 1e-9);
}

TEST(PlayBank, PassingAnExtremumWipesOutTheLoopItClosed) {
  PlayBank a = PlayBank::make(kBank, kVsat).value(), b = a;
  for (double to : {-250.0, 100.0, 20.0, 60.0, 40.0, 180.0})
    ramp(a, to);
  for (double to : {-250.0, 180.0})
    ramp(b, to);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a.play_output(i), b.play_output(i)) << i;
  EXPECT_EQ(a.output(), b.output());
}

TEST(PlayBank, RateIndependentAtAnySampling) {
  PlayBank coarse = PlayBank::make(kBank, kVsat).value(), fine = coarse;
  for (double to : {120.0, -80.0, 60.0, -200.0}) {
    ramp(coarse, to, 10.0);
    ramp(fine, to, 0.01);
    EXPECT_NEAR(coarse.output(), fine.output(), 1e-9) << to;
  }
  // A non-finite drive holds the input.
  const double y = fine.output();
  EXPECT_EQ(fine.step(NAN), y);
  EXPECT_EQ(fine.input(), -200.0);
}

TEST(PlayBank, ResetSaturatesAsTheDriveToTheRangeEndDoes) {
  PlayBank driven = PlayBank::make(kBank, kVsat).value(), reset = driven;
  ramp(driven, 37.0);
  ramp(driven, kVsat);
  reset.reset(1);
  for (std::size_t i = 0; i < driven.size(); ++i)
    EXPECT_EQ(driven.play_output(i), reset.play_output(i));
  EXPECT_EQ(driven.output(), reset.output());
  ramp(driven, -kVsat);
  reset.reset(-1);
  EXPECT_EQ(driven.output(), reset.output());
  // Demagnetized: the limit of a finely decaying alternation, which ends within its last step.
  const int pairs = 3000;
  for (int k = 0; k < pairs; ++k) {
    const double amp = kVsat * (1.0 - static_cast<double>(k) / pairs);
    driven.step(amp);
    driven.step(-amp);
  }
  driven.step(0.0);
  reset.reset(0);
  EXPECT_EQ(reset.output(), 0.0);
  EXPECT_EQ(reset.input(), 0.0);
  for (std::size_t i = 0; i < driven.size(); ++i)
    EXPECT_NEAR(driven.play_output(i), 0.0, kVsat / pairs) << i;
}

// A scanner whose hysteresis is the play bank, with a relay, quasi-statically.
PiezoConfig backlash_scanner() {
  PiezoConfig c;
  c.creep.enabled = false;
  c.mechanics.order = 0;
  c.drift.enabled = false;
  c.noise.enabled = false;
  c.hysteresis.y_sat_nm = 50.0;
  c.play = kBank;
  c.relays = {{100.0, 10.0}, {-100.0, -30.0}, {20.0, 5.0}};
  return c;
}

TEST(PlayBank, SimPiezoOutputIsPreisachPlusPlayPlusRelays) {
  SimPiezo s = SimPiezo::make(backlash_scanner()).value();
  auto sum = [&s] { return s.hysteresis().output() + s.play().output() + s.relays().output(); };
  EXPECT_EQ(s.true_displacement(), sum());
  EXPECT_EQ(s.play().output(), PlayBank::make(kBank, 300.0).value().output());
  for (int i = 0; i < 2000; ++i) {
    s.step(280.0 * std::sin(0.01 * i) * std::exp(-5e-4 * i));
    ASSERT_EQ(s.true_displacement(), sum());
    ASSERT_EQ(s.hysteretic_displacement(), sum());
  }
  for (int at : {-1, 0, 1}) {
    s.reset(at);
    EXPECT_EQ(s.true_displacement(), sum()) << at;
  }
  // Calibration scales the banks with the Preisach weights.
  const PiezoConfig c = calibrate(backlash_scanner(), 250.0, 500.0).value();
  SimPiezo k = SimPiezo::make(c).value();
  k.step(250.0);
  const double lo = k.step(-250.0), hi = k.step(250.0);
  EXPECT_NEAR(0.5 * (hi - lo), 500.0, 1e-9);
  EXPECT_NE(c.play.weights_nm_per_V[1], kBank.weights_nm_per_V[1]);
}

TEST(PlayBank, SteppingNeverAllocates) {
  PiezoConfig c = backlash_scanner();
  c.creep.enabled = true;
  c.mechanics.order = 2;
  SimPiezo s = SimPiezo::make(c).value();
  std::vector<double> v(5000), t(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = 290.0 * std::exp(-1e-4 * i) * std::sin(0.01 * i);
  const std::uint64_t before = test::total_allocations();
  s.step_block(v, t);
  for (double x : v)
    s.step(x);
  s.reset(0);
  s.step(NAN);
  EXPECT_EQ(test::total_allocations(), before);
  EXPECT_TRUE(std::isfinite(s.true_displacement()));
}

TEST(PlayBank, ConfigErrorsNameThePath) {
  auto err = [](auto edit) {
    PiezoConfig c;
    c.play = kBank;
    edit(c);
    auto r = SimPiezo::make(c);
    EXPECT_FALSE(r.ok());
    return r.ok() ? ParamError{} : r.error();
  };
  const ParamError e = err([](PiezoConfig& c) { c.play.thresholds_V[2] = 10.0; });
  EXPECT_EQ(e.field, "play.thresholds_V[2]");
  EXPECT_EQ(e.value, "10");
  EXPECT_EQ(e.allowed, "20 … 300 V");
  EXPECT_EQ(err([](PiezoConfig& c) { c.play.thresholds_V[4] = 301.0; }).field,
            "play.thresholds_V[4]");
  EXPECT_EQ(err([](PiezoConfig& c) { c.play.thresholds_V[0] = -1.0; }).field,
            "play.thresholds_V[0]");
  EXPECT_EQ(err([](PiezoConfig& c) { c.play.thresholds_V[1] = NAN; }).field,
            "play.thresholds_V[1]");
  const ParamError n = err([](PiezoConfig& c) { c.play.weights_nm_per_V.pop_back(); });
  EXPECT_EQ(n.field, "play.weights_nm_per_V");
  EXPECT_EQ(n.value, "4");
  EXPECT_EQ(err([](PiezoConfig& c) { c.play.weights_nm_per_V[3] = 2e6; }).field,
            "play.weights_nm_per_V[3]");
  // A negative weight is allowed while the partial sums stay ≥ 0 (0.5 + 0.8 + 0.6 = 1.9).
  PiezoConfig ok;
  ok.play = kBank;
  ok.play.weights_nm_per_V[3] = -1.9;
  EXPECT_TRUE(validate(ok).ok());
  const ParamError d = err([](PiezoConfig& c) { c.play.weights_nm_per_V[3] = -2.0; });
  EXPECT_EQ(d.field, "play.weights_nm_per_V[3]");
  EXPECT_EQ(d.allowed, "≥ -1.9");
  EXPECT_EQ(err([](PiezoConfig& c) { c.play.thresholds_V.assign(5000, 1.0); }).field,
            "play.thresholds_V");
}

}  // namespace
}  // namespace spmscan
