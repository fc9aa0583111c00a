// test_loop.cpp: the loop of both papers — validation, corrected parameters, symmetry, derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "loop_support.hpp"
#include "model/composite.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

using testing_model::make;

// Random valid parameter sets, fixed seed: the property tests below run over these.
struct RandomLoops {
  std::mt19937 rng{20261214};
  LoopParams next(bool shifts = true) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LoopParams p;
    p.bx = 0.2 + 2.0 * u(rng);
    p.a = p.bx * 0.6 * u(rng);
    p.by = 0.2 + 2.0 * u(rng);
    p.m = 1 + 2 * static_cast<int>(u(rng) * 4);  // 1, 3, 5, 7
    p.n = 1 + static_cast<int>(u(rng) * 5);      // 1 … 5
    if (shifts) {
      p.dalpha1_rad = 0.6 * (u(rng) - 0.5);
      p.dalpha2_rad = 0.6 * (u(rng) - 0.5);
      p.dalpha3_rad = 0.6 * (u(rng) - 0.5);
    }
    return p;
  }
};

TEST(LoopParams, DefaultsAreValid) {
  EXPECT_TRUE(validate(LoopParams{}).ok());
}

TEST(LoopParams, RejectsEachInvalidFieldByName) {
  struct Case {
    const char* field;
    void (*mutate)(LoopParams&);
  } cases[] = {
      {"m", [](LoopParams& p) { p.m = 2; }},
      {"m", [](LoopParams& p) { p.m = 0; }},
      {"n", [](LoopParams& p) { p.n = 0; }},
      {"bx", [](LoopParams& p) { p.bx = 0.0; }},
      {"by", [](LoopParams& p) { p.by = -1.0; }},
      {"a", [](LoopParams& p) { p.a = -0.1; }},
      {"a", [](LoopParams& p) { p.a = std::nan(""); }},
      {"bx", [](LoopParams& p) { p.bx = INFINITY; }},
      {"dalpha2_rad", [](LoopParams& p) { p.dalpha2_rad = NAN; }},
      {"skew_theta_rad", [](LoopParams& p) { p.skew_theta_rad = kPi / 2; }},
      {"y_power", [](LoopParams& p) { p.y_power = 0; }},
      {"y_power",
       [](LoopParams& p) {
         p.y_abs = true;
         p.y_power = 2;
       }},
      {"rotation_theta_rad",
       [](LoopParams& p) {
         p.rotation_theta_rad = 0.1;
         p.skew_theta_rad = 0.1;
       }},
  };
  for (const auto& c : cases) {
    LoopParams p;
    c.mutate(p);
    auto r = validate(p);
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.error().field, c.field);
    EXPECT_NE(r.error().message().find(c.field), std::string::npos);
    EXPECT_FALSE(r.error().allowed.empty());
  }
}

TEST(LoopParams, RejectsSingularPhaseShifts) {
  // m = n = 1, Δα1 = π/2, Δα2 = Δα3 = 0: the (2020:23) denominator sin(π/2)·0 + cos(π/2)·1 = 0.
  LoopParams p;
  p.m = 1;
  p.n = 1;
  p.dalpha1_rad = kPi / 2;
  auto r = validate(p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().field.find("dalpha"), std::string::npos);
}

TEST(Loop, PlainLoopIs1995Model) {
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  const Loop l = make(p);
  for (double al = -3.0; al < 3.0; al += 0.37) {
    const auto pt = l.at(al);
    EXPECT_NEAR(pt.x, 0.2 * std::pow(std::cos(al), 3) + 0.6 * std::pow(std::sin(al), 3), 1e-15);
    EXPECT_NEAR(pt.y, 0.8 * std::sin(al), 1e-15);
  }
  EXPECT_EQ(l.corrected().a_hat, 0.2);
  EXPECT_EQ(l.corrected().bx_hat, 0.6);
}

TEST(Loop, CorrectedParamsKeepSplitAndSaturationPoints) {
  RandomLoops gen;
  for (int i = 0; i < 500; ++i) {
    const LoopParams p = gen.next();
    const Loop l = make(p);
    const auto split = l.at(-p.dalpha3_rad);         // y = 0 on the ascending branch
    const auto sat = l.at(kPi / 2 - p.dalpha3_rad);  // y = by
    EXPECT_NEAR(split.y, 0.0, 1e-12);
    EXPECT_NEAR(split.x, p.a, 1e-10 * (1 + p.bx)) << i;
    EXPECT_NEAR(sat.y, p.by, 1e-12);
    EXPECT_NEAR(sat.x, p.bx, 1e-10 * (1 + p.bx)) << i;
  }
}

// (2020:16), (2020:19) are special cases of (2020:23); (2020:21) agrees only for odd n.
TEST(Loop, SpecialCasesOfCorrectedParams) {
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  p.dalpha1_rad = 0.3;
  auto c = corrected_params(p).value();
  EXPECT_NEAR(c.a_hat, p.a / std::pow(std::cos(0.3), 3), 1e-14);          // (2020:16)
  EXPECT_NEAR(c.bx_hat, p.bx + p.a * std::pow(std::tan(0.3), 3), 1e-14);  // (2020:16)
  p.dalpha1_rad = 0.0;
  p.dalpha2_rad = 0.3;
  c = corrected_params(p).value();
  EXPECT_NEAR(c.a_hat, p.a - p.bx * std::pow(std::tan(0.3), 3), 1e-14);  // (2020:19)
  EXPECT_NEAR(c.bx_hat, p.bx / std::pow(std::cos(0.3), 3), 1e-14);       // (2020:19)

  auto eq21 = [](const LoopParams& q) {
    const double s = std::sin(q.dalpha3_rad), co = std::cos(q.dalpha3_rad);
    const double den = std::pow(s, q.m + q.n) + std::pow(co, q.m + q.n);
    return CorrectedParams{(q.a * std::pow(co, q.n) + q.bx * std::pow(s, q.n)) / den,
                           (q.bx * std::pow(co, q.m) - q.a * std::pow(s, q.m)) / den};
  };
  for (int n : {1, 3, 5}) {  // odd n: (2020:21) is right
    LoopParams q{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = n, .dalpha3_rad = 0.3};
    const auto c21 = eq21(q);
    const auto c23 = corrected_params(q).value();
    EXPECT_NEAR(c21.a_hat, c23.a_hat, 1e-14) << n;
    EXPECT_NEAR(c21.bx_hat, c23.bx_hat, 1e-14) << n;
  }
  // Even n: (2020:21) moves the split point (model-notes §1: 0.313 instead of 0.2).
  LoopParams q{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 2, .dalpha3_rad = 0.3};
  const auto c21 = eq21(q);
  const double d = -q.dalpha3_rad;
  const double split21 =
      c21.a_hat * std::pow(std::cos(d), 3) + c21.bx_hat * std::pow(std::sin(d), 2);
  EXPECT_NEAR(split21, 0.313, 5e-4);
  EXPECT_NEAR(make(q).at(-q.dalpha3_rad).x, 0.2, 1e-14);
}

// Equal shifts Δα1 = Δα2 = Δα3 give the 1995 loop with α shifted (2020 §II.A.2.d).
TEST(Loop, EqualShiftsDegenerateTo1995Loop) {
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 5, .n = 3};
  const Loop plain = make(p);
  p.dalpha1_rad = p.dalpha2_rad = p.dalpha3_rad = 0.4;
  const Loop shifted = make(p);
  EXPECT_NEAR(shifted.corrected().a_hat, 0.2, 1e-14);
  EXPECT_NEAR(shifted.corrected().bx_hat, 0.6, 1e-14);
  for (double al = 0.0; al < 6.3; al += 0.1) {
    EXPECT_NEAR(shifted.at(al - 0.4).x, plain.at(al).x, 1e-14);
    EXPECT_NEAR(shifted.at(al - 0.4).y, plain.at(al).y, 1e-14);
  }
}

// Leaf loops with m = 1 do not depend on Δα1, Δα2 (2020 text after eq. 23).
TEST(Loop, LeafWithMEqualOneIgnoresDalpha1And2) {
  const LoopParams base{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 1, .n = 1};
  const Loop ref = make(base);
  LoopParams p = base;
  p.dalpha1_rad = 0.3;
  p.dalpha2_rad = -0.2;
  const Loop l = make(p);
  for (double al = 0.0; al < 6.3; al += 0.1)
    EXPECT_NEAR(l.at(al).x, ref.at(al).x, 1e-14);
}

// For odd n the loop is odd: (x, y)(α + π) = −(x, y)(α) (1995:15–16). Crescent loops are not.
TEST(Loop, OddSymmetryForOddN) {
  RandomLoops gen;
  for (int i = 0; i < 300; ++i) {
    LoopParams p = gen.next();
    if (p.n % 2 == 0) continue;
    p.skew_theta_rad = 0.2;
    const Loop l = make(p);
    for (double al = 0.0; al < 6.3; al += 0.5) {
      EXPECT_NEAR(l.at(al + kPi).x, -l.at(al).x, 1e-12);
      EXPECT_NEAR(l.at(al + kPi).y, -l.at(al).y, 1e-12);
    }
  }
  const Loop crescent = make({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 2});
  EXPECT_GT(std::abs(crescent.at(0.7 + kPi).x + crescent.at(0.7).x), 0.1);
}

// Jet derivatives against central finite differences, for every derived form.
TEST(Loop, JetDerivativesMatchFiniteDifferences) {
  RandomLoops gen;
  const double h = 1e-4;
  for (int i = 0; i < 400; ++i) {
    LoopParams p = gen.next();
    switch (i % 5) {
      case 1:
        p.rotation_theta_rad = 0.3;
        break;
      case 2:
        p.skew_theta_rad = -0.25;
        p.skew_kappa_rad = 0.2;
        break;
      case 3:
        p.y_power = 2;
        break;
      case 4:
        p.x0 = 0.1;
        p.y0 = -0.2;
        break;
      default:
        break;
    }
    const Loop l = make(p);
    for (double al = 0.05; al < 6.2; al += 0.77) {
      const auto j = l.jet_at(al);
      const auto pp = l.at(al + h), pm = l.at(al - h), p0 = l.at(al);
      EXPECT_NEAR(j.x.v, p0.x, 1e-14);
      EXPECT_NEAR(j.x.d, (pp.x - pm.x) / (2 * h), 1e-6 * (1 + std::abs(j.x.d)));
      EXPECT_NEAR(j.y.d, (pp.y - pm.y) / (2 * h), 1e-6 * (1 + std::abs(j.y.d)));
      EXPECT_NEAR(j.x.dd, (pp.x - 2 * p0.x + pm.x) / (h * h), 1e-4 * (1 + std::abs(j.x.dd)));
      EXPECT_NEAR(j.y.dd, (pp.y - 2 * p0.y + pm.y) / (h * h), 1e-4 * (1 + std::abs(j.y.dd)));
    }
  }
}

// The tilt kernels keep the split and saturation points (2020:14, 29, 30).
TEST(Loop, TiltsKeepSplitAndSaturationPoints) {
  for (int form = 0; form < 3; ++form) {
    LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
    if (form == 0) p.rotation_theta_rad = 0.26;
    if (form == 1) p.skew_theta_rad = 0.26;
    if (form == 2) {
      p.skew_theta_rad = 0.26;
      p.skew_kappa_rad = 0.3;
    }
    const Loop l = make(p);
    EXPECT_NEAR(l.at(0.0).x, 0.2, 1e-14);
    EXPECT_NEAR(l.at(0.0).y, 0.0, 1e-14);
    EXPECT_NEAR(l.at(kPi / 2).x, 0.6, 1e-14);
    EXPECT_NEAR(l.at(kPi / 2).y, 0.8, 1e-14);
    EXPECT_GT(std::abs(l.at(0.8).x - make({.a = 0.2, .bx = 0.6, .by = 0.8}).at(0.8).x), 1e-3);
  }
}

// Skew (2020:29) tilts the tangent at the split point: dx/dy there gains tan θ (β = π/2 − θ).
TEST(Loop, SkewTiltsTangentAtSplitPoint) {
  const LoopParams p0{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  LoopParams p = p0;
  p.skew_theta_rad = 0.3;
  const auto j0 = make(p0).jet_at(0.0), j = make(p).jet_at(0.0);
  EXPECT_NEAR(j.x.d / j.y.d - j0.x.d / j0.y.d, std::tan(0.3), 1e-12);
}

// Tilt by phase shift (2020:17): the tangent at the split point leans by θ.
TEST(Loop, PhaseShiftTiltAtSplitPoint) {
  const double theta = 0.2;
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3};
  p.dalpha1_rad = dalpha1_for_tilt(p.a, p.by, p.m, theta);
  const auto j = make(p).jet_at(0.0);
  // At the split point ẋ = m·â·cos^{m−1}(Δα1)·(−sin Δα1)·…; the tangent angle from vertical:
  EXPECT_NEAR(std::atan(j.x.d / j.y.d), theta, 0.02);
}

TEST(Loop, BatAndAstro) {
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 3, .y_power = 2};
  const Loop bat = make(p);
  for (double al = 0.0; al < 6.3; al += 0.2) {
    EXPECT_GE(bat.at(al).y, 0.0);
    EXPECT_NEAR(bat.at(al).y, 0.8 * std::pow(std::sin(al), 2), 1e-15);
  }
  p.y_power = 1;
  p.y_abs = true;
  EXPECT_NEAR(make(p).at(-1.0).y, 0.8 * std::sin(1.0), 1e-15);
  p.y_abs = false;
  p.y_power = 3;
  EXPECT_NEAR(make(p).at(-1.0).y, -0.8 * std::pow(std::sin(1.0), 3), 1e-15);
}

TEST(Loop, ShiftMovesEveryPoint) {
  const LoopParams p0{.a = 0.2, .bx = 0.6, .by = 0.8};
  LoopParams p = p0;
  p.x0 = 5.0;
  p.y0 = -2.0;
  for (double al = 0.0; al < 6.3; al += 0.3) {
    EXPECT_NEAR(make(p).at(al).x, make(p0).at(al).x + 5.0, 1e-14);
    EXPECT_NEAR(make(p).at(al).y, make(p0).at(al).y - 2.0, 1e-14);
  }
}

// (2020:27) with one Leaf plus one Classical term, and b1x = by·tanθ (2020:28), tilts the loop.
TEST(CompositeLoop, WeightedSumOfPowers) {
  const LoopParams leaf{.a = 0.0, .bx = 0.2, .by = 0.3, .m = 3, .n = 1};
  const LoopParams cls{.a = 0.2, .bx = 0.6, .by = 0.5, .m = 3, .n = 3};
  auto c = CompositeLoop::make({{.loop = leaf}, {.loop = cls, .x_weight = 2.0, .x_power = 3}});
  ASSERT_TRUE(c.ok());
  for (double al = 0.0; al < 6.3; al += 0.4) {
    const auto p1 = make(leaf).at(al), p2 = make(cls).at(al);
    EXPECT_NEAR(c->at(al).x, p1.x + 2.0 * std::pow(p2.x, 3), 1e-14);
    EXPECT_NEAR(c->at(al).y, p1.y + p2.y, 1e-14);
  }
  EXPECT_NEAR(c->y_scale(), 0.8, 1e-6);
  auto bad = CompositeLoop::make({{.loop = leaf}, {.loop = {.m = 4}}});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "terms[1].m");
  EXPECT_FALSE(CompositeLoop::make({}).ok());
}

}  // namespace
}  // namespace spmscan
