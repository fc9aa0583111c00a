// test_minor_split.cpp: the split exponent identified from records of known rule and of the sim.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/fit.hpp"
#include "fit/minor_split.hpp"
#include "hce/axis.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

// Targets: from the lower saturation point, minor loops of decreasing amplitude about 200 nm.
std::vector<double> minor_targets() {
  std::vector<double> y;
  for (int i = 0; i <= 1000; ++i)
    y.push_back(-955.0 + 1155.0 * i / 1000);  // up to 200
  for (double amp : {500.0, 300.0, 150.0}) {
    for (int i = 0; i < 2000; ++i)
      y.push_back(200.0 + amp * std::sin(M_PI / 2 + 2 * M_PI * i / 2000) - amp);
  }
  return y;
}

// A record made by the rule itself, with a known p, gives that p back.
TEST(MinorSplit, RecoversTheExponentOfRecordsMadeByTheRule) {
  const LoopParams lp{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1, .dalpha1_rad = 0.05};
  const Loop loop = Loop::make(lp).value();
  const auto y = minor_targets();
  for (double p : {1.0, 1.6, 2.5}) {
    HceAxis ax = HceAxis::make(loop, {.minor_split_exponent = p}).value();
    ax.reset(-1.0);
    std::vector<double> x;
    for (double t : y)
      x.push_back(ax.drive(t));
    auto r = fit_minor_split_exponent(lp, x, y);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_NEAR(r->exponent, p, 0.01) << p;
    EXPECT_LT(r->rms_drive, 1e-3);
    if (p != 1.0) {
      EXPECT_GT(r->rms_drive_p1, 10 * r->rms_drive);
    }
  }
}

// The simulated Preisach piezo has thinner minor loops than the 1995 rule: p > 1, and the
// rule with the identified p reproduces its record better than p = 1.
TEST(MinorSplit, SimulatedPiezoHasExponentAboveOne) {
  PiezoConfig c;
  c.sample_rate_Hz = 10e3;
  c.creep.enabled = false;
  c.drift.enabled = false;
  c.mechanics.order = 0;
  SimPiezo sim = SimPiezo::make(c).value();
  sim.reset(-1);
  std::vector<double> vx, vy, mx, my;
  for (int i = 0; i < 20000; ++i) {  // two major cycles from the lower saturation point
    const double v = 300.0 * std::sin(-M_PI / 2 + 2 * M_PI * i / 10000);
    vx.push_back(v);
    vy.push_back(sim.step(v));
  }
  const FitResult fit = fit_loop(vx, vy).value();
  for (int i = 0; i < 30000; ++i) {  // ±100 V loops about −100 V, entered from the bottom
    const double v = -100.0 + 100.0 * std::sin(-M_PI / 2 + 2 * M_PI * i / 10000);
    mx.push_back(i < 5000 ? -300.0 + 100.0 * i / 5000 : v);
    my.push_back(sim.step(mx.back()));
  }
  // The record starts at the lower saturation point: −300 V, where the major cycles ended.
  auto r = fit_minor_split_exponent(fit.params, mx, my);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_GT(r->exponent, 1.2);
  EXPECT_LT(r->rms_drive, r->rms_drive_p1);
  RecordProperty("sim_minor_split_exponent", std::to_string(r->exponent));
}

TEST(MinorSplit, RejectsBadRecordsByName) {
  const LoopParams lp{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};
  std::vector<double> x(200, 0.0), y(199, 0.0);
  EXPECT_EQ(fit_minor_split_exponent(lp, x, y).error().field, "y");
  y.push_back(NAN);
  EXPECT_EQ(fit_minor_split_exponent(lp, x, y).error().field, "y");
  EXPECT_EQ(fit_minor_split_exponent({.n = 2}, x, std::vector<double>(200, 0.0)).error().field,
            "n");
}

}  // namespace
}  // namespace spmscan
