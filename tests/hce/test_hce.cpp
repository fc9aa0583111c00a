// test_hce.cpp: the closed-form HCE and its minor-loop memory against the forward model.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "hce/axis.hpp"
#include "hce/inverse.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

LoopParams random_params(std::mt19937& rng, bool odd_n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LoopParams p;
  p.bx = 0.2 + 300.0 * u(rng);
  p.a = p.bx * 0.3 * u(rng);
  p.by = 0.2 + 1000.0 * u(rng);
  p.m = 1 + 2 * static_cast<int>(u(rng) * 4);
  p.n = odd_n ? 1 + 2 * static_cast<int>(u(rng) * 3) : 1 + static_cast<int>(u(rng) * 5);
  p.dalpha1_rad = 0.4 * (u(rng) - 0.5);
  p.dalpha2_rad = 0.4 * (u(rng) - 0.5);
  p.dalpha3_rad = 0.4 * (u(rng) - 0.5);
  if (u(rng) < 0.3) p.skew_theta_rad = 0.4 * (u(rng) - 0.5);
  if (u(rng) < 0.3) {
    p.x0 = 10.0 * (u(rng) - 0.5);
    p.y0 = 10.0 * (u(rng) - 0.5);
  }
  return p;
}

// Inverse∘forward is the identity on the Lapshin loop, both branches, to 1e-9 of the range.
TEST(HceInverse, InvertsForwardModelOnBothBranches) {
  std::mt19937 rng(1995);
  for (int t = 0; t < 400; ++t) {
    const LoopParams p = random_params(rng, false);
    const Loop loop = Loop::make(p).value();
    const HceInverse inv = HceInverse::make(loop).value();
    const double range = 2.0 * p.bx;
    // Away from the saturation points the inverse is well conditioned: 1e-9 of the range.
    for (int i = 1; i < 200; ++i) {
      const double psi = -kPi / 2 + kPi * i / 200;  // α + Δα3 along the ascending branch
      const auto up = loop.at(psi - p.dalpha3_rad);
      const auto down = loop.at(kPi - psi - p.dalpha3_rad);
      HceStatus st;
      EXPECT_NEAR(inv.drive(up.y, 1.0, &st), up.x, 1e-9 * range) << t << " " << i;
      EXPECT_EQ(st, HceStatus::kOk);
      EXPECT_NEAR(inv.drive(down.y, -1.0), down.x, 1e-9 * range) << t << " " << i;
    }
    // At a saturation point x(y) has a square-root singularity: a rounding of y by one ulp moves
    // x by about √ulp of the range, so the identity holds to 1e-7 there.
    const auto sat = loop.at(kPi / 2 - p.dalpha3_rad);
    EXPECT_NEAR(inv.drive(sat.y, 1.0), sat.x, 1e-7 * range) << t;
  }
}

TEST(HceInverse, ClampsBeyondSaturationWithoutNaN) {
  const Loop loop = Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value();
  const HceInverse inv = HceInverse::make(loop).value();
  HceStatus st;
  const double hi = inv.drive(2000.0, 1.0, &st);
  EXPECT_EQ(st, HceStatus::kClampedHigh);
  EXPECT_NEAR(hi, 300.0, 1e-9);
  const double lo = inv.drive(-1e9, -1.0, &st);
  EXPECT_EQ(st, HceStatus::kClampedLow);
  EXPECT_NEAR(lo, -300.0, 1e-9);
  EXPECT_TRUE(std::isfinite(inv.drive(INFINITY, 1.0)));
}

// The slow path: rotation (2020:14), curvature (2020:30) and Astro loops, σ root-solved.
TEST(HceInverse, SlowPathInvertsRotationCurvatureAndAstro) {
  std::mt19937 rng(2020);
  for (int t = 0; t < 300; ++t) {
    LoopParams p = random_params(rng, true);
    p.skew_theta_rad = 0.0;
    if (t % 3 == 0) p.rotation_theta_rad = 0.3 * (static_cast<double>(rng() % 1000) / 1000 - 0.5);
    if (t % 3 == 1) p.skew_kappa_rad = 0.3 * (static_cast<double>(rng() % 1000) / 1000 - 0.5);
    if (t % 3 == 2) p.y_power = 3;
    const Loop loop = Loop::make(p).value();
    auto inv = HceInverse::make(loop);
    if (!inv.ok()) {  // refused only where y really folds over
      EXPECT_NE(inv.error().reason.find("folds"), std::string::npos)
          << inv.error().message() << " m=" << p.m << " n=" << p.n;
      continue;
    }
    EXPECT_FALSE(inv->closed_form());
    const double range = 2.0 * p.bx;
    for (int i = 1; i < 100; ++i) {
      const double psi = -kPi / 2 + kPi * i / 100;
      const auto up = loop.at(psi - p.dalpha3_rad);
      const auto down = loop.at(kPi - psi - p.dalpha3_rad);
      EXPECT_NEAR(inv->drive(up.y, 1.0), up.x, 1e-8 * range) << t << " " << i;
      EXPECT_NEAR(inv->drive(down.y, -1.0), down.x, 1e-8 * range) << t << " " << i;
    }
    // Block and single-sample agree bit for bit on the slow path too.
    std::vector<double> s(64), d(64), xb(64);
    for (int i = 0; i < 64; ++i) {
      s[i] = -1.1 + 2.2 * i / 63;
      d[i] = i % 2 ? 1.0 : -1.0;
    }
    inv->drive_unit_block(s, d, xb);
    for (int i = 0; i < 64; ++i)
      ASSERT_EQ(xb[i], inv->drive_unit(s[i], d[i]));
  }
}

TEST(HceInverse, RefusesLoopsWithoutInverse) {
  for (auto p : {LoopParams{.y_power = 2}, LoopParams{.y_abs = true},
                 LoopParams{.by = 0.1, .skew_kappa_rad = 1.2}}) {
    auto r = HceInverse::make(Loop::make(p).value());
    ASSERT_FALSE(r.ok());
    EXPECT_FALSE(r.error().field.empty());
    EXPECT_FALSE(r.error().reason.empty());
  }
}

TEST(HceAxis, RefusesCrescentLoops) {
  auto r = HceAxis::make(Loop::make({.n = 2}).value());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "n");
}

// m = 1 loops need drive beyond bx (up to √(a² + bx²)) near saturation: the range says so.
TEST(HceAxis, UsableDriveRangeOfMEqualOne) {
  const Loop loop = Loop::make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 1, .n = 1}).value();
  const HceAxis ax = HceAxis::make(loop).value();
  EXPECT_NEAR(ax.drive_max(), std::sqrt(0.2 * 0.2 + 0.6 * 0.6), 1e-6);
  EXPECT_NEAR(ax.drive_min(), -std::sqrt(0.2 * 0.2 + 0.6 * 0.6), 1e-6);
  const HceAxis ax3 = HceAxis::make(Loop::make({.m = 3, .n = 3}).value()).value();
  EXPECT_NEAR(ax3.drive_max(), 0.6, 1e-9);
}

std::vector<double> random_walk(std::mt19937& rng, int count, double lo, double hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y(static_cast<std::size_t>(count));
  double v = lo, step = (hi - lo) / 50;
  double dir = 1.0;
  for (auto& s : y) {
    if (u(rng) < 0.05) dir = -dir;  // frequent reversals: deep nesting and wipe-outs
    v = std::clamp(v + dir * step * u(rng), lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo));
    s = v;
  }
  return y;
}

// The block and single-sample APIs agree bit for bit, reversals and clamping included.
TEST(HceAxis, BlockAndSingleSampleAgreeBitForBit) {
  std::mt19937 rng(7);
  for (int t = 0; t < 40; ++t) {
    const Loop loop = Loop::make(random_params(rng, true)).value();
    const HceOptions opt{.minor_split_exponent = t % 2 ? 1.0 : 1.8};
    HceAxis single = HceAxis::make(loop, opt).value();
    HceAxis block = single;
    single.reset(-1.0);
    block.reset(-1.0);
    const auto y = random_walk(rng, 3000, single.y_min(), single.y_max());
    std::vector<double> xs(y.size()), xb(y.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      xs[i] = single.drive(y[i]);
    // Uneven block sizes, so that chunk edges fall anywhere.
    for (std::size_t i = 0, len = 1; i < y.size(); i += len, len = len * 3 % 701 + 1) {
      const std::size_t n = std::min(len, y.size() - i);
      block.drive_block({y.data() + i, n}, {xb.data() + i, n});
    }
    for (std::size_t i = 0; i < y.size(); ++i) {
      ASSERT_EQ(xs[i], xb[i]) << t << " sample " << i;
      ASSERT_TRUE(std::isfinite(xs[i]));
    }
    EXPECT_EQ(single.memory().depth(), block.memory().depth());
  }
}

// Maps a point of the major branch of direction dir onto the minor branch from → to.
CurvePoint<double> scaled(const HceAxis& ax, CurvePoint<double> major, double dir,
                          TurningPoint from, TurningPoint to) {
  const double x_beg = ax.inverse().saturation_drive(-dir),
               x_end = ax.inverse().saturation_drive(dir);
  const double y_beg = ax.inverse().y0() - dir * ax.inverse().by();
  const double kx = (to.x - from.x) / (x_end - x_beg);
  const double ky = (to.y - from.y) / (2.0 * dir * ax.inverse().by());
  return {from.x + kx * (major.x - x_beg), from.y + ky * (major.y - y_beg)};
}

// The minor-loop rule on a scripted sequence: nested loops, offsets, wipe-out.
TEST(HceAxis, MinorLoopRuleScripted) {
  const LoopParams p{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1, .dalpha1_rad = 0.1};
  const Loop loop = Loop::make(p).value();
  HceAxis ax = HceAxis::make(loop).value();
  ax.reset(-1.0);
  auto go = [&](double from, double to) {  // move in 200 steps, return the last drive
    double x = 0;
    for (int i = 1; i <= 200; ++i)
      x = ax.drive(from + (to - from) * i / 200);
    return x;
  };
  const double xa = go(-955, 600);  // major ascending to A
  EXPECT_NEAR(xa, ax.inverse().drive(600, 1.0), 1e-9);
  EXPECT_EQ(ax.memory().depth(), 0);
  const double xb = go(600, -400);  // reversal at A: descending towards the lower saturation
  EXPECT_EQ(ax.memory().depth(), 1);
  const double xc = go(-400, 300);  // reversal at B: ascending towards A
  EXPECT_EQ(ax.memory().depth(), 2);
  go(300, -100);  // reversal at C: descending towards B
  EXPECT_EQ(ax.memory().depth(), 3);
  const TurningPoint A{xa, 600}, B{xb, -400}, C{xc, 300};

  // On the branch C → B: the descending major branch scaled onto (C, B).
  EXPECT_EQ(ax.memory().branch().from.y, C.y);
  EXPECT_EQ(ax.memory().branch().to.y, B.y);
  for (int i = 1; i < 20; ++i) {
    const double alpha = kPi / 2 - p.dalpha3_rad + kPi * i / 20;  // descending major branch
    const auto pt = scaled(ax, loop.at(alpha), -1.0, C, B);
    if (pt.y >= -100 - 1e-9) continue;  // only ahead of the current point
    HceAxis probe = ax;
    EXPECT_NEAR(probe.drive(pt.y), pt.x, 1e-8) << alpha;
  }
  // Up again past C wipes out the loop (C, D): the motion continues on B → A.
  go(-100, 450);
  EXPECT_EQ(ax.memory().depth(), 2);
  EXPECT_EQ(ax.memory().branch().from.y, B.y);
  EXPECT_EQ(ax.memory().branch().to.y, A.y);
  for (int i = 1; i < 20; ++i) {  // every point of B → A is the scaled ascending major branch
    const double alpha = -kPi / 2 - p.dalpha3_rad + kPi * i / 20;
    const auto pt = scaled(ax, loop.at(alpha), 1.0, B, A);
    if (pt.y <= 450 + 1e-9) continue;  // only ahead of the current point
    HceAxis probe = ax;
    probe.drive(450 + (pt.y - 450) / 2);
    EXPECT_NEAR(probe.drive(pt.y), pt.x, 1e-8) << alpha;
  }
  // Up past A wipes out (A, B): back on the major ascending branch.
  const double x700 = go(450, 700);
  EXPECT_EQ(ax.memory().depth(), 0);
  EXPECT_NEAR(x700, ax.inverse().drive(700, 1.0), 1e-9);
}

// Saturation wipes out all history: after a clamped excursion the memory is the limit cycle.
TEST(HceAxis, SaturationForgetsHistory) {
  HceAxis ax =
      HceAxis::make(Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value()).value();
  ax.reset(-1.0);
  for (double y : {0.0, 400.0, -200.0, 100.0})
    ax.drive(y);  // turning at 400 and −200
  EXPECT_EQ(ax.memory().depth(), 2);
  HceStatus st;
  ax.drive(2000.0, &st);  // far beyond saturation: clamped, every loop wiped out
  EXPECT_EQ(st, HceStatus::kClampedHigh);
  EXPECT_EQ(ax.memory().depth(), 0);
  const double x = ax.drive(500.0);  // turning at the clamp: the major descending branch
  EXPECT_EQ(ax.memory().depth(), 0);
  EXPECT_NEAR(x, ax.inverse().drive(500.0, -1.0), 1e-9);
}

// p > 1 makes minor loops thinner than the scaled limit cycle, and they still close on their
// turning points; the limit cycle itself is unchanged.
TEST(HceAxis, MinorSplitExponentThinsMinorLoopsOnly) {
  const Loop loop = Loop::make({.a = 32.6,
                                .bx = 300,
                                .by = 955,
                                .m = 3,
                                .n = 1,
                                .dalpha1_rad = 0.1,
                                .dalpha2_rad = -0.05})
                        .value();
  auto width = [&](double p) {  // split of a ±300 nm minor loop at y = 0
    HceAxis ax = HceAxis::make(loop, {.minor_split_exponent = p}).value();
    ax.reset(-1.0);
    for (int i = 0; i <= 400; ++i)
      ax.drive(-955.0 + 1255.0 * i / 400);  // up to 300
    double down = 0, up = 0, at_top = 0;
    for (int c = 0; c < 3; ++c) {
      for (int i = 0; i <= 400; ++i) {
        const double x = ax.drive(300.0 - 600.0 * i / 400);
        if (i == 200) down = x;
      }
      for (int i = 0; i <= 400; ++i) {
        const double x = ax.drive(-300.0 + 600.0 * i / 400);
        if (i == 200) up = x;
        if (i == 400) at_top = x;
      }
    }
    return std::array<double, 2>{up - down, at_top};
  };
  const auto w1 = width(1.0), w2 = width(2.0);
  EXPECT_GT(w1[0], 0.0);
  EXPECT_LT(w2[0], 0.6 * w1[0]);    // thinner
  EXPECT_NEAR(w2[1], w1[1], 1e-9);  // the same turning point
  HceAxis a1 = HceAxis::make(loop).value(),
          a2 = HceAxis::make(loop, {.minor_split_exponent = 2.0}).value();
  a1.reset(-1.0);
  a2.reset(-1.0);
  for (int i = 0; i <= 100; ++i)
    EXPECT_EQ(a1.drive(-955.0 + 1900.0 * i / 100), a2.drive(-955.0 + 1900.0 * i / 100));
  EXPECT_FALSE(HceAxis::make(loop, {.minor_split_exponent = 0.0}).ok());
}

// A window offset from the centre, scanned back and forth: the drive is periodic (the minor
// loop closes on itself) and the memory does not grow.
TEST(HceAxis, RepeatedMinorLoopClosesOnItself) {
  HceAxis ax =
      HceAxis::make(Loop::make({.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1}).value()).value();
  ax.reset(-1.0);
  std::vector<double> first, last;
  for (int cycle = 0; cycle < 10; ++cycle) {
    std::vector<double> xs;
    for (int i = 0; i < 100; ++i)
      xs.push_back(ax.drive(100 + 200.0 * i / 100));  // up
    for (int i = 0; i < 100; ++i)
      xs.push_back(ax.drive(300 - 200.0 * i / 100));  // down
    if (cycle == 1) first = xs;
    if (cycle == 9) last = xs;
  }
  EXPECT_LE(ax.memory().depth(), 2);
  ASSERT_EQ(first.size(), last.size());
  for (std::size_t i = 0; i < first.size(); ++i)
    EXPECT_NEAR(first[i], last[i], 1e-9) << i;
  // The minor loop is narrower than the major loop at the same displacement.
  const double split_minor = std::abs(ax.drive(200.0) - [&] {
    HceAxis b = ax;
    for (int i = 0; i <= 100; ++i)
      b.drive(200.0 + 100.0 * i / 100);
    for (int i = 0; i <= 100; ++i)
      b.drive(300.0 - 100.0 * i / 100);
    return b.drive(200.0);
  }());
  const double split_major = std::abs(ax.inverse().drive(200, 1) - ax.inverse().drive(200, -1));
  EXPECT_LT(split_minor, split_major);
}

}  // namespace
}  // namespace spmscan
