// test_minor_law.cpp: the table minor-loop law, its checks, and the forward model's round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include "hce/axis.hpp"
#include "hce/forward.hpp"

namespace spmscan {
namespace {

const LoopParams kPzt{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1, .dalpha1_rad = 0.05};

// Thin small loops, near-full ones as the limit cycle scaled: a*/a = r^2 … r.
MinorSplitTable thin_table() {
  MinorSplitTable t;
  t.knots = 4;
  t.amplitude = {0.1, 0.3, 0.6, 0.9};
  t.ratio = {0.01, 0.12, 0.45, 0.88};
  return t;
}

std::vector<HceOptions> every_law() {
  return {{.minor_split_exponent = 1.0},
          {.minor_split_exponent = 1.6},
          {.minor_loops = MinorLoopLaw::kCongruent},
          {.minor_loops = MinorLoopLaw::kTable, .split_table = thin_table()}};
}

// Targets: a random walk of segments with random reversals, within the compensable range.
std::vector<double> random_targets(std::mt19937& rng, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y;
  double at = lo, goal = lo + (hi - lo) * u(rng);
  while (y.size() < n) {
    const int steps = 20 + static_cast<int>(200 * u(rng));
    for (int i = 1; i <= steps && y.size() < n; ++i)
      y.push_back(at + (goal - at) * i / steps);
    at = goal;
    goal = lo + (hi - lo) * (0.02 + 0.96 * u(rng));
  }
  return y;
}

TEST(MinorLaw, OptionsStayTriviallyCopyable) {
  static_assert(std::is_trivially_copyable_v<HceOptions>);
  static_assert(std::is_trivially_copyable_v<detail::HceAxisState>);
  EXPECT_TRUE(check_options({.minor_loops = MinorLoopLaw::kTable, .split_table = thin_table()}));
}

TEST(MinorLaw, TableIsMonotoneAndMeetsTheLimitCycle) {
  const MinorSplitTable t = thin_table();
  double prev = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double q = t.at(i / 1000.0);
    EXPECT_GE(q, prev) << i;
    prev = q;
  }
  EXPECT_DOUBLE_EQ(t.at(1.0), 1.0);
  EXPECT_DOUBLE_EQ(t.at(0.3), 0.12);
  EXPECT_DOUBLE_EQ(t.at(0.05), 0.005);  // proportional below the first knot
}

TEST(MinorLaw, BadTablesAreRefusedByField) {
  HceOptions o{.minor_loops = MinorLoopLaw::kTable, .split_table = thin_table()};
  o.split_table.knots = 0;
  EXPECT_EQ(check_options(o).error().field, "split_table.knots");
  o.split_table = thin_table();
  o.split_table.amplitude[2] = 0.2;  // not increasing
  EXPECT_EQ(check_options(o).error().field, "split_table.amplitude[2]");
  o.split_table = thin_table();
  o.split_table.ratio[1] = 0.005;  // decreasing
  EXPECT_EQ(check_options(o).error().field, "split_table.ratio[1]");
  o.split_table = thin_table();
  o.split_table.ratio[3] = 0.99;  // above r^0.5 = 0.949 at r = 0.9
  const auto e = check_options(o).error();
  EXPECT_EQ(e.field, "split_table.ratio[3]");
  EXPECT_NE(e.message().find("0.99"), std::string::npos) << e.message();
  o.split_table = thin_table();
  o.split_table.amplitude[0] = std::nan("");
  EXPECT_EQ(check_options(o).error().field, "split_table.amplitude[0]");
  EXPECT_FALSE(HceAxis::make(Loop::make(kPzt).value(), o).ok());
}

// A table of q = r is the 1995 rule (p = 1); a thin table makes small loops thinner.
TEST(MinorLaw, TableOfTheScaledRatioIsTheScaledLaw) {
  const Loop loop = Loop::make(kPzt).value();
  MinorSplitTable r;
  r.knots = 1;
  r.amplitude[0] = r.ratio[0] = 0.5;
  HceAxis a = HceAxis::make(loop, {}).value();
  HceAxis b = HceAxis::make(loop, {.minor_loops = MinorLoopLaw::kTable, .split_table = r}).value();
  HceAxis thin =
      HceAxis::make(loop, {.minor_loops = MinorLoopLaw::kTable, .split_table = thin_table()})
          .value();
  std::mt19937 rng(3);
  const auto y = random_targets(rng, 20000, a.y_min(), a.y_max());
  double diff_thin = 0.0;
  for (double t : y) {
    const double xa = a.drive(t);
    ASSERT_NEAR(xa, b.drive(t), 1e-9);
    diff_thin = std::max(diff_thin, std::abs(thin.drive(t) - xa));
  }
  EXPECT_GT(diff_thin, 1.0);  // V: the table law is not a no-op
}

TEST(MinorLaw, TableBlockAndSampleAgreeBitForBit) {
  const Loop loop = Loop::make(kPzt).value();
  const HceOptions o{.minor_loops = MinorLoopLaw::kTable, .split_table = thin_table()};
  HceAxis single = HceAxis::make(loop, o).value();
  HceAxis block = single;
  std::mt19937 rng(11);
  const auto y = random_targets(rng, 5000, single.y_min(), single.y_max());
  std::vector<double> xs(y.size()), xb(y.size());
  for (std::size_t i = 0; i < y.size(); ++i)
    xs[i] = single.drive(y[i]);
  for (std::size_t i = 0, len = 1; i < y.size(); i += len, len = len * 3 % 701 + 1) {
    const std::size_t n = std::min(len, y.size() - i);
    block.drive_block({y.data() + i, n}, {xb.data() + i, n});
  }
  for (std::size_t i = 0; i < y.size(); ++i)
    ASSERT_EQ(xs[i], xb[i]) << i;
}

// forward(HCE(target)) = target for every law, on random targets of a fixed seed.
TEST(Forward, RoundTripsTheHceForEveryLaw) {
  const Loop loop = Loop::make(kPzt).value();
  for (const HceOptions& o : every_law()) {
    HceAxis hce = HceAxis::make(loop, o).value();
    HceForward fwd = HceForward::make(loop, o).value();
    std::mt19937 rng(5);
    const auto y = random_targets(rng, 30000, hce.y_min() + 1e-6, hce.y_max() - 1e-6);
    double worst = 0.0;
    int deepest = 0;
    for (double t : y) {
      worst = std::max(worst, std::abs(fwd.step(hce.drive(t)) - t));
      deepest = std::max(deepest, fwd.memory().depth());
    }
    EXPECT_LT(worst, 1e-6) << static_cast<int>(o.minor_loops) << " p " << o.minor_split_exponent;
    EXPECT_GE(deepest, 3);  // the walk did nest minor loops
  }
}

TEST(Forward, RoundTripsWithCreep) {
  const Loop loop = Loop::make(kPzt).value();
  const CreepParams cp{.gamma_per_decade = 0.02, .t0_s = 0.01, .sample_rate_hz = 10e3};
  HceAxis hce = HceAxis::make(loop).value();
  CreepModel comp = CreepModel::make(cp).value();
  comp.reset(hce.y_min());
  HceForward fwd = HceForward::make(loop, {}, cp).value();
  std::mt19937 rng(9);
  const auto y = random_targets(rng, 20000, hce.y_min() + 50, hce.y_max() - 50);
  double worst = 0.0, creep_seen = 0.0;
  for (double t : y) {
    const double h = comp.compensate(t);
    creep_seen = std::max(creep_seen, std::abs(h - t));
    worst = std::max(worst, std::abs(fwd.step(hce.drive(h)) - t));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(creep_seen, 1.0);  // nm: the creep did matter
}

TEST(Forward, ClampsBeyondSaturationAndRefusesCrescents) {
  const Loop loop = Loop::make(kPzt).value();
  HceForward fwd = HceForward::make(loop).value();
  EXPECT_NEAR(fwd.step(1000.0), 955.0, 1e-6);
  EXPECT_NEAR(fwd.step(-1000.0), -955.0, 1e-6);
  LoopParams c = kPzt;
  c.n = 2;
  EXPECT_EQ(HceForward::make(Loop::make(c).value()).error().field, "n");
}

}  // namespace
}  // namespace spmscan
