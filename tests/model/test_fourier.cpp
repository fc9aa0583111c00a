// test_fourier.cpp: the spectrum of x(α) — algebraic (2020:6, 25) against DFT and direct
// evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <utility>

#include "loop_support.hpp"
#include "model/binomial.hpp"
#include "model/composite.hpp"
#include "model/fourier.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

using testing_model::make;

// Random valid parameter sets with odd and even n, phase shifts and a shift x0; fixed seed.
struct RandomLoops {
  std::mt19937 rng{20260317};
  LoopParams next() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LoopParams p;
    p.bx = 0.2 + 2.0 * u(rng);
    p.a = p.bx * 0.6 * u(rng);
    p.by = 0.2 + 2.0 * u(rng);
    p.m = 1 + 2 * static_cast<int>(u(rng) * 4);  // 1, 3, 5, 7
    p.n = 1 + static_cast<int>(u(rng) * 6);      // 1 … 6
    p.dalpha1_rad = 0.6 * (u(rng) - 0.5);
    p.dalpha2_rad = 0.6 * (u(rng) - 0.5);
    p.dalpha3_rad = 0.6 * (u(rng) - 0.5);
    p.x0 = u(rng) < 0.3 ? 2.0 * (u(rng) - 0.5) : 0.0;
    return p;
  }
};

// A_k, B_k with 0 beyond the order held.
double coef_a(const FourierSeries& s, int k) {
  return k <= s.order ? s.A[k] : 0.0;
}
double coef_b(const FourierSeries& s, int k) {
  return k <= s.order ? s.B[k] : 0.0;
}

// Scale of x for tolerances: the largest term magnitudes.
double x_scale(const Loop& l) {
  return 1.0 + std::abs(l.corrected().a_hat) + std::abs(l.corrected().bx_hat) +
         std::abs(l.params().x0);
}

// The 2020 text after (6) and (8): m = n = 3, A_k = (0, 3a/4, 0, a/4), B_k = (0, 3bx/4, 0, −bx/4),
// Am_k = (0, 3√(a²+bx²)/4, 0, √(a²+bx²)/4), tan φ_k = (0, bx/a, 0, −bx/a).
TEST(Fourier, ClassicalExampleOf2020Text) {
  const double a = 0.2, bx = 0.6;
  const FourierSeries s = fourier_closed({.a = a, .bx = bx, .by = 0.8, .m = 3, .n = 3});
  ASSERT_EQ(s.order, 3);
  const double A[] = {0.0, 3 * a / 4, 0.0, a / 4};
  const double B[] = {0.0, 3 * bx / 4, 0.0, -bx / 4};
  const double r = std::hypot(a, bx);
  const double Am[] = {0.0, 3 * r / 4, 0.0, r / 4};
  for (int k = 0; k <= 3; ++k) {
    EXPECT_NEAR(s.A[k], A[k], 1e-15) << k;
    EXPECT_NEAR(s.B[k], B[k], 1e-15) << k;
    EXPECT_NEAR(s.amplitude(k), Am[k], 1e-15) << k;
  }
  EXPECT_NEAR(std::tan(s.phase(1)), bx / a, 1e-13);
  EXPECT_NEAR(std::tan(s.phase(3)), -bx / a, 1e-13);
  EXPECT_EQ(s.amplitude(4), 0.0);  // beyond the order
}

// The Leaf loop of the 2020 text near Fig. 37 (m = 3, n = 1): φ1 = atan(4bx/3a),
// Am1 = √(9a²/16 + bx²), Am3 = a/4.
TEST(Fourier, LeafExampleOf2020Text) {
  const double a = 32.6, bx = 300.0;  // the 1995 Fig. 4 scanner
  const FourierSeries s = fourier_closed({.a = a, .bx = bx, .by = 955.0, .m = 3, .n = 1});
  EXPECT_NEAR(s.phase(1), std::atan(4 * bx / (3 * a)), 1e-14);
  EXPECT_NEAR(s.amplitude(1), std::sqrt(9 * a * a / 16 + bx * bx), 1e-12);
  EXPECT_NEAR(s.amplitude(3), a / 4, 1e-13);
  EXPECT_EQ(s.amplitude(2), 0.0);
}

// sin²ψ = 1/2 − cos 2ψ/2: a Crescent loop (n = 2) has A0 = bx (x holds A0/2) and A2 = −bx/2.
TEST(Fourier, CrescentHasConstantAndEvenHarmonics) {
  const double a = 0.2, bx = 0.6;
  const LoopParams p{.a = a, .bx = bx, .by = 0.8, .m = 3, .n = 2};
  const FourierSeries s = fourier_closed(p);
  EXPECT_NEAR(s.A[0], bx, 1e-15);
  EXPECT_NEAR(s.A[2], -bx / 2, 1e-15);
  EXPECT_NEAR(s.B[2], 0.0, 1e-15);
  EXPECT_NEAR(s.A[1], 3 * a / 4, 1e-15);  // the splitting curve is unchanged
  EXPECT_NEAR(s.A[3], a / 4, 1e-15);
  EXPECT_NEAR(s.B[1], 0.0, 1e-15);
  const FourierSeries d = fourier_numeric(make(p), 6, 64);
  EXPECT_NEAR(d.A[0], bx, 1e-14);
  EXPECT_NEAR(d.A[2], -bx / 2, 1e-14);
  EXPECT_NEAR(d.A[4], 0.0, 1e-14);
}

// x(α) synthesized from the closed spectrum (2020:5, 25) equals the loop (2020:13) itself.
TEST(Fourier, SynthesisEqualsDirectEvaluation) {
  RandomLoops gen;
  int odd = 0, even = 0;
  for (int i = 0; i < 400; ++i) {
    const LoopParams p = gen.next();
    (p.n % 2 ? odd : even)++;
    const Loop l = make(p);
    const FourierSeries s = fourier_closed(p);
    ASSERT_EQ(s.order, std::max(p.m, p.n));
    for (double al = -7.0; al < 7.0; al += 0.31) {
      ASSERT_NEAR(fourier_synthesize(s, al), l.at(al).x, 1e-13 * x_scale(l))
          << "i=" << i << " m=" << p.m << " n=" << p.n << " α=" << al;
    }
  }
  EXPECT_GT(odd, 100);
  EXPECT_GT(even, 100);
}

// The largest powers accepted still synthesize exactly: C(99, 49)/2^98 is well inside double.
TEST(Fourier, HighPowersSynthesize) {
  for (const auto& [m, n] : {std::pair{99, 98}, std::pair{97, 99}, std::pair{1, 99}}) {
    const LoopParams p{.a = 0.3, .bx = 0.6, .by = 0.8, .m = m, .n = n, .dalpha2_rad = 0.1};
    const Loop l = make(p);
    const FourierSeries s = fourier_closed(p);
    for (double al = 0.0; al < 6.3; al += 0.05) {
      ASSERT_NEAR(fourier_synthesize(s, al), l.at(al).x, 1e-12) << m << " " << n << " " << al;
    }
  }
}

// The algebraic spectrum (2020:25) agrees with a plain DFT of the loop, and nothing lies beyond
// the order max(m, n).
TEST(Fourier, ClosedMatchesNumeric) {
  RandomLoops gen;
  for (int i = 0; i < 200; ++i) {
    const LoopParams p = gen.next();
    const Loop l = make(p);
    const FourierSeries c = fourier_closed(p);
    const FourierSeries d = fourier_numeric(l, c.order + 4, 256);
    ASSERT_EQ(d.order, c.order + 4);
    for (int k = 0; k <= d.order; ++k) {
      ASSERT_NEAR(d.A[k], coef_a(c, k), 1e-13 * x_scale(l)) << "i=" << i << " k=" << k;
      ASSERT_NEAR(d.B[k], coef_b(c, k), 1e-13 * x_scale(l)) << "i=" << i << " k=" << k;
    }
  }
}

// Odd n: odd harmonics only (2020:6); even n: a constant and even harmonics from sinⁿ.
TEST(Fourier, OddHarmonicsOnlyForOddN) {
  RandomLoops gen;
  for (int i = 0; i < 200; ++i) {
    LoopParams p = gen.next();
    p.x0 = 0.0;
    const FourierSeries c = fourier_closed(p);
    const FourierSeries d = fourier_numeric(make(p), c.order, 256);
    double even_energy = 0.0;
    for (int k = 0; k <= c.order; k += 2) {
      even_energy += c.A[k] * c.A[k] + c.B[k] * c.B[k];
      if (p.n % 2 != 0) {
        EXPECT_EQ(c.A[k], 0.0) << i << " k=" << k;
        EXPECT_EQ(c.B[k], 0.0) << i << " k=" << k;
        EXPECT_NEAR(d.amplitude(k), 0.0, 1e-13) << i << " k=" << k;
      }
    }
    if (p.n % 2 == 0) {
      EXPECT_GT(even_energy, 1e-4) << i;
      EXPECT_GT(std::abs(d.A[0]), 1e-3) << i;  // the constant term of sinⁿ
    }
  }
}

// (2020:9–12): x = Σ C_k e^{ikα} with C_{−k} = conj C_k; |C_k| is half the amplitude of (2020:8)
// (the Am_k of (2020:11–12) is |C_k|) and φ_k = −Arg C_k.
TEST(Fourier, ComplexCoefficients) {
  RandomLoops gen;
  for (int i = 0; i < 50; ++i) {
    const LoopParams p = gen.next();
    const FourierSeries s = fourier_closed(p);
    for (int k = 1; k <= s.order; ++k) {
      const auto ck = s.complex_coefficient(k);
      EXPECT_EQ(s.complex_coefficient(-k), std::conj(ck));
      EXPECT_NEAR(std::abs(ck), s.amplitude(k) / 2, 1e-15);
      if (s.amplitude(k) > 1e-12) {
        EXPECT_NEAR(std::remainder(-std::arg(ck) - s.phase(k), 2 * kPi), 0.0, 1e-12);
      }
    }
    EXPECT_EQ(s.complex_coefficient(s.order + 1), std::complex<double>(0.0, 0.0));
    for (double al = 0.0; al < 6.3; al += 0.7) {
      std::complex<double> x = 0.0;
      for (int k = -s.order; k <= s.order; ++k) {
        x += s.complex_coefficient(k) * std::polar(1.0, k * al);
      }
      EXPECT_NEAR(x.real(), fourier_synthesize(s, al), 1e-13 * (1 + std::abs(x.real())));
      EXPECT_NEAR(x.imag(), 0.0, 1e-13);
      // (2020:7) with the constant term: x = A0/2 + Σ Am_k cos(kα − φ_k).
      double x7 = s.A[0] / 2;
      for (int k = 1; k <= s.order; ++k)
        x7 += s.amplitude(k) * std::cos(k * al - s.phase(k));
      EXPECT_NEAR(x7, x.real(), 1e-13 * (1 + std::abs(x7)));
    }
  }
}

// (2020:24) summed literally agrees with the loop; with the upper limits of the printed (2020:3),
// m − 1 and n − 1 instead of (m − 1)/2 and (n − 1)/2, it does not (the misprint, model-notes §1).
TEST(Fourier, Equation24AndTheMisprintOf3) {
  const auto eq24 = [](const LoopParams& p, const CorrectedParams& c, double al, bool printed3) {
    const int km = printed3 ? p.m - 1 : (p.m - 1) / 2, kn = printed3 ? p.n - 1 : (p.n - 1) / 2;
    double x = 0.0;
    for (int k = 0; k <= km; ++k) {
      x += c.a_hat / std::ldexp(1.0, p.m - 1) * binomial(p.m, k) *
           std::cos((p.m - 2 * k) * (al + p.dalpha1_rad));
    }
    for (int k = 0; k <= kn; ++k) {
      const double sign = ((p.n - 1) / 2 + k) % 2 == 0 ? 1.0 : -1.0;
      x += c.bx_hat / std::ldexp(1.0, p.n - 1) * sign * binomial(p.n, k) *
           std::sin((p.n - 2 * k) * (al + p.dalpha2_rad));
    }
    return x;
  };
  const LoopParams p{.a = 0.2,
                     .bx = 0.6,
                     .by = 0.8,
                     .m = 5,
                     .n = 3,
                     .dalpha1_rad = 0.2,
                     .dalpha2_rad = -0.1,
                     .dalpha3_rad = 0.05};
  const Loop l = make(p);
  double worst_printed = 0.0;
  for (double al = 0.0; al < 6.3; al += 0.1) {
    EXPECT_NEAR(eq24(p, l.corrected(), al, false), l.at(al).x, 1e-14);
    worst_printed =
        std::max(worst_printed, std::abs(eq24(p, l.corrected(), al, true) - l.at(al).x));
  }
  EXPECT_GT(worst_printed, 0.1);
}

// Leaf loops with m = 1 do not depend on Δα1, Δα2 (2020 text after eq. 23): nor does their
// spectrum, which exercises the shifted coefficients (2020:25) with the corrected â, b̂x.
TEST(Fourier, LeafWithMEqualOneSpectrumIgnoresDalpha1And2) {
  const LoopParams base{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 1, .n = 1, .dalpha3_rad = 0.2};
  const FourierSeries ref = fourier_closed(base);
  LoopParams p = base;
  p.dalpha1_rad = 0.3;
  p.dalpha2_rad = -0.25;
  const FourierSeries s = fourier_closed(p);
  EXPECT_NEAR(s.A[1], ref.A[1], 1e-14);
  EXPECT_NEAR(s.B[1], ref.B[1], 1e-14);
  EXPECT_GT(std::abs(make(p).corrected().a_hat - make(base).corrected().a_hat), 0.01);
}

// Tilt, skew, rotation, Bat and sums of loops are not in the closed form; the DFT still
// reconstructs them (all are trigonometric polynomials of bounded order).
TEST(Fourier, NumericReconstructsDerivedLoops) {
  LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 5, .dalpha2_rad = 0.1};
  for (int form = 0; form < 3; ++form) {
    LoopParams q = p;
    if (form == 0) q.rotation_theta_rad = 0.3;
    if (form == 1) q.skew_theta_rad = -0.2;
    if (form == 2) {
      q.skew_theta_rad = 0.2;
      q.skew_kappa_rad = 0.3;
      q.y_power = 2;
    }
    const Loop l = make(q);
    const FourierSeries d = fourier_numeric(l, 5);
    for (double al = 0.0; al < 6.3; al += 0.1) {
      EXPECT_NEAR(fourier_synthesize(d, al), l.at(al).x, 1e-13) << form;
    }
    // The closed form leaves the tilt kernel out: it is the untilted loop's spectrum.
    EXPECT_GT(std::abs(fourier_closed(q).B[1] - d.B[1]), 1e-3) << form;
  }
  const LoopParams leaf{.a = 0.0, .bx = 0.2, .by = 0.3, .m = 3, .n = 1};
  const LoopParams cls{.a = 0.2, .bx = 0.6, .by = 0.5, .m = 3, .n = 3};
  auto c = CompositeLoop::make({{.loop = leaf}, {.loop = cls, .x_weight = 2.0, .x_power = 3}});
  ASSERT_TRUE(c.ok());
  const FourierSeries d = fourier_numeric(*c, 9);
  for (double al = 0.0; al < 6.3; al += 0.1) {
    EXPECT_NEAR(fourier_synthesize(d, al), c->at(al).x, 1e-13);
  }
}

// The order of a DFT is kept below samples/2 and kMaxHarmonic; an invalid p gives no spectrum.
TEST(Fourier, OrderLimits) {
  const Loop l = make({});
  EXPECT_EQ(fourier_numeric(l, 1000, 64).order, 31);
  EXPECT_EQ(fourier_numeric(l, 1000).order, kMaxHarmonic);
  EXPECT_EQ(fourier_numeric(l, -3).order, 0);
  EXPECT_NEAR(fourier_numeric(l, 0).A[0], 0.0, 1e-15);
  const FourierSeries bad = fourier_closed({.m = 2});
  EXPECT_EQ(bad.order, 0);
  EXPECT_EQ(bad.A[0], 0.0);
  EXPECT_EQ(fourier_closed({.m = 201}).order, 0);
}

// A shift x0 is the constant term: A0 = 2·x0 (x holds A0/2).
TEST(Fourier, ShiftIsTheConstantTerm) {
  const FourierSeries s = fourier_closed({.a = 0.2, .bx = 0.6, .by = 0.8, .x0 = 1.5});
  EXPECT_NEAR(s.A[0], 3.0, 1e-15);
  EXPECT_NEAR(fourier_synthesize(s, 0.0), 1.5 + 0.2, 1e-15);
}

}  // namespace
}  // namespace spmscan
