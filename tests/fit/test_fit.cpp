// test_fit.cpp: loop identification — recovery of known loops, (m, n) choice, errors, real data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fit/fit.hpp"
#include "model/approximation.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

// Samples of a loop traversed at constant dα/dt: x(α), y(α) plus Gaussian noise.
struct Samples {
  std::vector<double> x, y;
};

struct SampleSpec {
  int points = 4000;
  double cycles = 3.0;
  double start_alpha = 0.0;  ///< α of the first sample (0: mid-branch, y = y0)
  double noise_x = 0.0;      ///< σ of the noise added to x, in x units
  double noise_y = 0.0;      ///< σ of the noise added to y, in y units
  bool uneven = false;       ///< random sample times instead of a uniform grid
  unsigned seed = 1;
};

Samples sample(const LoopParams& p, const SampleSpec& s) {
  const Loop loop = Loop::make(p).value();
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> t(static_cast<std::size_t>(s.points));
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = s.uneven ? uni(rng) : static_cast<double>(i) / (t.size() - 1);
  std::sort(t.begin(), t.end());
  Samples out;
  for (double ti : t) {
    const auto pt = loop.at(s.start_alpha + 2.0 * kPi * s.cycles * ti);
    out.x.push_back(pt.x + s.noise_x * gauss(rng));
    out.y.push_back(pt.y + s.noise_y * gauss(rng));
  }
  return out;
}

FitOptions fixed(FitModel model, int m, int n) {
  FitOptions o;
  o.model = model;
  o.m = m;
  o.n = n;
  return o;
}

// How far loop q lies from loop p: the largest distance from a point of p to the curve of q,
// in x and y scaled by p's bx and by, in percent. Brute force on dense samples, independent of
// the fit's own machinery: q as a closed polygon, each point of p against every segment that
// can be nearest (those with an end within the nearest vertex distance plus the longest segment).
double curve_gap_percent(const LoopParams& p, const LoopParams& q) {
  constexpr int kSamples = 2000;
  const Loop lp = Loop::make(p).value(), lq = Loop::make(q).value();
  std::vector<double> qx(kSamples), qy(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const auto pt = lq.at(2.0 * kPi * i / kSamples);
    qx[i] = pt.x / p.bx;
    qy[i] = pt.y / p.by;
  }
  double seg_max = 0.0;
  for (int j = 0; j < kSamples; ++j) {
    const int k = (j + 1) % kSamples;
    seg_max = std::max(seg_max, std::hypot(qx[k] - qx[j], qy[k] - qy[j]));
  }
  std::vector<double> d(kSamples);
  double worst = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const auto pt = lp.at(2.0 * kPi * (i + 0.37) / kSamples);
    const double px = pt.x / p.bx, py = pt.y / p.by;
    double nearest = INFINITY;
    for (int j = 0; j < kSamples; ++j) {
      d[j] = std::hypot(qx[j] - px, qy[j] - py);
      nearest = std::min(nearest, d[j]);
    }
    double best = nearest;
    for (int j = 0; j < kSamples; ++j) {
      const int k = (j + 1) % kSamples;
      if (std::min(d[j], d[k]) > nearest + seg_max) continue;
      const double ex = qx[k] - qx[j], ey = qy[k] - qy[j];
      const double u =
          std::clamp(((px - qx[j]) * ex + (py - qy[j]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      best = std::min(best, std::hypot(qx[j] + u * ex - px, qy[j] + u * ey - py));
    }
    worst = std::max(worst, best);
  }
  return worst * 100.0;
}

// --- 1995 model ------------------------------------------------------------------------------

// Known 1995 loops of several types with a shift, sampled unevenly from mid-cycle over several
// cycles with noise of 0.3 % of by in y (the drive x is clean, as a commanded voltage is): the
// parameters come back within 1 % of bx for a, 0.5 % of bx for bx and x0, 0.3 % of by for by
// and y0 — and within 5 of the reported standard errors; the residual σ is the noise.
TEST(FitLoop1995, RecoversKnownParametersOfSeveralTypes) {
  struct Case {
    int m, n;
  } cases[] = {{1, 1}, {3, 1}, {5, 1}, {3, 3}, {1, 3}, {5, 5}, {7, 3}};
  unsigned seed = 10;
  for (const auto& c : cases) {
    LoopParams truth{.a = 30.0, .bx = 150.0, .by = 20.0, .m = c.m, .n = c.n, .x0 = 4.0, .y0 = -1.5};
    const Samples s = sample(truth, {.points = 3000,
                                     .cycles = 2.6,
                                     .start_alpha = 0.7,
                                     .noise_x = 0.0,
                                     .noise_y = 0.3 / 100 * 20,
                                     .uneven = true,
                                     .seed = ++seed});
    auto r = fit_loop(s.x, s.y, fixed(FitModel::k1995, c.m, c.n));
    ASSERT_TRUE(r.ok()) << r.error().message();
    const LoopParams& p = r->params;
    const FitUncertainty& u = r->uncertainty;
    SCOPED_TRACE("m=" + std::to_string(c.m) + " n=" + std::to_string(c.n));
    EXPECT_TRUE(r->converged) << fit_status_name(r->status);
    EXPECT_EQ(p.m, c.m);
    EXPECT_EQ(p.n, c.n);
    EXPECT_NEAR(p.a, truth.a, 0.01 * truth.bx);
    EXPECT_NEAR(p.bx, truth.bx, 0.005 * truth.bx);
    EXPECT_NEAR(p.by, truth.by, 0.003 * truth.by);
    EXPECT_NEAR(p.x0, truth.x0, 0.005 * truth.bx);
    EXPECT_NEAR(p.y0, truth.y0, 0.003 * truth.by);
    EXPECT_EQ(p.dalpha1_rad, 0.0);
    EXPECT_EQ(p.dalpha2_rad, 0.0);
    EXPECT_EQ(p.skew_theta_rad, 0.0);
    EXPECT_LE(std::abs(p.a - truth.a), 5.0 * u.a + 1e-9);
    EXPECT_LE(std::abs(p.by - truth.by), 5.0 * u.by + 1e-9);
    EXPECT_LE(std::abs(p.y0 - truth.y0), 5.0 * u.y0 + 1e-9);
    EXPECT_EQ(u.dalpha1_rad, 0.0);  // held fixed
    // σ of the residuals is the noise: the model is exact.
    EXPECT_NEAR(r->errors.rms, 0.3 / 100 * 20, 0.15 * 0.3 / 100 * 20);
    EXPECT_EQ(r->errors.points, 3000);
  }
}

// A noisy drive (0.2 % of bx in x, 1 % of by in y): the reversals still come from the
// extremes of x, not from its noise, and a Leaf loop comes back within 1 % of bx and by.
TEST(FitLoop1995, CopesWithANoisyDrive) {
  const LoopParams truth{.a = 30.0, .bx = 150.0, .by = 20.0, .m = 3, .n = 1, .y0 = 2.0};
  const Samples s = sample(truth, {.points = 5000,
                                   .cycles = 4.0,
                                   .start_alpha = 2.5,
                                   .noise_x = 0.3,
                                   .noise_y = 0.2,
                                   .uneven = true,
                                   .seed = 77});
  auto r = fit_loop(s.x, s.y, fixed(FitModel::k1995, 3, 1));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->x_reversals, 8);
  EXPECT_EQ(r->y_reversals, 8);
  EXPECT_NEAR(r->params.a, truth.a, 0.01 * truth.bx);
  EXPECT_NEAR(r->params.bx, truth.bx, 0.01 * truth.bx);
  EXPECT_NEAR(r->params.by, truth.by, 0.01 * truth.by);
  EXPECT_NEAR(r->params.y0, truth.y0, 0.01 * truth.by);
  EXPECT_LT(curve_gap_percent(truth, r->params), 0.5);
}

// fit_shift = false holds x0 = y0 = 0 (in the data's units) and fits the rest.
TEST(FitLoop1995, HoldsTheShiftWhenAsked) {
  const LoopParams truth{.a = 30.0, .bx = 150.0, .by = 20.0, .m = 3, .n = 1};
  const Samples s = sample(truth, {.points = 3000, .cycles = 2.0, .noise_y = 0.05, .seed = 4});
  FitOptions o = fixed(FitModel::k1995, 3, 1);
  o.fit_shift = false;
  auto r = fit_loop(s.x, s.y, o);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->params.x0, 0.0);
  EXPECT_EQ(r->params.y0, 0.0);
  EXPECT_EQ(r->uncertainty.x0, 0.0);
  EXPECT_EQ(r->free_parameters, 3);
  EXPECT_NEAR(r->params.a, truth.a, 0.005 * truth.bx);
  EXPECT_NEAR(r->params.by, truth.by, 0.003 * truth.by);
}

// --- improved model --------------------------------------------------------------------------

// Known improved loops with phase shifts (Δα3 ≠ 0 included), skew (2020:29) and shift, noisy
// (0.2 % of by in y, 0.02 % of bx in x), sampled unevenly from mid-cycle over several cycles.
// Only Δα1 − Δα3 and Δα2 − Δα3 shape a loop (Δα3 moves the origin of α), so those are compared;
// the fit reports Δα3 = 0. Tolerances: 1 % of bx for a, 0.5 % for bx and x0, 0.3 % of by for
// by and y0, 0.02 rad for the phase shifts and θ, and a curve within 0.1 % of the true one.
TEST(FitLoopImproved, RecoversPhaseShiftsSkewAndShift) {
  struct Case {
    int m, n;
    double d1, d2, d3, skew;
  } cases[] = {
      {3, 1, 0.15, -0.10, 0.05, 0.0},  // Leaf: the skew kernel σ − σⁿ vanishes for n = 1
      {5, 3, -0.12, 0.10, 0.0, -0.1}, {3, 5, 0.05, -0.1, 0.02, 0.2},
      {1, 2, 0.0, 0.2, 0.1, 0.0},  // a Crescent (n even)
      {5, 2, 0.1, -0.1, 0.0, 0.1},
  };
  unsigned seed = 40;
  for (const auto& c : cases) {
    LoopParams truth{.a = 25.0,
                     .bx = 120.0,
                     .by = 10.0,
                     .m = c.m,
                     .n = c.n,
                     .dalpha1_rad = c.d1,
                     .dalpha2_rad = c.d2,
                     .dalpha3_rad = c.d3,
                     .skew_theta_rad = c.skew,
                     .x0 = -3.0,
                     .y0 = 0.7};
    const Samples s = sample(truth, {.points = 4000,
                                     .cycles = 3.3,
                                     .start_alpha = 2.0,
                                     .noise_x = 0.02 / 100 * 120,
                                     .noise_y = 0.2 / 100 * 10,
                                     .uneven = true,
                                     .seed = ++seed});
    auto r = fit_loop(s.x, s.y, fixed(FitModel::kImproved, c.m, c.n));
    ASSERT_TRUE(r.ok()) << r.error().message();
    const LoopParams& p = r->params;
    SCOPED_TRACE("m=" + std::to_string(c.m) + " n=" + std::to_string(c.n));
    EXPECT_TRUE(r->converged) << fit_status_name(r->status);
    EXPECT_EQ(p.dalpha3_rad, 0.0);
    EXPECT_NEAR(p.a, truth.a, 0.01 * truth.bx);
    EXPECT_NEAR(p.bx, truth.bx, 0.005 * truth.bx);
    EXPECT_NEAR(p.by, truth.by, 0.003 * truth.by);
    EXPECT_NEAR(p.x0, truth.x0, 0.005 * truth.bx);
    EXPECT_NEAR(p.y0, truth.y0, 0.003 * truth.by);
    EXPECT_NEAR(p.dalpha1_rad, c.d1 - c.d3, 0.02);
    EXPECT_NEAR(p.dalpha2_rad, c.d2 - c.d3, 0.02);
    EXPECT_NEAR(p.skew_theta_rad, c.skew, 0.02);
    EXPECT_TRUE(std::isfinite(r->uncertainty.dalpha1_rad));
    EXPECT_GT(r->uncertainty.dalpha2_rad, 0.0);
    EXPECT_LT(curve_gap_percent(truth, p), 0.1);
  }
}

// With phase shifts and skew some (m, n) have more parameters than the loop has shapes: for
// (3, 3) x(α) holds only the 1st and 3rd harmonics (4 coefficients besides x0) for a, bx, Δα1,
// Δα2 and θ. The skew is then held at 0 (reported with uncertainty 0) and the loop, made with a
// skew, is still found — with other phase shifts.
TEST(FitLoopImproved, RedundantSkewIsHeldAndTheLoopStillFound) {
  const LoopParams truth{.a = 25.0,
                         .bx = 120.0,
                         .by = 10.0,
                         .m = 3,
                         .n = 3,
                         .dalpha1_rad = 0.1,
                         .dalpha2_rad = 0.08,
                         .dalpha3_rad = -0.05,
                         .skew_theta_rad = 0.15};
  const Samples s = sample(truth, {.points = 4000, .cycles = 2.5, .noise_y = 0.02, .seed = 9});
  auto r = fit_loop(s.x, s.y, fixed(FitModel::kImproved, 3, 3));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->params.skew_theta_rad, 0.0);
  EXPECT_EQ(r->uncertainty.skew_theta_rad, 0.0);
  EXPECT_EQ(r->free_parameters, 7);  // a, bx, by, Δα1, Δα2, x0, y0
  EXPECT_LT(curve_gap_percent(truth, r->params), 0.1);
  EXPECT_NEAR(r->errors.rms, 0.02, 0.003);
}

// On exact samples of a loop the fit finds it and its errors vanish — also for Classical loops
// (x(α) turns back near the split point), a Crescent (x reverses twice per branch) and phase-
// shifted tips (x and y peak at different α), where the branch of a point is not simply the
// direction of y.
TEST(FitLoopImproved, ErrorsOfExactSamplesVanish) {
  const LoopParams loops[] = {
      {.a = 30.0, .bx = 150.0, .by = 20.0, .m = 3, .n = 3},
      {.a = 25.0, .bx = 120.0, .by = 10.0, .m = 1, .n = 2, .dalpha2_rad = 0.2, .dalpha3_rad = 0.1},
      {.a = 25.0,
       .bx = 120.0,
       .by = 10.0,
       .m = 3,
       .n = 3,
       .dalpha1_rad = 0.1,
       .dalpha2_rad = 0.08,
       .dalpha3_rad = -0.05,
       .skew_theta_rad = 0.15},
  };
  for (const LoopParams& p : loops) {
    const Samples s = sample(p, {.points = 4000, .cycles = 2.0, .start_alpha = 0.3});
    auto r = fit_loop(s.x, s.y, fixed(FitModel::kImproved, p.m, p.n));
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_LT(r->errors.mean_rel_percent, 1e-3) << "m=" << p.m << " n=" << p.n;
    // The sample at a turn of x sits where y(x) has a vertical tangent: a little off there.
    EXPECT_LT(r->errors.max_rel_percent, 0.2) << "m=" << p.m << " n=" << p.n;
    EXPECT_LT(curve_gap_percent(p, r->params), 0.01) << "m=" << p.m << " n=" << p.n;
  }
}

// --- automatic m, n --------------------------------------------------------------------------

// 1995 loops: the automatic search (m ∈ {1,3,5,7}, n ∈ {1,3,5}) names the true powers on
// clean-ish data (noise 0.2 % of by).
TEST(FitLoopAuto, PicksTheTruePowersOf1995Loops) {
  struct Case {
    int m, n;
  } cases[] = {{3, 1}, {5, 3}, {1, 3}, {7, 5}, {3, 5}};
  unsigned seed = 70;
  for (const auto& c : cases) {
    const LoopParams truth{.a = 20.0, .bx = 100.0, .by = 5.0, .m = c.m, .n = c.n};
    const Samples s = sample(truth, {.points = 3000,
                                     .cycles = 2.0,
                                     .start_alpha = -1.0,
                                     .noise_y = 0.2 / 100 * 5,
                                     .seed = ++seed});
    FitOptions o;
    o.model = FitModel::k1995;
    auto r = fit_loop(s.x, s.y, o);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r->m, c.m) << "true n=" << c.n;
    EXPECT_EQ(r->n, c.n) << "true m=" << c.m;
    EXPECT_EQ(r->candidates.size(), 12u);
  }
}

// Improved loops: different (m, n) can span the same loops (with phase shifts and skew,
// (1,3), (3,1) and (3,3) all give x(α) with the 1st and 3rd harmonics), so the powers are not
// identifiable in general; the search must still find a loop that is the true one within noise,
// and among equivalent ones the simplest.
TEST(FitLoopAuto, ImprovedSearchFindsTheTrueLoop) {
  const LoopParams truth{.a = 20.0,
                         .bx = 100.0,
                         .by = 5.0,
                         .m = 3,
                         .n = 3,
                         .dalpha1_rad = 0.1,
                         .dalpha2_rad = -0.05,
                         .skew_theta_rad = 0.2};
  const Samples s = sample(
      truth, {.points = 4000, .cycles = 2.0, .start_alpha = 1.0, .noise_y = 0.01, .seed = 5});
  auto r = fit_loop(s.x, s.y, FitOptions{});
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_LT(curve_gap_percent(truth, r->params), 0.1);
  EXPECT_LE(r->m + r->n, 6);
  EXPECT_NEAR(r->errors.rms, 0.01, 0.0015);
}

// --- data handling ---------------------------------------------------------------------------

// Reversals found from the extrema of a noisy drive, from mid-cycle, with unequal spacing.
TEST(FindDirections, FindsReversalsOfANoisySineFromMidCycle) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> v;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    v.push_back(10.0 * std::sin(2.0 * kPi * 3.0 * t + 0.4) + 0.3 * gauss(rng));  // noise 1.5 %
  }
  const Directions d = find_directions(v);
  // Extrema of sin(6πt + 0.4): t = (π/2 − 0.4 + kπ)/(6π).
  ASSERT_EQ(d.turns.size(), 6u);
  for (std::size_t k = 0; k < d.turns.size(); ++k) {
    const double t = (kPi / 2 - 0.4 + kPi * k) / (6.0 * kPi);
    EXPECT_NEAR(static_cast<double>(d.turns[k]), t * n, 25.0) << k;
    EXPECT_EQ(d.kinds[k], k % 2 == 0 ? 1 : -1);
  }
  // Every sample away from the turns has the direction of the noise-free signal.
  int wrong = 0;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double slope = std::cos(2.0 * kPi * 3.0 * t + 0.4);
    if (std::abs(slope) > 0.1 && (slope > 0) != (d.dir[static_cast<std::size_t>(i)] > 0)) ++wrong;
  }
  EXPECT_EQ(wrong, 0);
}

// A record that starts just before a minimum and ends just after a maximum: the partial runs at
// both ends (falls of 3 % and 4 % of the range) are shorter than the threshold, so those turns
// are not confirmed reversals, yet their samples move the other way and are marked so.
TEST(FindDirections, PartialRunsAtTheEndsTakeTheirOwnDirection) {
  std::vector<double> v;
  const int n = 3000;
  const double p0 = -kPi / 2 - 0.35, p1 = 5.0 * kPi / 2 + 0.4;
  for (int i = 0; i < n; ++i)
    v.push_back(std::sin(p0 + (p1 - p0) * i / (n - 1)));
  const Directions d = find_directions(v);
  // Confirmed: the maximum at π/2 and the minimum at 3π/2 only.
  ASSERT_EQ(d.turns.size(), 2u);
  EXPECT_EQ(d.kinds.front(), 1);
  EXPECT_EQ(d.kinds.back(), -1);
  int wrong = 0;
  for (int i = 0; i < n; ++i) {
    const double slope = std::cos(p0 + (p1 - p0) * i / (n - 1));
    if (std::abs(slope) > 0.05 && d.dir[static_cast<std::size_t>(i)] != (slope > 0 ? 1 : -1)) {
      ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST(FindDirections, MonotoneSignalHasNoReversal) {
  std::vector<double> v;
  for (int i = 0; i < 100; ++i)
    v.push_back(-0.5 * i + 0.01 * (i % 3));
  const Directions d = find_directions(v);
  EXPECT_TRUE(d.turns.empty());
  EXPECT_TRUE(std::all_of(d.dir.begin(), d.dir.end(), [](auto s) { return s == -1; }));
}

TEST(MovingAverage, AveragesSymmetricallyAndShrinksAtTheEnds) {
  const std::vector<double> v{0, 1, 2, 3, 10};
  const std::vector<double> a = moving_average(v, 3);
  ASSERT_EQ(a.size(), v.size());
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], 1.0);
  EXPECT_DOUBLE_EQ(a[2], 2.0);
  EXPECT_DOUBLE_EQ(a[3], 5.0);
  EXPECT_DOUBLE_EQ(a[4], 10.0);
}

// --- bad data --------------------------------------------------------------------------------

class FitLoopBadData : public ::testing::Test {
 protected:
  Samples good = sample(LoopParams{.a = 0.2, .bx = 0.6, .by = 0.8}, {.points = 200, .cycles = 2});
};

TEST_F(FitLoopBadData, RejectsTooFewPoints) {
  auto r = fit_loop(std::span(good.x).first(19), std::span(good.y).first(19));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "x");
  EXPECT_NE(r.error().allowed.find("20"), std::string::npos);
}

TEST_F(FitLoopBadData, RejectsMismatchedLengths) {
  auto r = fit_loop(good.x, std::span(good.y).first(150));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "y");
}

TEST_F(FitLoopBadData, RejectsNaNAndInf) {
  Samples s = good;
  s.y[17] = std::numeric_limits<double>::quiet_NaN();
  auto r = fit_loop(s.x, s.y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "y");
  EXPECT_NE(r.error().reason.find("[17]"), std::string::npos);
  s = good;
  s.x[3] = -std::numeric_limits<double>::infinity();
  r = fit_loop(s.x, s.y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "x");
}

TEST_F(FitLoopBadData, RejectsConstantColumns) {
  Samples s = good;
  std::fill(s.x.begin(), s.x.end(), 1.5);
  auto r = fit_loop(s.x, s.y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "x");
  s = good;
  std::fill(s.y.begin(), s.y.end(), -2.0);
  r = fit_loop(s.x, s.y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "y");
}

TEST_F(FitLoopBadData, RejectsADriveWithoutReversal) {
  std::vector<double> x, y;
  for (int i = 0; i < 100; ++i) {
    x.push_back(i * 0.01);
    y.push_back(std::sin(i * 0.2));  // y reverses, x does not
  }
  auto r = fit_loop(x, y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "x");
  EXPECT_EQ(r.error().value, "no reversal");
}

TEST_F(FitLoopBadData, RejectsAClockwiseLoop) {
  Samples s = good;
  for (double& v : s.y)
    v = -v;  // mirrored in y: the loop runs clockwise
  auto r = fit_loop(s.x, s.y);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "a");
}

TEST_F(FitLoopBadData, RejectsBadOptions) {
  FitOptions o;
  o.m = 2;
  auto r = fit_loop(good.x, good.y, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "m");
  o = FitOptions{};
  o.n_candidates.clear();
  r = fit_loop(good.x, good.y, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "n_candidates");
  o = FitOptions{};
  o.reversals.threshold = 0.0;
  r = fit_loop(good.x, good.y, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "reversals.threshold");
}

}  // namespace
}  // namespace spmscan
