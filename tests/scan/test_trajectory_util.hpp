// test_trajectory_util.hpp: rendering helpers shared by the trajectory tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "scan/trajectory.hpp"

namespace spmscan::testing {

/// Samples of a trajectory with their tags, and the state after each run.
struct Rendered {
  std::vector<double> u, v;
  std::vector<RasterTag> tag;
};

/// n samples from state s on, in one block.
inline Rendered render(const Trajectory& t, TrajectoryState& s, std::size_t n) {
  Rendered out{std::vector<double>(n), std::vector<double>(n), std::vector<RasterTag>(n)};
  EXPECT_EQ(t.fill(s, out.u, out.v, out.tag), n);
  return out;
}

/// n samples from the frame start, in blocks of random sizes 0 … max_block (fixed seed).
inline Rendered render_split(const Trajectory& t, std::size_t n, unsigned seed,
                             std::size_t max_block) {
  Rendered out{std::vector<double>(n), std::vector<double>(n), std::vector<RasterTag>(n)};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> block(0, max_block);
  TrajectoryState s;
  for (std::size_t i = 0; i < n;) {
    const std::size_t b = std::min(block(rng), n - i);
    EXPECT_EQ(t.fill(s, std::span(out.u).subspan(i, b), std::span(out.v).subspan(i, b),
                     std::span(out.tag).subspan(i, b)),
              b);
    i += b;
  }
  return out;
}

inline bool has(const RasterTag& t, std::uint16_t flag) {
  return (t.flags & flag) != 0;
}

/// Largest max(|Δu|, |Δv|) between consecutive samples.
inline double largest_step(const Rendered& r) {
  double m = 0.0;
  for (std::size_t i = 1; i < r.u.size(); ++i)
    m = std::max({m, std::abs(r.u[i] - r.u[i - 1]), std::abs(r.v[i] - r.v[i - 1])});
  return m;
}

/// Bit-for-bit equality of two renderings (positions by bytes, tags by fields).
inline void expect_identical(const Rendered& a, const Rendered& b) {
  ASSERT_EQ(a.u.size(), b.u.size());
  for (std::size_t i = 0; i < a.u.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a.u[i], &b.u[i], sizeof(double)), 0) << "u at " << i;
    ASSERT_EQ(std::memcmp(&a.v[i], &b.v[i], sizeof(double)), 0) << "v at " << i;
    ASSERT_EQ(a.tag[i].line, b.tag[i].line) << i;
    ASSERT_EQ(a.tag[i].pixel, b.tag[i].pixel) << i;
    ASSERT_EQ(a.tag[i].flags, b.tag[i].flags) << i;
  }
}

}  // namespace spmscan::testing
