// test_point_move.cpp: point moves — the fixed final approach, speed, arrival, splits, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "scan/point_move.hpp"

namespace spmscan {
namespace {

struct Path {
  std::vector<double> x, y;
};

Path render(const PointMove& m, std::size_t n) {
  Path p{std::vector<double>(n), std::vector<double>(n)};
  std::uint64_t i = 0;
  EXPECT_EQ(m.fill(&i, p.x, p.y), n);
  EXPECT_EQ(i, n);
  return p;
}

PointMoveConfig random_move(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-500.0, 500.0), angle(-3.0, 3.0);
  PointMoveConfig c;
  c.from = {pos(rng), pos(rng)};
  c.to = {pos(rng), pos(rng)};
  c.approach_rad = angle(rng);
  c.approach_nm = 40.0;
  c.speed_nm_s = 2000.0;
  c.sample_rate_hz = 1e4;  // 0.2 nm a sample
  c.settle_s = 0.01;
  return c;
}

TEST(PointMove, TheLastApproachRunsAlongTheApproachDirection) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    const PointMoveConfig c = random_move(rng);
    const PointMove m = PointMove::make(c).value();
    const std::size_t n = m.path_samples();
    const Path p = render(m, n + 1);
    const double dx = std::cos(c.approach_rad), dy = std::sin(c.approach_rad);
    // The samples within approach_nm of arrival: on the line through `to` along d, before it,
    // each one further along d than the last.
    const double step = c.speed_nm_s / c.sample_rate_hz;
    const auto approach = static_cast<std::size_t>(std::floor(c.approach_nm / step));
    ASSERT_GT(approach, 10u);
    double last_along = -INFINITY;
    for (std::size_t i = n - approach; i <= n; ++i) {
      const double rx = p.x[i] - c.to.x, ry = p.y[i] - c.to.y;
      EXPECT_NEAR(rx * dy - ry * dx, 0.0, 1e-9) << trial << " sample " << i;  // on the line
      const double along = rx * dx + ry * dy;
      EXPECT_LE(along, 1e-12) << trial << " sample " << i;  // not past the target
      EXPECT_GT(along, last_along) << trial << " sample " << i;
      last_along = along;
    }
    // …and that stretch is approach_nm long: the first of it lies a whole approach back.
    EXPECT_NEAR(-last_along, 0.0, 1e-9);
    const double first = -((p.x[n - approach] - c.to.x) * dx + (p.y[n - approach] - c.to.y) * dy);
    EXPECT_NEAR(first, c.approach_nm, step) << trial;
  }
}

TEST(PointMove, StepsStayWithinTheSpeedAndArriveAtPathSamples) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 50; ++trial) {
    const PointMoveConfig c = random_move(rng);
    const PointMove m = PointMove::make(c).value();
    const Path p = render(m, m.total_samples() + 10);
    EXPECT_EQ(p.x[0], c.from.x);
    EXPECT_EQ(p.y[0], c.from.y);
    const double step = c.speed_nm_s / c.sample_rate_hz;
    double worst = 0.0;
    for (std::size_t i = 1; i < p.x.size(); ++i)
      worst = std::max(worst, std::hypot(p.x[i] - p.x[i - 1], p.y[i] - p.y[i - 1]));
    EXPECT_LE(worst, step * (1.0 + 1e-9)) << trial;
    EXPECT_GT(worst, 0.9 * step) << trial;
    const std::size_t n = m.path_samples();
    ASSERT_GT(n, 0u);
    EXPECT_FALSE(p.x[n - 1] == c.to.x && p.y[n - 1] == c.to.y) << trial;  // not yet there
    for (std::size_t i = n; i < p.x.size(); ++i) {                        // there, held exactly
      ASSERT_EQ(p.x[i], c.to.x) << trial << " " << i;
      ASSERT_EQ(p.y[i], c.to.y) << trial << " " << i;
    }
    EXPECT_EQ(m.total_samples(), n + 100);  // settle_s = 0.01 at 1e4 Hz
    // The path is as long as the polyline from → approach start → to, at the set speed.
    const double ax = c.to.x - c.approach_nm * std::cos(c.approach_rad);
    const double ay = c.to.y - c.approach_nm * std::sin(c.approach_rad);
    const double length = std::hypot(ax - c.from.x, ay - c.from.y) + c.approach_nm;
    EXPECT_EQ(n, static_cast<std::size_t>(std::ceil(length / step)));
    // Every sample inside the box.
    const AxisBox b = m.box();
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      EXPECT_GE(p.x[i], b.x_min - 1e-9);
      EXPECT_LE(p.x[i], b.x_max + 1e-9);
      EXPECT_GE(p.y[i], b.y_min - 1e-9);
      EXPECT_LE(p.y[i], b.y_max + 1e-9);
    }
  }
}

TEST(PointMove, AStartBehindTheApproachGoesStraight) {
  PointMoveConfig c;
  c.to = {100.0, 50.0};
  c.approach_rad = std::numbers::pi / 2;  // arrive travelling towards +y
  c.approach_nm = 20.0;
  c.from = {100.0, -150.0};  // on the approach line, 200 nm behind the target
  c.speed_nm_s = 1000.0;
  c.sample_rate_hz = 1e4;
  const PointMove m = PointMove::make(c).value();
  EXPECT_EQ(m.path_samples(), 2000u);  // 200 nm at 0.1 nm a sample: no detour
  const Path p = render(m, m.path_samples() + 1);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    EXPECT_NEAR(p.x[i], 100.0, 1e-9) << i;
    if (i > 0) {
      EXPECT_GT(p.y[i], p.y[i - 1]) << i;
    }
  }

  // A start between the approach start and the target backs off first: the path is longer.
  c.from = {100.0, 40.0};
  const PointMove back = PointMove::make(c).value();
  EXPECT_EQ(back.path_samples(), 300u);  // 10 nm back to y = 30, then 20 nm forward
  const Path q = render(back, 301);
  EXPECT_NEAR(*std::min_element(q.y.begin(), q.y.end()), 30.0, 1e-9);
}

TEST(PointMove, AnyBlockSplitGivesTheSameSamples) {
  std::mt19937 rng(23);
  const PointMove m = PointMove::make(random_move(rng)).value();
  const std::size_t n = m.total_samples() + 50;
  const Path whole = render(m, n);
  std::uniform_int_distribution<std::size_t> block(0, 333);
  Path split{std::vector<double>(n), std::vector<double>(n)};
  std::uint64_t index = 0;
  for (std::size_t i = 0; i < n;) {
    const std::size_t b = std::min(block(rng), n - i);
    EXPECT_EQ(m.fill(&index, std::span(split.x).subspan(i, b), std::span(split.y).subspan(i, b)),
              b);
    i += b;
  }
  EXPECT_EQ(std::memcmp(whole.x.data(), split.x.data(), n * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(whole.y.data(), split.y.data(), n * sizeof(double)), 0);
}

TEST(PointMove, ZeroLengthMoveHasArrived) {
  PointMoveConfig c;
  c.from = c.to = {3.0, 4.0};
  c.approach_nm = 0.0;
  c.settle_s = 0.001;
  const PointMove m = PointMove::make(c).value();
  EXPECT_EQ(m.path_samples(), 0u);
  EXPECT_EQ(m.total_samples(), 100u);
  const Path p = render(m, 3);
  EXPECT_EQ(p.x[0], 3.0);
  EXPECT_EQ(p.y[2], 4.0);
}

TEST(PointMove, ValidationNamesTheField) {
  auto expect_field = [](PointMoveConfig c, const char* field) {
    const Result<PointMove> r = PointMove::make(c);
    ASSERT_FALSE(r) << field;
    EXPECT_EQ(r.error().field, field);
    EXPECT_FALSE(r.error().value.empty());
    EXPECT_FALSE(r.error().allowed.empty());
  };
  PointMoveConfig c;
  c.speed_nm_s = 0.0;
  expect_field(c, "speed_nm_s");
  c = {};
  c.speed_nm_s = NAN;
  expect_field(c, "speed_nm_s");
  c = {};
  c.approach_nm = -1.0;
  expect_field(c, "approach_nm");
  c = {};
  c.settle_s = -0.5;
  expect_field(c, "settle_s");
  c = {};
  c.sample_rate_hz = 0.0;
  expect_field(c, "sample_rate_hz");
  c = {};
  c.approach_rad = 10.0;
  expect_field(c, "approach_rad");
  c = {};
  c.to.y = 2e9;
  expect_field(c, "to.y");
  c = {};
  c.from.x = INFINITY;
  expect_field(c, "from.x");
  c = {};
  c.from = {-1e9, -1e9};
  c.to = {1e9, 1e9};
  c.speed_nm_s = 1e-6;
  c.sample_rate_hz = 1e9;
  expect_field(c, "speed_nm_s");  // more samples than the indices can count exactly
  const Result<PointMove> r = PointMove::make(c);
  EXPECT_NE(r.error().message().find("speed_nm_s = 1e-06"), std::string::npos)
      << r.error().message();
}

}  // namespace
}  // namespace spmscan
