// test_characteristic.cpp: y on a branch for a given x — round trip, multiple roots, clamping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "loop_support.hpp"
#include "model/characteristic.hpp"
#include "model/composite.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

using testing_model::make;

// Random valid loops of every derived form, fixed seed: m = 1, even n, a = 0, shifts, tilt by
// rotation, skew and curvature, Bat / Astro, shift (x0, y0).
struct RandomLoops {
  std::mt19937 rng{19951204};
  LoopParams next() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LoopParams p;
    p.bx = 0.2 + 2.0 * u(rng);
    p.a = u(rng) < 0.15 ? 0.0 : p.bx * 0.6 * u(rng);
    p.by = 0.2 + 2.0 * u(rng);
    p.m = 1 + 2 * static_cast<int>(u(rng) * 4);  // 1, 3, 5, 7
    p.n = 1 + static_cast<int>(u(rng) * 6);      // 1 … 6
    if (u(rng) < 0.7) {
      p.dalpha1_rad = 0.6 * (u(rng) - 0.5);
      p.dalpha2_rad = 0.6 * (u(rng) - 0.5);
      p.dalpha3_rad = 0.6 * (u(rng) - 0.5);
    }
    switch (static_cast<int>(u(rng) * 6)) {
      case 0:
        p.rotation_theta_rad = 0.8 * (u(rng) - 0.5);
        break;
      case 1:
        p.skew_theta_rad = 0.8 * (u(rng) - 0.5);
        break;
      case 2:
        p.skew_theta_rad = 0.6 * (u(rng) - 0.5);
        p.skew_kappa_rad = 0.6 * (u(rng) - 0.5);
        break;
      case 3:
        p.y_power = 2 + static_cast<int>(u(rng) * 2);
        break;
      case 4:
        p.y_abs = true;
        break;
      default:
        break;
    }
    if (u(rng) < 0.3) {
      p.x0 = 4.0 * (u(rng) - 0.5);
      p.y0 = 4.0 * (u(rng) - 0.5);
    }
    return p;
  }
};

double x_scale(const Curve& c) {
  double s = 0.0;
  for (int i = 0; i < 256; ++i)
    s = std::max(s, std::abs(c.at(2 * kPi * i / 256).x));
  return s;
}

// Roots lie on the branch, increase along it, solve x(α) = x and carry y(α).
void expect_valid_roots(const Curve& c, Branch b, double x, const BranchRoots& r, double tol) {
  const double start = c.branch_start(b);
  ASSERT_LE(r.count, kMaxBranchRoots);
  for (int k = 0; k < r.count; ++k) {
    const BranchRoot& root = r.roots[k];
    EXPECT_GE(root.alpha, start - 1e-12);
    EXPECT_LE(root.alpha, start + kPi + 1e-12);
    if (k > 0) {
      EXPECT_GT(root.alpha, r.roots[k - 1].alpha);
    }
    EXPECT_NEAR(c.at(root.alpha).x, x, tol) << "root " << k << " of " << r.count;
    EXPECT_EQ(root.y, c.at(root.alpha).y);
  }
}

// Every sign change of x(α) − x on a fine grid of the branch holds a returned root.
void expect_complete(const Curve& c, Branch b, double x, const BranchRoots& r) {
  constexpr int kFine = 4000;
  const double start = c.branch_start(b);
  double a0 = start, f0 = c.at(a0).x - x;
  for (int i = 1; i <= kFine; ++i) {
    const double a1 = start + kPi * i / kFine, f1 = c.at(a1).x - x;
    if ((f0 < 0.0 && f1 > 0.0) || (f0 > 0.0 && f1 < 0.0)) {
      bool found = false;
      for (int k = 0; k < r.count; ++k) {
        found = found || (r.roots[k].alpha >= a0 - 1e-12 && r.roots[k].alpha <= a1 + 1e-12);
      }
      EXPECT_TRUE(found) << "sign change in [" << a0 << ", " << a1 << "] has no root";
    }
    a0 = a1;
    f0 = f1;
  }
}

// y from branch_y put back into the loop reproduces x; the generating α is among the roots.
TEST(BranchRoundTrip, RandomLoopsBothBranches) {
  RandomLoops gen;
  int multi = 0;
  for (int i = 0; i < 150; ++i) {
    const LoopParams p = gen.next();
    const Loop l = make(p);
    const double tol = 1e-12 * (1.0 + x_scale(l));
    for (Branch b : {Branch::kAscending, Branch::kDescending}) {
      const double start = l.branch_start(b);
      double slope_max = 0.0;
      for (int j = 0; j <= 40; ++j) {
        slope_max = std::max(slope_max, std::abs(l.jet_at(start + kPi * j / 40).x.d));
      }
      for (int j = 0; j <= 40; ++j) {
        const double alpha = start + kPi * (j + 0.37 * (j % 3)) / 41.0;
        const double x = l.at(alpha).x;
        const BranchRoots r = branch_roots(l, b, x);
        ASSERT_GE(r.count, 1) << "loop " << i << " α=" << alpha;
        expect_valid_roots(l, b, x, r, tol);
        if (j % 4 == 0) expect_complete(l, b, x, r);
        if (std::abs(l.jet_at(alpha).x.d) > 1e-2 * slope_max) {
          double nearest = 1e9;
          for (int k = 0; k < r.count; ++k) {
            nearest = std::min(nearest, std::abs(r.roots[k].alpha - alpha));
          }
          EXPECT_LT(nearest, 1e-8) << "loop " << i << ": the generating α is not a root";
        }
        const BranchValue v = branch_y(l, b, x);
        ASSERT_EQ(v.status, BranchStatus::kOk) << "loop " << i;
        EXPECT_EQ(v.root_count, r.count);
        EXPECT_EQ(v.alpha, r.roots[0].alpha);
        EXPECT_EQ(v.y, l.at(v.alpha).y);
        EXPECT_NEAR(l.at(v.alpha).x, x, tol);
        if (r.count > 1) ++multi;
      }
    }
  }
  EXPECT_GT(multi, 100);  // non-monotonic branches (m = 1, even n, tilts) were exercised
}

// The same for a weighted sum of loops (2020:27), whose x has wiggles of its own.
TEST(BranchRoundTrip, CompositeLoop) {
  const LoopParams leaf{.a = 0.0, .bx = 0.2, .by = 0.3, .m = 3, .n = 1};
  const LoopParams cls{.a = 0.2, .bx = 0.6, .by = 0.5, .m = 1, .n = 2};
  auto c = CompositeLoop::make({{.loop = leaf}, {.loop = cls, .x_weight = 2.0, .x_power = 3}});
  ASSERT_TRUE(c.ok());
  for (Branch b : {Branch::kAscending, Branch::kDescending}) {
    for (int j = 0; j <= 50; ++j) {
      const double x = c->at(c->branch_start(b) + kPi * j / 50).x;
      const BranchRoots r = branch_roots(*c, b, x);
      ASSERT_GE(r.count, 1);
      expect_valid_roots(*c, b, x, r, 1e-12);
      expect_complete(*c, b, x, r);
    }
  }
}

// m = 1: x rises beyond bx to √(a² + bx²) at α* = atan(bx/a) and falls back to bx (model-notes §3).
TEST(BranchRoots, MEqualOneHasTwoRootsNearSaturation) {
  const double a = 0.3, bx = 0.6, by = 0.8;
  const Loop l = make({.a = a, .bx = bx, .by = by, .m = 1, .n = 1});
  const double peak = std::atan2(bx, a), xmax = std::hypot(a, bx);

  BranchRoots r = branch_roots(l, Branch::kAscending, 0.65);
  ASSERT_EQ(r.count, 2);
  EXPECT_LT(r.roots[0].alpha, peak);
  EXPECT_GT(r.roots[1].alpha, peak);
  EXPECT_NEAR(r.roots[0].y, by * std::sin(r.roots[0].alpha), 1e-15);
  BranchValue v = branch_y(l, Branch::kAscending, 0.65);
  EXPECT_EQ(v.status, BranchStatus::kOk);
  EXPECT_EQ(v.root_count, 2);
  EXPECT_EQ(v.alpha, r.roots[0].alpha);  // the first root along the branch

  // Just below the peak both roots lie inside one grid interval (π/96) and are still found.
  r = branch_roots(l, Branch::kAscending, xmax - 1e-6);
  ASSERT_EQ(r.count, 2);
  EXPECT_LT(r.roots[1].alpha - r.roots[0].alpha, kPi / 96 / 4);
  EXPECT_NEAR(l.at(r.roots[0].alpha).x, xmax - 1e-6, 1e-15);
  EXPECT_NEAR(l.at(r.roots[1].alpha).x, xmax - 1e-6, 1e-15);

  // x = bx: the saturation point itself (the branch end) and its mirror about α*.
  r = branch_roots(l, Branch::kAscending, bx);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(r.roots[0].alpha, 2 * peak - kPi / 2, 1e-13);
  EXPECT_NEAR(r.roots[1].alpha, kPi / 2, 1e-13);
  EXPECT_NEAR(r.roots[1].y, by, 1e-15);

  // x at the peak: one touching root.
  v = branch_y(l, Branch::kAscending, xmax);
  EXPECT_EQ(v.status, BranchStatus::kOk);
  EXPECT_EQ(v.root_count, 1);
  EXPECT_NEAR(v.alpha, peak, 1e-6);

  // Beyond the peak: clamped to the branch point of highest x, which is α*, not the end.
  v = branch_y(l, Branch::kAscending, xmax + 1e-3);
  EXPECT_EQ(v.status, BranchStatus::kAboveRange);
  EXPECT_EQ(v.root_count, 0);
  EXPECT_NEAR(v.alpha, peak, 1e-12);
  EXPECT_NEAR(v.y, by * std::sin(peak), 1e-12);

  // The descending branch mirrors it (odd n): (x, y)(α + π) = −(x, y)(α).
  r = branch_roots(l, Branch::kDescending, -0.65);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(r.roots[0].y, -branch_roots(l, Branch::kAscending, 0.65).roots[0].y, 1e-13);
}

// Crescent (n even): the ascending branch starts and ends at x = bx and dips in between.
TEST(BranchRoots, CrescentBranchIsNotMonotonic) {
  const Loop l = make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 2});
  const BranchRoots r = branch_roots(l, Branch::kAscending, 0.3);
  ASSERT_EQ(r.count, 2);
  EXPECT_LT(r.roots[0].y, 0.0);
  EXPECT_GT(r.roots[1].y, 0.0);
  const BranchRoots ends = branch_roots(l, Branch::kAscending, 0.6);
  ASSERT_GE(ends.count, 2);
  EXPECT_NEAR(ends.roots[0].y, -0.8, 1e-12);
  EXPECT_NEAR(ends.roots[ends.count - 1].y, 0.8, 1e-12);
}

// a = 0: the unsplit curve, both branches give the same y; x = 0 is a triple zero of bx·sin³α.
TEST(BranchRoots, UnsplitLoop) {
  const Loop l = make({.a = 0.0, .bx = 0.6, .by = 0.8, .m = 3, .n = 3});
  for (double x = -0.6; x <= 0.6; x += 0.05) {
    const BranchValue up = branch_y(l, Branch::kAscending, x);
    const BranchValue down = branch_y(l, Branch::kDescending, x);
    EXPECT_EQ(up.status, BranchStatus::kOk);
    EXPECT_NEAR(up.y, down.y, 1e-12) << x;
    EXPECT_NEAR(up.y, 0.8 * std::cbrt(x / 0.6), 1e-12) << x;
  }
  EXPECT_NEAR(branch_y(l, Branch::kAscending, 0.0).y, 0.0, 1e-13);
}

// Outside the branch's x range the nearest end is returned, with the status saying so; never NaN.
TEST(BranchClamp, StatusesAndEnds) {
  const double bx = 0.6, by = 0.8;
  const Loop l = make({.a = 0.2, .bx = bx, .by = by, .m = 3, .n = 3});
  struct Case {
    Branch b;
    double x;
    BranchStatus status;
    double y;
  } cases[] = {
      {Branch::kAscending, -1.0, BranchStatus::kBelowRange, -by},
      {Branch::kAscending, 1.0, BranchStatus::kAboveRange, by},
      {Branch::kDescending, -1.0, BranchStatus::kBelowRange, -by},
      {Branch::kDescending, 1.0, BranchStatus::kAboveRange, by},
      {Branch::kAscending, -bx, BranchStatus::kOk, -by},
      {Branch::kAscending, bx, BranchStatus::kOk, by},
      {Branch::kDescending, bx, BranchStatus::kOk, by},
      {Branch::kDescending, -bx, BranchStatus::kOk, -by},
      {Branch::kAscending, INFINITY, BranchStatus::kAboveRange, by},
      {Branch::kAscending, -INFINITY, BranchStatus::kBelowRange, -by},
      {Branch::kDescending, NAN, BranchStatus::kBelowRange, -by},
  };
  for (const Case& c : cases) {
    const BranchValue v = branch_y(l, c.b, c.x);
    EXPECT_EQ(v.status, c.status) << c.x;
    EXPECT_NEAR(v.y, c.y, 1e-12) << c.x;
    EXPECT_TRUE(std::isfinite(v.alpha));
    const BranchValue w = branch_y_near(l, c.b, c.x, NAN);
    EXPECT_EQ(w.status, c.status);
    EXPECT_NEAR(w.y, c.y, 1e-12);
  }
  EXPECT_EQ(branch_roots(l, Branch::kAscending, NAN).count, 0);
}

// Over random loops: clamped values are the branch's true extreme points, x exactly at a
// branch end is on the branch, and nothing is NaN.
TEST(BranchClamp, RandomLoopsEndsAndExtremes) {
  RandomLoops gen;
  for (int i = 0; i < 150; ++i) {
    const Loop l = make(gen.next());
    for (Branch b : {Branch::kAscending, Branch::kDescending}) {
      const double start = l.branch_start(b);
      double lo = INFINITY, hi = -INFINITY;
      for (int j = 0; j <= 2000; ++j) {
        const double x = l.at(start + kPi * j / 2000).x;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      const double span = hi - lo;
      const BranchValue below = branch_y(l, b, lo - 0.01 * span);
      const BranchValue above = branch_y(l, b, hi + 0.01 * span);
      ASSERT_EQ(below.status, BranchStatus::kBelowRange) << i;
      ASSERT_EQ(above.status, BranchStatus::kAboveRange) << i;
      EXPECT_LE(l.at(below.alpha).x, lo + 1e-12) << i;  // no sampled point lies lower
      EXPECT_GE(l.at(above.alpha).x, hi - 1e-12) << i;
      EXPECT_TRUE(std::isfinite(below.y) && std::isfinite(above.y));
      EXPECT_EQ(below.y, l.at(below.alpha).y);
      for (double end : {start, start + kPi}) {
        const double x = l.at(end).x;
        const BranchRoots r = branch_roots(l, b, x);
        ASSERT_GE(r.count, 1) << i;
        bool at_end = false;
        for (int k = 0; k < r.count; ++k) {
          at_end = at_end || std::abs(l.at(r.roots[k].alpha).y - l.at(end).y) < 1e-6;
        }
        EXPECT_TRUE(at_end) << "loop " << i << ": the branch end is not a root";
        EXPECT_EQ(branch_y(l, b, x).status, BranchStatus::kOk);
      }
    }
  }
}

// branch_y_near picks the root nearest to the hint: with the hint one step of α behind, it
// recovers the generating α everywhere except within two steps of the turning point of x,
// where the two roots merge and x alone cannot tell them apart.
TEST(BranchContinuity, HintSelectsNearestRoot) {
  const double a = 0.3, bx = 0.6, by = 0.8, d3 = 0.1;
  const Loop l = make({.a = a, .bx = bx, .by = by, .m = 1, .n = 1, .dalpha3_rad = d3});
  const double start = l.branch_start(Branch::kAscending);
  const double peak = std::atan2(bx, a) - d3;  // x(α) = √(a²+bx²)·cos(α + Δα3 − atan(bx/a))
  constexpr int kSteps = 2000;
  const double step = kPi / kSteps;
  double worst_first = 0.0;
  int multi = 0;
  for (int i = 1; i <= kSteps; ++i) {
    const double alpha = start + i * step;
    const CurvePoint<double> truth = l.at(alpha);
    const BranchValue v = branch_y_near(l, Branch::kAscending, truth.x, alpha - step);
    ASSERT_EQ(v.status, BranchStatus::kOk) << i;
    if (v.root_count > 1) ++multi;
    if (std::abs(alpha - peak) > 2 * step) {
      EXPECT_NEAR(v.alpha, alpha, 1e-9) << i;
      EXPECT_NEAR(v.y, truth.y, 1e-9) << i;
    }
    worst_first =
        std::max(worst_first, std::abs(branch_y(l, Branch::kAscending, truth.x).y - truth.y));
  }
  EXPECT_GT(multi, 100);
  EXPECT_GT(worst_first, 0.1);  // branch_y takes the first root, on the rising part

  // A hint a period away picks the same root.
  const BranchRoots r = branch_roots(l, Branch::kAscending, 0.65);
  ASSERT_EQ(r.count, 2);
  EXPECT_EQ(branch_y_near(l, Branch::kAscending, 0.65, r.roots[1].alpha + 2 * kPi).alpha,
            r.roots[1].alpha);
  EXPECT_EQ(branch_y_near(l, Branch::kAscending, 0.65, r.roots[0].alpha - 2 * kPi).alpha,
            r.roots[0].alpha);
}

// Feeding each result back as the next hint while x moves slowly keeps y continuous: starting
// on the falling part of an m = 1 branch (beyond the saturation point), x swept up towards the
// peak and back down stays on that part; branch_y would jump to the rising part.
TEST(BranchContinuity, FeedbackKeepsTheFallingPart) {
  const double a = 0.3, bx = 0.6, by = 0.8;
  const Loop l = make({.a = a, .bx = bx, .by = by, .m = 1, .n = 1});
  const double peak = std::atan2(bx, a), xmax = std::hypot(a, bx);
  double hint = kPi / 2, y_prev = by, worst_jump = 0.0;
  constexpr int kSteps = 400;
  for (int i = 0; i <= 2 * kSteps; ++i) {
    const double t = i <= kSteps ? double(i) / kSteps : double(2 * kSteps - i) / kSteps;
    const double x = bx + t * (xmax - 1e-4 - bx);
    const BranchValue v = branch_y_near(l, Branch::kAscending, x, hint);
    ASSERT_EQ(v.status, BranchStatus::kOk);
    ASSERT_EQ(v.root_count, 2) << i;
    EXPECT_GT(v.alpha, peak) << i;
    EXPECT_NEAR(l.at(v.alpha).x, x, 1e-14);
    EXPECT_LT(branch_y(l, Branch::kAscending, x).alpha, peak);
    worst_jump = std::max(worst_jump, std::abs(v.y - y_prev));
    y_prev = v.y;
    hint = v.alpha;
  }
  EXPECT_NEAR(y_prev, by, 1e-12);  // back at the saturation point
  EXPECT_LT(worst_jump, 0.02);
}

}  // namespace
}  // namespace spmscan
