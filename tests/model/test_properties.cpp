// test_properties.cpp: loop properties against the papers' values, closed forms and quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "loop_support.hpp"
#include "model/binomial.hpp"
#include "model/loop.hpp"
#include "model/properties.hpp"
#include "model/units.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

using testing_model::make;

// Random valid parameter sets, fixed seed, for the property tests.
struct RandomParams {
  std::mt19937 rng{19950901};
  double u() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }
  LoopParams next(bool shifts) {
    LoopParams p;
    p.bx = 0.2 + 2.0 * u();
    p.a = p.bx * (0.02 + 0.6 * u());
    p.by = 0.2 + 2.0 * u();
    p.m = 1 + 2 * static_cast<int>(u() * 4);  // 1, 3, 5, 7
    p.n = 1 + static_cast<int>(u() * 6);      // 1 … 6
    if (shifts) {
      p.dalpha1_rad = 0.6 * (u() - 0.5);
      p.dalpha2_rad = 0.6 * (u() - 0.5);
      p.dalpha3_rad = 0.6 * (u() - 0.5);
    }
    return p;
  }
};

// The same curve run backwards (α → −α): clockwise, so its area must change sign.
class Reversed final : public Curve {
 public:
  explicit Reversed(const Curve& c) : c_(c) {}
  CurvePoint<double> at(double alpha) const override { return c_.at(-alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override {
    const CurvePoint<Jet> p = c_.jet_at(-alpha);
    return {{p.x.v, -p.x.d, p.x.dd}, {p.y.v, -p.y.d, p.y.dd}};
  }
  double branch_start(Branch b) const override { return -c_.branch_start(b); }
  double y_scale() const override { return c_.y_scale(); }

 private:
  const Curve& c_;
};

// ---------------------------------------------------------------- intercepts, remanence

TEST(PropertiesIntercepts, PlainLoopCrossesAtSplitPointsAndRemanence) {
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  const Loop l = make(p);
  const Intercepts xi = x_intercepts(l);
  ASSERT_EQ(xi.count, 2);
  EXPECT_NEAR(xi.value[0], -0.2, 1e-14);
  EXPECT_NEAR(xi.value[1], 0.2, 1e-14);
  EXPECT_NEAR(xi.alpha[0], kPi, 1e-14);  // descending branch
  EXPECT_NEAR(xi.alpha[1], 0.0, 1e-14);  // ascending branch
  const Intercepts yi = y_intercepts(l);
  ASSERT_EQ(yi.count, 2);
  const double c = 0.8 / std::sqrt(1.0 + std::pow(3.0, 2.0 / 3.0));  // (1995:11)
  EXPECT_NEAR(yi.value[0], -c, 1e-13);
  EXPECT_NEAR(yi.value[1], c, 1e-13);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(l.at(yi.alpha[i]).x, 0.0, 1e-14);
  EXPECT_NEAR(coercivity(l), 0.2, 1e-14);
  EXPECT_NEAR(remanence(l), c, 1e-13);
}

// Bat loops touch y = 0 without crossing it: y = by·sin²α (2020:26) and y = |by·sin α| (1995).
TEST(PropertiesIntercepts, BatLoopsTouchTheAxis) {
  for (int form = 0; form < 3; ++form) {
    LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
    if (form == 0) p.y_power = 2;
    if (form == 1) p.y_power = 4;
    if (form == 2) p.y_abs = true;
    const Loop l = make(p);
    const Intercepts xi = x_intercepts(l);
    ASSERT_EQ(xi.count, 2) << form;
    EXPECT_NEAR(xi.value[0], -0.2, 1e-12) << form;
    EXPECT_NEAR(xi.value[1], 0.2, 1e-12) << form;
    EXPECT_NEAR(coercivity(l), 0.2, 1e-12) << form;
  }
  // Astro (k odd) crosses through a triple zero: still two crossings.
  const Loop astro = make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3, .y_power = 3});
  EXPECT_EQ(x_intercepts(astro).count, 2);
  EXPECT_NEAR(coercivity(astro), 0.2, 1e-6);
}

// A Bat loop lowered by a hair crosses twice within one sample step; raised, it misses the axis.
TEST(PropertiesIntercepts, CloseCrossingPairsAndNearMisses) {
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1, .y_power = 2};
  p.dalpha3_rad = 1e-3;  // puts the minima of y off any sampling grid through α = 0
  p.y0 = -1e-8;  // sin²α = 1.25e-8: the crossings are 2.2e-4 rad apart, a sample step is 3.1e-3
  const Intercepts xi = x_intercepts(make(p));
  ASSERT_EQ(xi.count, 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(make(p).at(xi.alpha[i]).y, 0.0, 1e-15) << i;
    EXPECT_NEAR(std::abs(xi.value[i]), 0.2, 1e-3) << i;
  }
  EXPECT_LT(xi.value[0], xi.value[1]);
  EXPECT_LT(xi.value[2], xi.value[3]);
  p.y0 = +1e-6;
  EXPECT_EQ(x_intercepts(make(p)).count, 0);
  EXPECT_TRUE(std::isnan(coercivity(make(p))));
}

TEST(PropertiesRemanence, NumericMatchesClosedFormForMEqualsN) {
  RandomParams gen;
  for (int i = 0; i < 200; ++i) {
    LoopParams p = gen.next(false);
    p.n = p.m;
    const auto closed = remanence_closed(p);
    ASSERT_TRUE(closed.has_value());
    const Loop l = make(p);
    EXPECT_NEAR(remanence(l), *closed, 1e-12 * p.by) << i << " m=" << p.m;
    EXPECT_NEAR(hysteresis_percent(remanence(l), p.by),
                100.0 / std::sqrt(1.0 + std::pow(p.bx / p.a, 2.0 / p.m)), 1e-10);  // (1995:12)
    // (1995:13): (100/H_y)² − (100/H_x)^{2/m} = 1 with H_x = a/bx·100 %.
    const double hy = hysteresis_percent(*closed, p.by), hx = p.a / p.bx * 100.0;
    EXPECT_NEAR(std::pow(100.0 / hy, 2) - std::pow(100.0 / hx, 2.0 / p.m), 1.0, 1e-10);
  }
  EXPECT_EQ(*remanence_closed({.a = 0.0, .bx = 0.6, .by = 0.8, .m = 3, .n = 3}), 0.0);
}

TEST(PropertiesRemanence, ClosedFormOnlyWhereItApplies) {
  const LoopParams base{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  EXPECT_TRUE(remanence_closed(base).has_value());
  auto with = [&](void (*f)(LoopParams&)) {
    LoopParams p = base;
    f(p);
    return remanence_closed(p);
  };
  EXPECT_FALSE(with([](LoopParams& p) { p.n = 1; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.dalpha1_rad = 0.1; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.dalpha3_rad = 0.1; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.rotation_theta_rad = 0.1; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.skew_theta_rad = 0.1; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.y_power = 2; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.y_abs = true; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.x0 = 0.1; }).has_value());
}

// 1995 Fig. 4(a) and Table II: a PZT scanner fitted by a Leaf loop, H_y ≈ 11 %, β = 72.6°.
TEST(PropertiesRemanence, Fig4aLeafScanner) {
  const LoopParams p{.a = 32.6, .bx = 300.0, .by = 955.0, .m = 3, .n = 1};
  const Loop l = make(p);
  const double hy = hysteresis_percent(remanence(l), p.by);
  EXPECT_NEAR(hy, 11.0, 0.5);
  EXPECT_NEAR(hy, 10.6812, 1e-4);  // measured: c = 102.006 nm
  EXPECT_NEAR(leaf_beta(p) / kRadPerDeg, 72.6, 0.05);
  EXPECT_NEAR(coercivity(l), 32.6, 1e-12);
  EXPECT_FALSE(remanence_closed(p).has_value());
}

// (1995:14): the tangent to the unsplit curve (a = 0) at the saturation point meets x = 0 at c′.
TEST(PropertiesRemanence, SpontaneousPolarizationIsTangentIntercept) {
  for (int n = 1; n <= 6; ++n) {
    const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = n};
    LoopParams unsplit = p;
    unsplit.a = 0.0;
    const Loop l = make(unsplit);
    const double al = kPi / 2 - 1e-5;  // the tangent at α = π/2 as a limit (ẋ = ẏ = 0 there)
    const auto pt = l.at(al);
    const double intercept = pt.y - derivatives(l, al).dy_dx * pt.x;
    EXPECT_NEAR(intercept, spontaneous_polarization(p), 1e-8) << n;
    EXPECT_NEAR(spontaneous_polarization(p), 0.8 * (1.0 - 1.0 / n), 1e-15);
  }
}

// ---------------------------------------------------------------- derivatives

TEST(PropertiesDerivatives, JetsMatch1995ClosedForms) {
  RandomParams gen;
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const LoopParams p = gen.next(false);
    const Loop l = make(p);
    for (double al = 0.03; al < 6.28; al += 0.41) {
      const auto j = derivatives(l, al), c = derivatives_1995(p, al);
      if (std::abs(l.jet_at(al).x.d) < 1e-3 * (p.a + p.bx)) continue;  // near ẋ = 0
      EXPECT_NEAR(c.dy_dx, j.dy_dx, 1e-10 * (1.0 + std::abs(j.dy_dx))) << i << " " << al;
      EXPECT_NEAR(c.d2y_dx2, j.d2y_dx2, 1e-9 * (1.0 + std::abs(j.d2y_dx2))) << i << " " << al;
      ++checked;
    }
  }
  EXPECT_GT(checked, 2500);
  // At the split point α = 0 of a Leaf loop the n(n−1)·sin^{n+1}α·cot³α term of (1995:24) is
  // 0·∞ as printed; its limit 0 must be taken.
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1};
  const double d2 = derivatives(make(p), 0.0).d2y_dx2;
  EXPECT_TRUE(std::isfinite(d2));
  EXPECT_NEAR(derivatives_1995(p, 0.0).d2y_dx2, d2, 1e-12);
  EXPECT_NEAR(derivatives_1995(p, 0.0).dy_dx, 0.8 / 0.6, 1e-15);
}

// dy/dx and d²y/dx² against divided differences of points on the curve, for every derived form.
TEST(PropertiesDerivatives, MatchDividedDifferences) {
  RandomParams gen;
  const double h = 1e-4;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    LoopParams p = gen.next(true);
    if (i % 4 == 1) p.rotation_theta_rad = 0.25;
    if (i % 4 == 2) {
      p.skew_theta_rad = -0.2;
      p.skew_kappa_rad = 0.15;
    }
    if (i % 4 == 3) p.y_power = 3;
    const Loop l = make(p);
    for (double al = 0.1; al < 6.2; al += 0.53) {
      const auto p0 = l.at(al - h), p1 = l.at(al), p2 = l.at(al + h);
      const double s01 = (p1.y - p0.y) / (p1.x - p0.x), s12 = (p2.y - p1.y) / (p2.x - p1.x);
      const double slope = (p2.y - p0.y) / (p2.x - p0.x);
      const double curv = 2.0 * (s12 - s01) / (p2.x - p0.x);
      const auto d = derivatives(l, al);
      // Skip points near ẋ = 0, where dy/dx diverges and differences lose all accuracy.
      if (std::abs(l.jet_at(al).x.d) < 0.05 * (p.a + p.bx)) continue;
      EXPECT_NEAR(d.dy_dx, slope, 1e-6 * (1.0 + std::abs(d.dy_dx))) << i << " " << al;
      EXPECT_NEAR(d.d2y_dx2, curv, 1e-4 * (1.0 + std::abs(d.d2y_dx2))) << i << " " << al;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
}

// ---------------------------------------------------------------- area

// (2020:82) for the 1995 loops of Fig. 1, all three types, against the contour integral.
TEST(AreaClosed, Eq82MatchesContourForFig1Loops) {
  for (int m : {1, 3, 5}) {
    for (int n : {1, 2, 3}) {
      const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = n};
      const auto s = area_closed(p);
      ASSERT_TRUE(s.has_value());
      EXPECT_EQ(s->formula, AreaFormula::k2020_82);
      const double expect = kPi * 0.2 * 0.8 * binomial(m, (m - 1) / 2) / std::pow(2.0, m - 1);
      EXPECT_NEAR(s->value, expect, 1e-15);
      EXPECT_NEAR(area_contour(make(p)), s->value, 1e-14) << m << " " << n;
    }
  }
  // The 1995 text: m = n = 3 gives S = 3/4·π·a·by; the area falls with m (S5 < S3 < S1).
  EXPECT_NEAR(area_closed({.a = 0.2, .bx = 0.6, .by = 0.8})->value, 0.75 * kPi * 0.2 * 0.8, 1e-15);
  EXPECT_NEAR(area_contour(make({.a = 0.2, .bx = 0.6, .by = 0.8})), 0.75 * kPi * 0.16, 1e-14);
  const double s1 = area_closed({.m = 1})->value, s3 = area_closed({.m = 3})->value,
               s5 = area_closed({.m = 5})->value;
  EXPECT_LT(s5, s3);
  EXPECT_LT(s3, s1);
}

// S = ∮ x dy > 0 counter-clockwise (α increasing); the reversed curve has −S.
TEST(AreaContour, SignFollowsOrientation) {
  const Loop l = make({.a = 0.2, .bx = 0.6, .by = 0.8});
  EXPECT_GT(area_contour(l), 0.0);
  EXPECT_NEAR(area_contour(Reversed(l)), -area_contour(l), 1e-14);
  // The symmetric form (1995:25) gives the same number on the same samples.
  const int n = 4096;
  double sym = 0.0;
  for (int j = 0; j < n; ++j) {
    const auto p = l.jet_at(2 * kPi * j / n);
    sym += 0.5 * (p.x.v * p.y.d - p.y.v * p.x.d);
  }
  EXPECT_NEAR(sym * 2 * kPi / n, area_contour(l), 1e-14);
}

// (1995:27) holds for every n, odd or even (2020 text after eq. 82), and equals (2020:82) for all m
// — at m = 1 only with the convention C_0^{−1} = 0.
TEST(AreaClosed, Eq1995_27HoldsForEveryN) {
  auto s27 = [](int m, double a, double by) {
    return (0.5 * binomial(m + 1, (m + 1) / 2) +
            m * (binomial(m - 1, (m - 1) / 2) - binomial(m - 1, (m - 3) / 2))) /
           std::ldexp(1.0, m) * kPi * a * by;
  };
  for (int m = 1; m <= kMaxPower; m += 2) {
    const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = 1};
    EXPECT_NEAR(s27(m, 0.2, 0.8), area_closed(p)->value, 1e-13 * area_closed(p)->value) << m;
  }
  // At m = 1 the lower index (m − 3)/2 = −1: the term is 0 only by the convention.
  EXPECT_EQ((1 - 3) / 2, -1);
  EXPECT_EQ(binomial(0, -1), 0.0);
  for (int m : {1, 3, 5, 7}) {
    for (int n = 1; n <= 6; ++n) {
      const LoopParams p{.a = 0.3, .bx = 0.7, .by = 1.1, .m = m, .n = n};
      EXPECT_NEAR(area_contour(make(p)), s27(m, 0.3, 1.1), 1e-13) << m << " " << n;
    }
  }
}

// (2020:79) with random phase shifts, odd and even n, against the contour integral.
TEST(AreaClosed, Eq79MatchesContourWithPhaseShifts) {
  RandomParams gen;
  for (int i = 0; i < 400; ++i) {
    LoopParams p = gen.next(true);
    if (i % 3 == 0) {  // shift and skew along x (2020:29) do not change the area
      p.x0 = 0.5;
      p.y0 = -0.3;
      p.skew_theta_rad = 0.4 * (gen.u() - 0.5);
    }
    const auto s = area_closed(p);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->formula, AreaFormula::k2020_79);
    EXPECT_NEAR(area_contour(make(p)), s->value, 1e-12 * (1.0 + std::abs(s->value)))
        << i << " m=" << p.m << " n=" << p.n;
  }
}

// The other forms of (2020:79) through the first harmonic A1·cos α + B1·sin α of x (2020:25):
// S = (A1·cos Δα3 − B1·sin Δα3)·π·by holds always; the middle form with Am1 = √(A1² + B1²) and
// tan φ1 = B1/A1 (2020:8) equals it only while A1 > 0. A loop squeezed by Δα2 < 0 has A1 < 0
// and a negative area (net clockwise, 2020 §II.D.4), and the middle form gets the sign wrong.
TEST(AreaClosed, Eq79FirstHarmonicForms) {
  auto check = [](const LoopParams& p, bool a1_negative) {
    const Loop l = make(p);
    const int n = 1024;
    double a1 = 0.0, b1 = 0.0;
    for (int j = 0; j < n; ++j) {
      const double al = 2 * kPi * j / n;
      a1 += l.at(al).x * std::cos(al) * 2.0 / n;
      b1 += l.at(al).x * std::sin(al) * 2.0 / n;
    }
    const double d3 = p.dalpha3_rad, s = area_closed(p)->value;
    EXPECT_NEAR((a1 * std::cos(d3) - b1 * std::sin(d3)) * kPi * p.by, s, 1e-13);
    EXPECT_NEAR(area_contour(l), s, 1e-13);
    const double am1 = std::hypot(a1, b1), tphi = b1 / a1;
    const double middle =
        am1 * (std::cos(d3) - tphi * std::sin(d3)) / std::sqrt(tphi * tphi + 1) * kPi * p.by;
    EXPECT_EQ(a1 < 0.0, a1_negative);
    EXPECT_NEAR(middle, a1_negative ? -s : s, 1e-13);
  };
  check({.a = 0.2,
         .bx = 0.6,
         .by = 0.8,
         .m = 3,
         .n = 3,
         .dalpha1_rad = 0.2,
         .dalpha2_rad = 0.1,
         .dalpha3_rad = -0.15},
        false);
  const LoopParams squeezed{.a = 0.02, .bx = 0.6, .by = 0.8, .m = 3, .n = 3, .dalpha2_rad = -0.3};
  check(squeezed, true);
  EXPECT_LT(area_closed(squeezed)->value, 0.0);
}

// (2020:80): with Δα2 = Δα3 the area depends on Δα1 − Δα3 only; (2020:81) at m = 1.
TEST(AreaClosed, Eq80And81) {
  for (int m : {1, 3, 5}) {
    for (int n : {1, 2, 3, 4}) {
      const LoopParams p{.a = 0.2,
                         .bx = 0.6,
                         .by = 0.8,
                         .m = m,
                         .n = n,
                         .dalpha1_rad = 0.35,
                         .dalpha2_rad = -0.1,
                         .dalpha3_rad = -0.1};
      const double s80 = binomial(m, (m - 1) / 2) * kPi * 0.2 * 0.8 /
                         (std::ldexp(1.0, m - 1) * std::pow(std::cos(0.45), m - 1));
      EXPECT_NEAR(area_closed(p)->value, s80, 1e-14) << m << " " << n;
      EXPECT_NEAR(area_contour(make(p)), s80, 1e-13) << m << " " << n;
      if (m == 1) {
        EXPECT_NEAR(s80, kPi * 0.2 * 0.8, 1e-15);
      }
    }
  }
}

// Skew along x (2020:29) keeps the area of (2020:82), for every n.
TEST(AreaClosed, SkewKeepsEq82) {
  for (int m : {1, 3, 5}) {
    for (int n = 1; n <= 4; ++n) {
      for (double th : {-0.4, 0.2, 0.6}) {
        LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = n};
        const double s82 = area_closed(p)->value;
        p.skew_theta_rad = th;
        ASSERT_TRUE(area_closed(p).has_value());
        EXPECT_EQ(area_closed(p)->formula, AreaFormula::k2020_82);
        EXPECT_EQ(area_closed(p)->value, s82);
        EXPECT_NEAR(area_contour(make(p)), s82, 1e-13) << m << " " << n << " " << th;
      }
    }
  }
}

// (2020:83) for skew with curvature κ and (2020:85) for rotation against the contour integral,
// odd n; and their printed special cases (2020:84), (2020:86) for m = n = 3.
TEST(AreaClosed, Eq83And85MatchContour) {
  for (int m : {1, 3, 5, 7, 9}) {
    for (int n : {1, 3, 5, 7, 9}) {
      for (double ang : {-0.5, -0.2, 0.3, 0.7}) {
        LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = n};
        p.skew_theta_rad = 0.25;
        p.skew_kappa_rad = ang;
        auto s = area_closed(p);
        ASSERT_TRUE(s.has_value());
        EXPECT_EQ(s->formula, AreaFormula::k2020_83);
        EXPECT_NEAR(area_contour(make(p)), s->value, 1e-13) << m << " " << n << " " << ang;
        p.skew_theta_rad = -0.3;  // (2020:83) does not depend on θ
        EXPECT_NEAR(area_contour(make(p)), s->value, 1e-13) << m << " " << n << " " << ang;

        LoopParams r{.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = n};
        r.rotation_theta_rad = ang;
        s = area_closed(r);
        ASSERT_TRUE(s.has_value());
        EXPECT_EQ(s->formula, AreaFormula::k2020_85);
        EXPECT_NEAR(area_contour(make(r)), s->value, 1e-13) << m << " " << n << " " << ang;
      }
    }
  }
  const double a = 0.2, bx = 0.6, by = 0.8, k = 0.3, th = 0.26;
  LoopParams p{
      .a = a, .bx = bx, .by = by, .m = 3, .n = 3, .skew_theta_rad = th, .skew_kappa_rad = k};
  EXPECT_NEAR(area_closed(p)->value, 3.0 / 8 * kPi * a * (bx * std::tan(k) + 2 * by), 1e-15);
  LoopParams r{.a = a, .bx = bx, .by = by, .m = 3, .n = 3, .rotation_theta_rad = th};
  const double s86 =
      3.0 / 8 * kPi * a * (std::sin(th) * (bx * std::cos(th) - by * std::sin(th)) + 2 * by);
  EXPECT_NEAR(area_closed(r)->value, s86, 1e-15);
  // Opposite rotations give different areas (2020 text after eq. 85).
  r.rotation_theta_rad = -th;
  EXPECT_GT(std::abs(area_closed(r)->value - s86), 1e-3);
}

TEST(AreaClosed, RandomTiltsMatchContour) {
  RandomParams gen;
  for (int i = 0; i < 300; ++i) {
    LoopParams p = gen.next(false);
    p.n |= 1;  // odd n
    if (i % 2 == 0) {
      p.rotation_theta_rad = 1.2 * (gen.u() - 0.5);
    } else {
      p.skew_theta_rad = 1.2 * (gen.u() - 0.5);
      p.skew_kappa_rad = 1.2 * (gen.u() - 0.5);
    }
    const auto s = area_closed(p);
    ASSERT_TRUE(s.has_value());
    EXPECT_NEAR(area_contour(make(p)), s->value, 1e-12 * (1.0 + std::abs(s->value))) << i;
  }
}

TEST(AreaClosed, NoClosedFormWhereThePapersGiveNone) {
  const LoopParams base{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  auto with = [&](void (*f)(LoopParams&)) {
    LoopParams p = base;
    f(p);
    return area_closed(p);
  };
  EXPECT_FALSE(with([](LoopParams& p) { p.y_power = 2; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.y_power = 3; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) { p.y_abs = true; }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) {
                 p.rotation_theta_rad = 0.2;
                 p.dalpha1_rad = 0.1;
               }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) {
                 p.skew_kappa_rad = 0.2;
                 p.dalpha3_rad = 0.1;
               }).has_value());
  EXPECT_FALSE(with([](LoopParams& p) {
    p.rotation_theta_rad = 0.2;
    p.n = 2;
  }));
  EXPECT_FALSE(with([](LoopParams& p) { p.m = 2; }).has_value());  // invalid parameters
  EXPECT_STREQ(area_formula_name(AreaFormula::k2020_79), "2020:79");
  EXPECT_STREQ(area_formula_name(AreaFormula::k2020_85), "2020:85");
  EXPECT_STREQ(area_formula_name(AreaFormula::kNone), "none");
}

// ---------------------------------------------------------------- harmonic linearization

// The 1995 check value after eq. 39: φ = −18.4° for Fig. 1(c), curve II.
TEST(Harmonic, PhaseCheckValue) {
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  const auto h = harmonic_linearization_closed(p);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->phase_rad / kRadPerDeg, -18.4, 0.05);
  EXPECT_NEAR(harmonic_linearization(make(p)).phase_rad / kRadPerDeg, -18.4, 0.05);
  EXPECT_NEAR(h->phase_rad, -std::atan(1.0 / 3.0), 1e-15);
}

// The 1995 text after eq. 37: m = n = 3 gives q = 4·bx·by/(3(a²+bx²)), q̂ = −4·a·by/(3(a²+bx²)).
TEST(Harmonic, ClassicalM3N3Coefficients) {
  RandomParams gen;
  for (int i = 0; i < 100; ++i) {
    LoopParams p = gen.next(false);
    p.m = p.n = 3;
    const double den = 3.0 * (p.a * p.a + p.bx * p.bx);
    const auto h = harmonic_linearization_closed(p);
    ASSERT_TRUE(h.has_value());
    EXPECT_NEAR(h->q_bx, 4.0 * p.bx * p.by / den, 1e-14 * (1 + h->q_bx));
    EXPECT_NEAR(h->qhat_bx, -4.0 * p.a * p.by / den, 1e-14 * (1 + std::abs(h->qhat_bx)));
    const auto q = harmonic_linearization(make(p));
    EXPECT_NEAR(q.q_bx, 4.0 * p.bx * p.by / den, 1e-12 * (1 + q.q_bx));
    EXPECT_NEAR(q.qhat_bx, -4.0 * p.a * p.by / den, 1e-12 * (1 + std::abs(q.qhat_bx)));
  }
}

TEST(Harmonic, QuadratureMatchesClosedForms) {
  RandomParams gen;
  for (int i = 0; i < 400; ++i) {
    LoopParams p = gen.next(false);
    if (i % 5 == 0) p.x0 = 0.3;  // a bias shifts the mean, not the first harmonic
    const auto c = harmonic_linearization_closed(p);
    ASSERT_TRUE(c.has_value());
    const auto q = harmonic_linearization(make(p));
    const double t = 1e-12;
    EXPECT_NEAR(q.q_by, c->q_by, t * (1 + std::abs(c->q_by))) << i;
    EXPECT_NEAR(q.qhat_by, c->qhat_by, t * (1 + std::abs(c->qhat_by))) << i;
    EXPECT_NEAR(q.q_bx, c->q_bx, t * (1 + std::abs(c->q_bx))) << i;
    EXPECT_NEAR(q.qhat_bx, c->qhat_bx, t * (1 + std::abs(c->qhat_bx))) << i;
    EXPECT_NEAR(q.amplitude, c->amplitude, t * (1 + c->amplitude)) << i;
    EXPECT_NEAR(q.phase_rad, c->phase_rad, t) << i;
    // (1995:38) is |W| and (1995:39) arg W of (1995:37).
    EXPECT_NEAR(c->amplitude, std::hypot(c->q_bx, c->qhat_bx), 1e-13 * c->amplitude);
    EXPECT_NEAR(c->phase_rad, std::atan2(c->qhat_bx, c->q_bx), 1e-14);
    const std::complex<double> w = 1.0 / std::complex<double>(c->q_by, c->qhat_by);
    EXPECT_NEAR(w.real(), c->q_bx, 1e-12 * c->amplitude);
    EXPECT_NEAR(w.imag(), c->qhat_bx, 1e-12 * c->amplitude);
    if (p.n % 2 == 0) {  // Crescent: q(by) = 0 by the convention, the output lags by 90°
      EXPECT_EQ(c->q_by, 0.0);
      EXPECT_NEAR(c->phase_rad, -kPi / 2, 1e-15);
    }
    EXPECT_LT(c->phase_rad, 0.0);  // the output lags
  }
}

// (1995:31) as printed, with y = by·sin(α + Δα3): the phasor ratio equals the integrals taken
// over ψ = α + Δα3, so phase shifts need no special case.
TEST(Harmonic, QuadratureIs1995Eq31WithShifts) {
  RandomParams gen;
  for (int i = 0; i < 100; ++i) {
    const LoopParams p = gen.next(true);
    const Loop l = make(p);
    const int n = 2000;
    double qs = 0.0, qc = 0.0;
    for (int j = 0; j < n; ++j) {
      const double psi = 2 * kPi * (j + 0.5) / n;
      const double x = l.at(psi - p.dalpha3_rad).x;
      qs += x * std::sin(psi);
      qc += x * std::cos(psi);
    }
    const double k = 2 * kPi / n / (kPi * p.by);  // 1/(π·by)·dψ
    const auto h = harmonic_linearization(l);
    EXPECT_NEAR(h.q_by, qs * k, 1e-12 * (1 + std::abs(h.q_by))) << i;
    EXPECT_NEAR(h.qhat_by, qc * k, 1e-12 * (1 + std::abs(h.qhat_by))) << i;
  }
  // Equal shifts Δα1 = Δα2 = Δα3 only move α: the linearization is the plain loop's.
  const LoopParams plain{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 5, .n = 3};
  LoopParams p = plain;
  p.dalpha1_rad = p.dalpha2_rad = p.dalpha3_rad = 0.37;
  const auto h = harmonic_linearization(make(p));
  EXPECT_NEAR(h.phase_rad, harmonic_linearization_closed(plain)->phase_rad, 1e-13);
  EXPECT_NEAR(h.amplitude, harmonic_linearization_closed(plain)->amplitude, 1e-13);
  EXPECT_FALSE(harmonic_linearization_closed(p).has_value());
}

// The 1995 theorem after eq. 39: |φ5| < |φ3| < |φ1|, and Leaf loops lag least for the same m, a,
// bx.
TEST(Harmonic, PhaseLagOrdering) {
  auto phi = [](int m, int n) {
    return std::abs(
        harmonic_linearization_closed({.a = 0.2, .bx = 0.6, .by = 0.8, .m = m, .n = n})->phase_rad);
  };
  for (int n : {1, 3, 5}) {
    EXPECT_LT(phi(5, n), phi(3, n));
    EXPECT_LT(phi(3, n), phi(1, n));
  }
  for (int m : {1, 3, 5}) {
    EXPECT_LT(phi(m, 1), phi(m, 3));
    EXPECT_LT(phi(m, 3), phi(m, 5));
  }
  // Wider loops lag more.
  EXPECT_LT(std::abs(harmonic_linearization_closed({.a = 0.1})->phase_rad),
            std::abs(harmonic_linearization_closed({.a = 0.3})->phase_rad));
}

TEST(Harmonic, DegenerateCases) {
  // No closed form with shifts, tilt or a non-harmonic y.
  EXPECT_FALSE(harmonic_linearization_closed({.dalpha2_rad = 0.1}).has_value());
  EXPECT_FALSE(harmonic_linearization_closed({.skew_theta_rad = 0.1}).has_value());
  EXPECT_FALSE(harmonic_linearization_closed({.y_power = 2}).has_value());
  // Unsplit Crescent: x = bx·sin²α has no first harmonic, W is unbounded.
  const LoopParams unsplit{.a = 0.0, .bx = 0.6, .by = 0.8, .m = 3, .n = 2};
  EXPECT_FALSE(harmonic_linearization_closed(unsplit).has_value());
  const auto u = harmonic_linearization(make(unsplit));
  EXPECT_TRUE(std::isinf(u.amplitude));
  EXPECT_EQ(u.q_by, 0.0);
  // Bat: y = by·sin²α has no first harmonic, the loop passes none on.
  const auto b = harmonic_linearization(make({.y_power = 2}));
  EXPECT_EQ(b.amplitude, 0.0);
  EXPECT_TRUE(std::isnan(b.q_by));
}

}  // namespace
}  // namespace spmscan
