// test_preisach.cpp: the Preisach operator against brute force, and its defining properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "sim/preisach.hpp"

namespace spmscan {
namespace {

Preisach small_grid(int levels = 24, int cap = 256) {
  PreisachConfig c;
  c.levels = levels;
  c.max_turning_points = cap;
  c.coercive_V = 80.0;  // a density that varies a lot from cell to cell: a sharper test
  c.coercive_spread = 0.7;
  c.interaction_V = 120.0;
  return Preisach::make(c).value();
}

// Weight of the relays of the triangle β ≤ β′ ≤ α′ ≤ α by summing, cell by cell, the exact
// area of the triangle inside the cell times the cell's (constant) density.
double brute_everett(const Preisach& p, double alpha, double beta) {
  const double h = p.node(1) - p.node(0);
  // ∫_{a0}^{a1} clamp(α − b0, 0, b1 − b0) dα: the area of {β ≤ α} in [a0, a1] × [b0, b1].
  auto below_diagonal = [](double a0, double a1, double b0, double b1) {
    const double w = b1 - b0;
    auto f = [&](double x) {
      if (x <= b0) return 0.0;
      if (x <= b1) return 0.5 * (x - b0) * (x - b0);
      return 0.5 * w * w + w * (x - b1);
    };
    return f(a1) - f(a0);
  };
  double sum = 0.0;
  for (int i = 0; i < p.levels(); ++i) {
    for (int j = 0; j <= i; ++j) {
      const double a0 = std::max(p.node(i), beta), a1 = std::min(p.node(i + 1), alpha);
      const double b0 = std::max(p.node(j), beta), b1 = std::min(p.node(j + 1), alpha);
      if (a1 <= a0 || b1 <= b0) continue;
      const double area = below_diagonal(a0, a1, b0, b1);
      const double cell_area = i == j ? 0.5 * h * h : h * h;
      sum += p.cell_weight(i, j) * area / cell_area;
    }
  }
  return sum;
}

TEST(Preisach, EverettIsExactForAnyThresholds) {
  const Preisach p = small_grid();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  EXPECT_NEAR(p.everett(300.0, -300.0), 1.0, 1e-12);
  for (int t = 0; t < 300; ++t) {
    double a = u(rng), b = u(rng);
    if (a < b) std::swap(a, b);
    if (t % 10 == 0) b = a - 1e-3 * (t % 7);  // inside one diagonal cell, and E(u, u) = 0
    if (t % 10 == 1) a = p.node(t % 25), b = p.node(t % 13);  // on nodes
    if (a < b) std::swap(a, b);
    EXPECT_NEAR(p.everett(a, b), brute_everett(p, a, b), 1e-13) << a << " " << b;
  }
  EXPECT_EQ(p.everett(42.0, 42.0), 0.0);
}

// The full operator against a relay-by-relay simulation: with the input on grid nodes every
// cell is wholly up or down, a relay switching up at its top α edge and down at its low β edge.
TEST(Preisach, MatchesRelayGridOnNodeInputs) {
  Preisach p = small_grid();
  const int n = p.levels();
  std::vector<int> up(static_cast<std::size_t>(n * n), 0);
  std::mt19937_64 rng(5);
  int node = 0, dir = 1, deepest = 0;
  for (int t = 0; t < 4000; ++t) {
    if (rng() % 6 == 0) dir = -dir;
    node = std::clamp(node + dir * static_cast<int>(rng() % 4), 0, n);
    const double v = p.node(node);
    p.step(v);
    double mass = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) {
        int& s = up[static_cast<std::size_t>(i * n + j)];
        if (v >= p.node(i + 1)) s = 1;
        if (v <= p.node(j)) s = 0;
        mass += s * p.cell_weight(i, j);
      }
    }
    ASSERT_NEAR(p.up_weight(), mass, 1e-12) << "step " << t;
    deepest = std::max(deepest, p.depth());
  }
  EXPECT_GE(deepest, 6) << "the walk must nest loops, else the memory is not tested";
  EXPECT_EQ(p.merges(), 0u);
}

// Return-point memory: a closed excursion inside a branch leaves no trace once the input
// passes the excursion's start again.
TEST(Preisach, WipeOutProperty) {
  const Preisach base = Preisach::make({}).value();
  std::mt19937_64 rng(1995);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    Preisach with = base, without = base;
    // A common random history, ending with a rise from some minimum to A.
    double v = -300.0;
    for (int k = 0; k < 6; ++k) {
      v = -300.0 + 600.0 * u(rng);
      with.step(v);
      without.step(v);
    }
    const double lo = std::min(v, -250.0 + 100.0 * u(rng));
    with.step(lo);
    without.step(lo);
    const double a = lo + (300.0 - lo) * 0.6 * u(rng);
    const double y_a = with.step(a);
    without.step(a);
    const int depth = with.depth();
    // The excursion A → B → C → D → A, nested, fine-stepped, inside (lo, 300].
    const double b = lo + (a - lo) * u(rng);
    const double c = b + (a - b) * u(rng);
    const double d = b + (c - b) * u(rng);
    for (double target : {b, c, d, a}) {
      const double from = with.input();
      for (int i = 1; i < 20; ++i)
        with.step(from + (target - from) * i / 20);
      with.step(target);  // exactly: from + (target − from) may round past or short of it
    }
    // Back at A the output and memory are those before the excursion…
    EXPECT_NEAR(with.output(), y_a, 1e-9) << t;
    EXPECT_EQ(with.depth(), depth) << t;
    // …and the rise continues as if the excursion had never been.
    for (int i = 1; i <= 20; ++i) {
      const double x = a + (300.0 - a) * i / 20;
      ASSERT_NEAR(with.step(x), without.step(x), 1e-9) << t << " " << i;
    }
  }
}

// Congruency: minor loops between the same two inputs, reached by different histories, are
// the same curve shifted vertically.
TEST(Preisach, MinorLoopsAreCongruent) {
  const Preisach base = Preisach::make({}).value();
  const double u1 = -60.0, u2 = 80.0;
  const std::vector<std::vector<double>> histories = {
      {250.0}, {150.0, -200.0, 120.0}, {290.0, -120.0, 200.0, -90.0, 100.0}};
  std::vector<std::vector<double>> loops;
  for (const auto& h : histories) {
    Preisach p = base;
    for (double v : h)
      p.step(v);
    p.step(u1);  // every history arrives at u1 falling from above u2
    std::vector<double> loop;
    for (int i = 1; i <= 100; ++i)
      loop.push_back(p.step(u1 + (u2 - u1) * i / 100));
    for (int i = 1; i <= 100; ++i)
      loop.push_back(p.step(u2 + (u1 - u2) * i / 100));
    loops.push_back(loop);
  }
  for (std::size_t k = 1; k < loops.size(); ++k) {
    const double offset = loops[k][0] - loops[0][0];
    EXPECT_GT(std::abs(offset), 1.0) << "the histories must differ, else the test is empty";
    for (std::size_t i = 0; i < loops[0].size(); ++i)
      ASSERT_NEAR(loops[k][i] - loops[0][i], offset, 1e-9) << k << " " << i;
  }
}

// A decaying oscillation nests more loops than the memory holds: the loop of least weight is
// merged away, the output stays within the reported bound of an unbounded memory's, and the
// outer loops are kept.
TEST(Preisach, FullMemoryMergesTheSmallestLoop) {
  double bound16 = 0.0;
  for (int cap : {16, 64}) {
    PreisachConfig c;
    c.max_turning_points = cap;
    Preisach small = Preisach::make(c).value();
    Preisach big = Preisach::make({}).value();
    double worst = 0.0, v = 0.0;
    for (int k = 0; k < 200; ++k) {  // half cycles of alternating sign, each ramped in 8 steps
      const double from = v, to = (k % 2 ? -280.0 : 280.0) * std::pow(0.995, k);
      for (int i = 1; i <= 8; ++i) {
        v = i == 8 ? to : from + (to - from) * i / 8.0;
        const double gap = std::abs(small.step(v) - big.step(v));
        ASSERT_LE(gap, small.merge_error_nm() + 1e-9) << cap << " " << k;
        worst = std::max(worst, gap);
        ASSERT_LE(small.depth(), cap);
      }
    }
    EXPECT_GT(small.merges(), 60u);
    EXPECT_GT(worst, 0.0);
    EXPECT_EQ(big.merges(), 0u) << "256 turning points hold these 200 reversals";
    std::printf(
        "[measured] memory of %d, 200 nested reversals: %llu merges, worst %.3g nm (bound "
        "%.3g nm)\n",
        cap, static_cast<unsigned long long>(small.merges()), worst, small.merge_error_nm());
    if (cap == 16) bound16 = small.merge_error_nm();
    if (cap == 64) {
      EXPECT_LT(small.merge_error_nm(), 0.25 * bound16) << "a deeper memory merges cheaper loops";
    }
    // Rising past the outermost maximum still wipes everything: back on the major branch.
    Preisach fresh = Preisach::make({}).value();
    EXPECT_NEAR(small.step(290.0), fresh.step(290.0), 1e-9);
    EXPECT_EQ(small.depth(), 1);
  }
}

TEST(Preisach, SaturationAndDemagnetizedStates) {
  Preisach p = Preisach::make({}).value();
  EXPECT_NEAR(p.output(), -955.0, 1e-9);
  EXPECT_NEAR(p.step(300.0), 955.0, 1e-9);
  EXPECT_NEAR(p.step(400.0), 955.0 + 0.75 * 955.0 / 3.0, 1e-9) << "beyond: the linear part only";
  EXPECT_EQ(p.depth(), 1);
  p.reset(1);
  EXPECT_NEAR(p.output(), 955.0, 1e-9);
  EXPECT_NEAR(p.step(-300.0), -955.0, 1e-9);
  EXPECT_EQ(p.depth(), 1);
  p.reset(0);
  EXPECT_LT(std::abs(p.output()), 0.01 * 955.0) << "symmetric weights demagnetize to ~0";
  EXPECT_EQ(p.merges(), 0u);
  EXPECT_TRUE(std::isfinite(p.step(NAN)));
  EXPECT_EQ(p.input(), 0.0) << "a non-finite drive holds the last one";
}

TEST(Preisach, RejectsBadFieldsByName) {
  auto e = [](PreisachConfig c) { return Preisach::make(c).error(); };
  EXPECT_EQ(e({.levels = 4}).field, "levels");
  EXPECT_EQ(e({.levels = 4}).value, "4");
  EXPECT_EQ(e({.reversible_fraction = 1.0}).field, "reversible_fraction");
  EXPECT_EQ(e({.coercive_V = 0.0}).field, "coercive_V");
  EXPECT_EQ(e({.v_sat_V = NAN}).field, "v_sat_V");
  EXPECT_EQ(e({.max_turning_points = 2}).field, "max_turning_points");
  EXPECT_EQ(validate(PreisachConfig{.coercive_spread = 9}, "x.").error().field,
            "x.coercive_spread");
}

}  // namespace
}  // namespace spmscan
