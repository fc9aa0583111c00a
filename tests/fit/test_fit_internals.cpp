// test_fit_internals.cpp: the fit's residuals against the HCE and finite differences; bias of σ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fit/fit.hpp"
#include "fit/residuals.hpp"
#include "hce/inverse.hpp"
#include "model/loop.hpp"

namespace spmscan::fit_detail {
namespace {

constexpr double kPi = std::numbers::pi;

LoopParams random_loop(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LoopParams p;
  p.bx = 0.5 + u(rng);
  p.a = p.bx * (0.05 + 0.25 * u(rng));
  p.by = 0.5 + u(rng);
  p.m = 1 + 2 * static_cast<int>(u(rng) * 4);
  p.n = 1 + static_cast<int>(u(rng) * 5);
  p.dalpha1_rad = 0.3 * (u(rng) - 0.5);
  p.dalpha2_rad = 0.3 * (u(rng) - 0.5);
  if (p.n >= 2) p.skew_theta_rad = 0.3 * (u(rng) - 0.5);
  p.x0 = 0.2 * (u(rng) - 0.5);
  p.y0 = 0.2 * (u(rng) - 0.5);
  return p;
}

// The residuals in x are the closed-form HCE (1995:8 generalized): x_model = HceInverse::drive.
TEST(XResiduals, AgreeWithTheHce) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    const LoopParams p = random_loop(rng);
    const HceInverse inv = HceInverse::make(Loop::make(p).value()).value();
    std::vector<double> x(50), y(50);
    std::vector<std::int8_t> dir(50);
    std::vector<std::size_t> use(50);
    for (std::size_t i = 0; i < x.size(); ++i) {
      y[i] = p.y0 + 0.99 * p.by * u(rng);
      x[i] = u(rng);
      dir[i] = u(rng) > 0 ? 1 : -1;
      use[i] = i;
    }
    const XResiduals res(x, y, dir, use, p.m, p.n);
    Eigen::VectorXd r(static_cast<Eigen::Index>(res.size()));
    ASSERT_TRUE(res.eval(from_loop_params(p), r, nullptr));
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(r[static_cast<Eigen::Index>(i)], inv.drive(y[i], dir[i]) - x[i], 1e-12) << t;
    }
  }
}

// Central differences of the residuals against their analytic Jacobians (implicit function
// theorem for the residuals in y, the anchors by the envelope theorem).
// Central differences of the residuals against their analytic Jacobians (implicit function
// theorem for the residuals in y, the anchors by the envelope theorem): the largest column
// mismatch relative to the whole Jacobian's norm.
template <class Res>
double jacobian_mismatch(const Res& res, const Theta& p, std::vector<int> params,
                         const std::vector<bool>& skip = {}) {
  const auto rows = static_cast<Eigen::Index>(res.size());
  Eigen::VectorXd r(rows), rp(rows), rm(rows);
  Eigen::MatrixXd jac;
  EXPECT_TRUE(res.eval(p, r, &jac));
  Eigen::MatrixXd fd(rows, kParamCount);
  fd.setZero();
  for (int q : params) {
    const double h = 1e-6;
    Theta pp = p, pm = p;
    pp[q] += h;
    pm[q] -= h;
    res.eval(pp, rp, nullptr);
    res.eval(pm, rm, nullptr);
    fd.col(q) = (rp - rm) / (2.0 * h);
  }
  for (std::size_t i = 0; i < skip.size(); ++i) {
    if (skip[i]) {
      jac.row(static_cast<Eigen::Index>(i)).setZero();
      fd.row(static_cast<Eigen::Index>(i)).setZero();
    }
  }
  double worst = 0.0;
  for (int q : params)
    worst = std::max(worst, (jac.col(q) - fd.col(q)).norm() / fd.norm());
  return worst;
}

TEST(YResiduals, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(21);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int t = 0; t < 30; ++t) {
    const LoopParams truth = random_loop(rng);
    const Loop loop = Loop::make(truth).value();
    std::vector<double> x, y;
    for (int i = 0; i < 800; ++i) {
      const auto pt = loop.at(0.3 + 2.0 * kPi * 2.0 * i / 800);
      x.push_back(pt.x);
      y.push_back(pt.y + 0.003 * gauss(rng));
    }
    const Directions xd = find_directions(x);
    Anchors an;
    an.enabled = true;
    an.weight = {3.0, 3.0, 2.0, 2.0};
    Theta p = from_loop_params(truth);  // evaluate a little off the truth
    p[kA] *= 1.01;
    p[kD1] += 0.01;
    p[kBy] *= 0.995;
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    const YResiduals res(x, y, xd.dir, truth.m, truth.n, an, 0.1 * (*hi - *lo));
    std::vector<int> q{kA, kBx, kBy, kY0, kX0};
    if (!(truth.m == 1 && truth.n == 1)) {
      q.push_back(kD1);
      q.push_back(kD2);
    }
    if (truth.n >= 2) q.push_back(kT);
    // y(x) has a square-root singularity at the extremes of x (a vertical tangent), where a
    // point switches between a root and the extreme: central differences across it are
    // meaningless, so those rows are left out; elsewhere the derivative is exact.
    std::vector<bool> skip(res.size(), false);
    for (std::size_t t : xd.turns)
      for (std::size_t i = t > 2 ? t - 2 : 0; i <= std::min(t + 2, x.size() - 1); ++i)
        skip[i] = true;
    EXPECT_LT(jacobian_mismatch(res, p, q, skip), 1e-3) << "m=" << truth.m << " n=" << truth.n;
  }
}

TEST(XResiduals, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 30; ++t) {
    const LoopParams truth = random_loop(rng);
    std::vector<double> x(300), y(300);
    std::vector<std::int8_t> dir(300);
    std::vector<std::size_t> use(300);
    for (std::size_t i = 0; i < x.size(); ++i) {
      y[i] = truth.y0 + 0.9 * truth.by * u(rng);
      x[i] = u(rng);
      dir[i] = i % 2 == 0 ? 1 : -1;
      use[i] = i;
    }
    const XResiduals res(x, y, dir, use, truth.m, truth.n);
    EXPECT_LT(
        jacobian_mismatch(res, from_loop_params(truth), {kA, kBx, kBy, kD1, kD2, kT, kX0, kY0}),
        1e-6);
  }
}

// The fit reports Δα1, Δα2 in [−π/2, π/2]: a shift by π leaves every loop as it is ((2020:23)
// flips â or b̂x with the sign of cos^m or sin^n for odd powers; even n is π-periodic anyway).
TEST(PhaseShifts, ArePiPeriodic) {
  std::mt19937 rng(5);
  for (int t = 0; t < 50; ++t) {
    const LoopParams p = random_loop(rng);
    LoopParams q = p;
    q.dalpha1_rad += kPi;
    q.dalpha2_rad -= kPi;
    const Loop lp = Loop::make(p).value(), lq = Loop::make(q).value();
    for (int i = 0; i < 64; ++i) {
      const double alpha = 2.0 * kPi * i / 64;
      EXPECT_NEAR(lp.at(alpha).x, lq.at(alpha).x, 1e-9) << t;
      EXPECT_NEAR(lp.at(alpha).y, lq.at(alpha).y, 1e-12) << t;
    }
  }
}

// The reported standard errors describe the scatter of the estimates over repeated noisy fits.
TEST(FitUncertainty, MatchesTheScatterOverRepeatedFits) {
  const LoopParams truth{.a = 30.0, .bx = 150.0, .by = 20.0, .m = 3, .n = 1};
  const Loop loop = Loop::make(truth).value();
  std::mt19937 rng(99);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr int kRuns = 40;
  std::vector<double> a, by;
  double sigma_a = 0.0, sigma_by = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    std::vector<double> x, y;
    for (int i = 0; i < 1500; ++i) {
      const auto pt = loop.at(1.0 + 2.0 * kPi * 2.0 * i / 1500);
      x.push_back(pt.x);
      y.push_back(pt.y + 0.1 * gauss(rng));
    }
    FitOptions o;
    o.model = FitModel::k1995;
    o.m = 3;
    o.n = 1;
    auto r = fit_loop(x, y, o);
    ASSERT_TRUE(r.ok()) << r.error().message();
    a.push_back(r->params.a);
    by.push_back(r->params.by);
    sigma_a += r->uncertainty.a / kRuns;
    sigma_by += r->uncertainty.by / kRuns;
  }
  auto spread = [](const std::vector<double>& v) {
    double mean = 0.0, ss = 0.0;
    for (double e : v)
      mean += e / v.size();
    for (double e : v)
      ss += (e - mean) * (e - mean);
    return std::sqrt(ss / (v.size() - 1));
  };
  // 40 runs estimate a standard deviation to about ±11 %; allow a factor 1.6 either way.
  EXPECT_GT(sigma_a / spread(a), 1.0 / 1.6);
  EXPECT_LT(sigma_a / spread(a), 1.6);
  EXPECT_GT(sigma_by / spread(by), 1.0 / 1.6);
  EXPECT_LT(sigma_by / spread(by), 1.6);
}

}  // namespace
}  // namespace spmscan::fit_detail
