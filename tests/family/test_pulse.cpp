// test_pulse.cpp: the pulses trp/tri/rect — corners, limits, identities (2020:39, 57), blocks.
#include "family/pulse.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace spmscan {
namespace {

constexpr double T = kPulsePeriod;
constexpr double kD = T / 4.0;  // D = 3d

// Exact where the argument is: α/T (for trp_c, (α + T/4)/T) equal to j/8 in floating point.
TEST(Pulse, ExactAtTheCornersOfTPerEight) {
  // trp_s (D = 3d), tri_s, rect_s at α = j·T/8, j mod 8 = 0 … 7.
  const double trp[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const double tri[8] = {0, 0.5, 1, 0.5, 0, -0.5, -1, -0.5};
  const double rect[8] = {0, 1, 1, 1, 0, -1, -1, -1};  // 0 at the jumps
  int tested_s = 0, tested_c = 0;
  for (int j = -64; j <= 64; ++j) {
    const int r = ((j % 8) + 8) % 8, rc = (r + 2) % 8;
    // The double nearest j·T/8 whose quotient by T is j/8 exactly.
    double alpha = T * (j / 8.0);
    for (int step = 0; step < 4 && alpha / T != j / 8.0; ++step)
      alpha = std::nextafter(alpha, alpha / T < j / 8.0 ? INFINITY : -INFINITY);
    if (alpha / T == j / 8.0) {
      ++tested_s;
      EXPECT_EQ(trp_s(alpha, kD), trp[r]) << j;
      EXPECT_EQ(tri_s(alpha), tri[r]) << j;
      EXPECT_EQ(rect_s(alpha), rect[r]) << j;
    }
    if ((alpha + T / 4) / T == j / 8.0 + 0.25) {
      ++tested_c;
      EXPECT_EQ(trp_c(alpha, kD), trp[rc]) << j;
      EXPECT_EQ(tri_c(alpha), tri[rc]) << j;
      EXPECT_EQ(rect_c(alpha), rect[rc]) << j;
    }
  }
  EXPECT_GT(tested_s, 100);  // some j/8 is no double α divided by T
  EXPECT_GT(tested_c, 64);
  // The corners of the loops (2020:31) at ±T/8, ±3T/8 as the families compute them.
  EXPECT_EQ(trp_s(T / 8, kD), 1.0);
  EXPECT_EQ(trp_c(T / 8, kD), 1.0);
  EXPECT_EQ(trp_c(-T / 8, kD), 1.0);
  EXPECT_EQ(trp_s(-T / 8, kD), -1.0);
}

TEST(Pulse, UpperBaseToZeroIsTheTriangle) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = u(rng);
    EXPECT_EQ(trp_s(a, 0.0), tri_s(a));
    EXPECT_NEAR(trp_s(a, 1e-9), tri_s(a), 1e-9);
  }
}

TEST(Pulse, UpperBaseToHalfPeriodIsTheRectangle) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = u(rng);
    EXPECT_EQ(trp_s(a, T / 2.0), rect_s(a));
    if (std::abs(tri_s(a)) > 1e-6) {
      EXPECT_EQ(trp_s(a, T / 2.0 - 1e-9), rect_s(a)) << a;
    }
  }
}

TEST(Pulse, TrapezoidIsTheSumOfTwoTriangles2020_39) {
  std::mt19937 rng(39);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = u(rng);
    EXPECT_NEAR(trp_s(a, kD), tri_s(a + T / 8) + tri_s(a - T / 8), 1e-14);
    EXPECT_NEAR(trp_c(a, kD), tri_c(a + T / 8) + tri_c(a - T / 8), 1e-14);
  }
}

TEST(Pulse, TriangleIsTheMeanOfTwoTrapezoids2020_57) {
  std::mt19937 rng(57);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = u(rng);
    EXPECT_NEAR(tri_s(a), 0.5 * trp_s(a + T / 8, kD) + 0.5 * trp_s(a - T / 8, kD), 1e-14);
    EXPECT_NEAR(tri_c(a), 0.5 * trp_c(a + T / 8, kD) + 0.5 * trp_c(a - T / 8, kD), 1e-14);
  }
}

TEST(Pulse, JetSlopesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (double d : {0.0, 0.3, kD, 2.5}) {
    const double w = (T - 2 * d) / 4;
    for (int i = 0; i < 500; ++i) {
      const double a = u(rng);
      // Away from the corners ±w, ±(w + d) (mod T/2).
      const double r = std::fmod(std::fmod(a, T / 2) + T / 2, T / 2);
      if (std::min({std::abs(r - w), std::abs(r - w - d), r, T / 2 - r, std::abs(r - T / 2 + w)}) <
          1e-4)
        continue;
      const double h = 1e-6;
      const Jet s = trp_s(Jet::variable(a), d), c = trp_c(Jet::variable(a), d);
      EXPECT_NEAR(s.d, (trp_s(a + h, d) - trp_s(a - h, d)) / (2 * h), 1e-6) << a << " " << d;
      EXPECT_NEAR(c.d, (trp_c(a + h, d) - trp_c(a - h, d)) / (2 * h), 1e-6) << a << " " << d;
      EXPECT_EQ(s.dd, 0.0);
    }
  }
}

TEST(Pulse, SlopeAtACornerIsTheRightHandOne) {
  const double h = 1e-7;
  for (int j = -8; j <= 8; ++j) {
    const double a = T * (j / 8.0);
    for (double d : {0.0, kD}) {
      const double right = (trp_s(a + h, d) - trp_s(a, d)) / h;
      EXPECT_NEAR(trp_s(Jet::variable(a), d).d, right, 1e-6) << j << " d = " << d;
    }
  }
}

// A block function against its scalar: every size 0 … 40 (full lanes and tails), in place too.
void expect_block_equals_scalar(
    const std::function<void(std::span<const double>, std::span<double>)>& block,
    const std::function<double(double)>& scalar) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  std::vector<double> alpha;
  for (int j = -40; j <= 40; ++j)
    alpha.push_back(T * (j / 8.0));
  for (int i = 0; i < 400; ++i)
    alpha.push_back(i % 2 ? u(rng) : u(rng) * 1e-3);
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> in(alpha.begin(), alpha.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<double> out(n);
    block(in, out);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(out[i]), std::bit_cast<std::uint64_t>(scalar(in[i])))
          << "n = " << n << ", α = " << in[i];
  }
  std::vector<double> all = alpha, in_place = alpha;
  block(in_place, in_place);
  for (std::size_t i = 0; i < all.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(in_place[i]),
              std::bit_cast<std::uint64_t>(scalar(all[i])))
        << "in place, α = " << all[i];
}

TEST(PulseBlock, EqualsTheScalarBitForBit) {
  using S = std::span<const double>;
  using O = std::span<double>;
  for (double d : {0.0, 0.7, kD, 3.0, T / 2}) {
    expect_block_equals_scalar([d](S a, O o) { trp_s_block(a, o, d); },
                               [d](double a) { return trp_s(a, d); });
    expect_block_equals_scalar([d](S a, O o) { trp_c_block(a, o, d); },
                               [d](double a) { return trp_c(a, d); });
  }
  expect_block_equals_scalar([](S a, O o) { tri_s_block(a, o); },
                             [](double a) { return tri_s(a); });
  expect_block_equals_scalar([](S a, O o) { tri_c_block(a, o); },
                             [](double a) { return tri_c(a); });
  expect_block_equals_scalar([](S a, O o) { rect_s_block(a, o); },
                             [](double a) { return rect_s(a); });
  expect_block_equals_scalar([](S a, O o) { rect_c_block(a, o); },
                             [](double a) { return rect_c(a); });
}

TEST(PulseBlock, RoundingByConstantIsNearbyint) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1e9, 1e9);
  for (int i = 0; i < 5000; ++i) {
    const double v = i % 3 == 0 ? u(rng) : (i % 3 == 1 ? u(rng) * 1e-9 : std::round(u(rng)) + 0.5);
    EXPECT_EQ(round_by_constant(v), std::nearbyint(v)) << v;
  }
}

}  // namespace
}  // namespace spmscan
