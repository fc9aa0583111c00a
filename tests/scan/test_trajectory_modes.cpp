// test_trajectory_modes.cpp: each scan mode's geometry, timing and tags against its equations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "scan/raster.hpp"
#include "scan/trajectory.hpp"
#include "test_trajectory_util.hpp"

namespace spmscan {
namespace {

using testing::has;
using testing::largest_step;
using testing::render;
using testing::Rendered;

constexpr double kPi = std::numbers::pi;

TrajectoryConfig base(ScanMode m) {
  TrajectoryConfig c;
  c.mode = m;
  c.frame.pixels_per_line = 32;
  c.frame.lines = 4;
  c.frame.line_rate_hz = 10.0;
  c.frame.sample_rate_hz = 10e3;
  c.frame.overscan = 0.0;
  c.frame.return_lines = 2;
  return c;
}

double row(int j, int lines) {
  return (2.0 * j + 1.0) / lines - 1.0;
}

TEST(RasterIdleMode, ForwardLinesAreImagedAndTheRetraceIsFaster) {
  TrajectoryConfig c = base(ScanMode::kRasterIdle);
  c.frame.overscan = 0.05;
  c.idle_speed_ratio = 4.0;
  const Trajectory t = Trajectory::make(c).value();
  // 10 cycles a second of forward + retrace, split 4 : 1: 800 + 200 samples.
  EXPECT_EQ(t.frame_samples(), 4u * 1000u);
  TrajectoryState s;
  const Rendered r = render(t, s, t.frame_samples() + 1);
  const double ue = 1.1;
  for (std::size_t i = 0; i < t.frame_samples(); ++i) {
    const std::size_t line = i / 1000, k = i % 1000;
    const RasterTag& g = r.tag[i];
    EXPECT_EQ(g.line, line) << i;
    EXPECT_EQ(has(g, RasterFlag::kLineStart), k == 0 || k == 800) << i;
    if (k < 800) {  // forward, u rising at 2u_e/800 a sample, on the row
      EXPECT_TRUE(has(g, RasterFlag::kForward)) << i;
      EXPECT_NEAR(r.u[i], -ue + 2 * ue * k / 800.0, 1e-12) << i;
      EXPECT_EQ(r.v[i], row(static_cast<int>(line), 4)) << i;
      EXPECT_EQ(has(g, RasterFlag::kImage), std::abs(r.u[i]) <= 1.0 && r.u[i] < 1.0) << i;
    } else {  // the retrace: back four times as fast, v stepping to the next row
      EXPECT_FALSE(has(g, RasterFlag::kForward) || has(g, RasterFlag::kImage)) << i;
      EXPECT_NEAR(r.u[i], ue - 2 * ue * (k - 800) / 200.0, 1e-12) << i;
      const int next = line == 3 ? 0 : static_cast<int>(line) + 1;
      const double v0 = row(static_cast<int>(line), 4), v1 = row(next, 4);
      EXPECT_NEAR(r.v[i], v0 + (v1 - v0) * (k - 800) / 200.0, 1e-12) << i;
      EXPECT_EQ(has(g, RasterFlag::kReturn), line == 3) << i;
    }
  }
  // The fastest step is the retrace's, idle_speed_ratio × the forward one.
  EXPECT_NEAR(largest_step(r), 2 * ue / 200.0, 1e-12);
}

TEST(RasterIdleMode, TipSpeedSetsTheForwardSpeed) {
  TrajectoryConfig c = base(ScanMode::kRasterIdle);
  c.frame.line_rate_hz = 0.0;
  c.frame.tip_speed_nm_s = 2000.0;
  c.frame.line_length_nm = 400.0;  // 10 frame units per second: a line in 0.2 s
  c.idle_speed_ratio = 5.0;
  const Trajectory t = Trajectory::make(c).value();
  EXPECT_EQ(t.frame_samples(), 4u * (2000u + 400u));
  TrajectoryState s;
  const Rendered r = render(t, s, 10);
  EXPECT_NEAR(r.u[1] - r.u[0], 10.0 / 10e3, 1e-15);
}

TEST(CircleMode, ConcentricCirclesFromTheEdgeInward) {
  const TrajectoryConfig c = base(ScanMode::kCircle);
  const Trajectory t = Trajectory::make(c).value();
  const std::size_t turn = 1000;  // 10 revolutions a second at 10 kHz
  TrajectoryState s;
  const Rendered r = render(t, s, t.frame_samples() + 1);
  EXPECT_EQ(t.frame_samples() % turn, 0u);  // whole turns: the phase joins across frames
  std::vector<std::size_t> image(4, 0);
  for (std::size_t i = 0; i < t.frame_samples(); ++i) {
    const RasterTag& g = r.tag[i];
    const double radius = std::hypot(r.u[i], r.v[i]);
    // Constant angular speed over the whole frame: θ = 2π·i/n_turn.
    const double theta = 2 * kPi * static_cast<double>(i % turn) / turn;
    EXPECT_NEAR(std::atan2(r.v[i], r.u[i]), std::remainder(theta, 2 * kPi), 1e-9) << i;
    if (has(g, RasterFlag::kImage)) {
      ++image[g.line];
      EXPECT_NEAR(radius, (4.0 - g.line) / 4.0, 1e-12) << i;
      EXPECT_EQ(g.pixel, (i % turn) * 32 / turn) << i;  // angular bin
    } else if (has(g, RasterFlag::kReturn)) {
      EXPECT_EQ(g.line, 4u);
      EXPECT_GE(radius, 0.25 - 1e-12);
      EXPECT_LE(radius, 1.0 + 1e-12);
    } else {  // a ramp between neighbouring circles
      EXPECT_LE(radius, (4.0 - g.line) / 4.0 + 1e-12) << i;
      EXPECT_GE(radius, (3.0 - g.line) / 4.0 - 1e-12) << i;
    }
  }
  EXPECT_EQ(image, (std::vector<std::size_t>(4, turn)));  // one revolution per image line
  EXPECT_EQ(r.u[t.frame_samples()], 1.0);                 // the next frame: θ = 0, r = 1
}

TEST(CircleMode, OneLineIsOneCircleOverAndOver) {
  TrajectoryConfig c = base(ScanMode::kCircle);
  c.frame.lines = 1;
  c.frame.line_rate_hz = 0.0;
  c.frame.tip_speed_nm_s = kPi * 1000.0;  // the circle of 1000 nm diameter in 1 s
  c.frame.line_length_nm = 1000.0;
  const Trajectory t = Trajectory::make(c).value();
  EXPECT_EQ(t.frame_samples(), 10000u);
  TrajectoryState s;
  const Rendered r = render(t, s, 30000);
  for (std::size_t i = 0; i < r.u.size(); ++i) {
    ASSERT_TRUE(has(r.tag[i], RasterFlag::kImage)) << i;
    ASSERT_NEAR(std::hypot(r.u[i], r.v[i]), 1.0, 1e-12) << i;
  }
  EXPECT_NEAR(largest_step(r), 2 * kPi / 10000, 1e-9);
}

TEST(SpiralMode, ConstantLinearSpeedAlongTheArchimedeanSpiral) {
  TrajectoryConfig c = base(ScanMode::kSpiral);
  c.spiral_turns = 8;
  c.spiral_constant_linear_speed = true;
  const Trajectory t = Trajectory::make(c).value();
  TrajectoryState s;
  const Rendered r = render(t, s, t.frame_samples());
  const double a = 1.0 / (2 * kPi * 8);
  auto arc = [a](double th) { return 0.5 * a * (th * std::sqrt(1 + th * th) + std::asinh(th)); };
  // c = 2π·10 frame units/s at 10 kHz.
  const double ds = arc(2 * kPi * 8) / std::round(arc(2 * kPi * 8) / (2 * kPi * 10) * 10e3);
  int starts = 0;
  double prev_s = 0.0;
  for (std::size_t i = 0; i < r.u.size(); ++i) {
    const RasterTag& g = r.tag[i];
    if (has(g, RasterFlag::kReturn)) break;
    const double radius = std::hypot(r.u[i], r.v[i]);
    const double theta = radius / a;  // r = aθ
    // On the spiral: the angle of the point is θ (mod 2π).
    EXPECT_NEAR(std::remainder(std::atan2(r.v[i], r.u[i]) - theta, 2 * kPi), 0.0, 1e-9) << i;
    // Equal arc length per sample (the inversion), within 1e-9 of the step.
    if (i > 0) {
      EXPECT_NEAR(arc(theta) - prev_s, ds, 1e-9 * ds + 1e-13) << i;
    }
    // And the chord, on all but the innermost turn where the curvature bends it.
    if (i > 0 && radius > 1.0 / 8) {
      const double chord = std::hypot(r.u[i] - r.u[i - 1], r.v[i] - r.v[i - 1]);
      EXPECT_NEAR(chord / ds, 1.0, 1e-3) << i;
    }
    prev_s = arc(theta);
    EXPECT_EQ(g.line, std::min<std::uint32_t>(static_cast<std::uint32_t>(theta / (2 * kPi)), 7))
        << i;
    starts += has(g, RasterFlag::kLineStart) ? 1 : 0;
  }
  EXPECT_EQ(starts, 8);  // one line per turn
}

TEST(SpiralMode, ConstantAngularSpeedThenASmoothReturn) {
  TrajectoryConfig c = base(ScanMode::kSpiral);
  c.spiral_turns = 3;
  c.spiral_constant_linear_speed = false;
  c.frame.backward_speed_ratio = 2.0;
  const Trajectory t = Trajectory::make(c).value();
  TrajectoryState s;
  const Rendered r = render(t, s, t.frame_samples() + 1);
  const std::size_t out = 3000;  // 3 turns at 10 turns a second
  for (std::size_t i = 0; i < out; ++i) {
    const double theta = 2 * kPi * 3 * static_cast<double>(i) / out;
    EXPECT_NEAR(r.u[i], theta / (6 * kPi) * std::cos(theta), 1e-12) << i;
    EXPECT_NEAR(r.v[i], theta / (6 * kPi) * std::sin(theta), 1e-12) << i;
    EXPECT_EQ(r.tag[i].pixel, static_cast<std::uint32_t>(std::fmod(3.0 * i / out, 1.0) * 32)) << i;
    EXPECT_TRUE(has(r.tag[i], RasterFlag::kImage)) << i;
  }
  EXPECT_TRUE(has(r.tag[out - 1], RasterFlag::kFrameEnd));
  // The return: straight along u back to the centre, twice the edge speed at its peak.
  double peak = 0.0;
  for (std::size_t i = out; i < t.frame_samples(); ++i) {
    EXPECT_TRUE(has(r.tag[i], RasterFlag::kReturn)) << i;
    EXPECT_EQ(r.v[i], 0.0) << i;
    if (i == out) continue;  // the step from the spiral's last sample onto its end
    EXPECT_LE(r.u[i], r.u[i - 1]) << i;
    peak = std::max(peak, r.u[i - 1] - r.u[i]);
  }
  const double edge = 2 * kPi * 3 / out;
  EXPECT_LE(peak, 2.0 * edge * 1.0001);
  EXPECT_GT(peak, 1.9 * edge);
  EXPECT_EQ(r.u[t.frame_samples()], 0.0);             // the next frame starts at the centre
  EXPECT_LT(r.u[t.frame_samples() - 1], 0.1 * peak);  // arriving slowly: the ease-in
}

TEST(CycloidMode, ACircleAboutTheRasterCentre) {
  TrajectoryConfig c = base(ScanMode::kCycloid);
  c.frame.overscan = 0.1;
  c.frame.backward_speed_ratio = 2.0;
  c.frame.pixels_per_line = 20;
  c.cycloid_radius = 0.08;
  const Trajectory t = Trajectory::make(c).value();
  const Raster centre = Raster::make(c.frame).value();
  ASSERT_EQ(t.frame_samples(), centre.timing().frame_samples);
  TrajectoryState s;
  const std::size_t n = t.frame_samples() + 1;
  const Rendered r = render(t, s, n);
  RasterState rs;
  Rendered q{std::vector<double>(n), std::vector<double>(n), std::vector<RasterTag>(n)};
  centre.fill(rs, q.u, q.v, q.tag);
  const std::uint32_t turns = 24;  // round(20 · 1.2) a stroke
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(std::hypot(r.u[i] - q.u[i], r.v[i] - q.v[i]), 0.08, 1e-12) << i;
    EXPECT_EQ(r.tag[i].line, q.tag[i].line);
    EXPECT_EQ(r.tag[i].pixel, q.tag[i].pixel);
    EXPECT_EQ(r.tag[i].flags, q.tag[i].flags);
    if (has(r.tag[i], RasterFlag::kLineStart)) starts.push_back(i);
  }
  // Each stroke makes `turns` whole turns from φ = 0: the tip sits at +ρ along u at each start.
  for (std::size_t i : starts) {
    EXPECT_NEAR(r.u[i] - q.u[i], 0.08, 1e-12) << i;
    EXPECT_NEAR(r.v[i] - q.v[i], 0.0, 1e-12) << i;
  }
  const std::size_t fwd = centre.timing().forward_samples;
  int crossings = 0;  // φ passes 0 mod 2π once per turn
  for (std::size_t i = 1; i < fwd; ++i) {
    if (r.v[i - 1] - q.v[i - 1] < 0 && r.v[i] - q.v[i] >= 0) ++crossings;
  }
  EXPECT_EQ(crossings, static_cast<int>(turns) - 1);
  EXPECT_DOUBLE_EQ(t.u_extent(), 1.2 + 0.08);
  EXPECT_DOUBLE_EQ(t.v_extent(), 1.08);
}

void expect_error(const TrajectoryConfig& c, const std::string& field) {
  const Result<Trajectory> r = Trajectory::make(c);
  ASSERT_FALSE(r) << scan_mode_name(c.mode) << " " << field;
  EXPECT_EQ(r.error().field, field) << r.error().message();
  EXPECT_FALSE(r.error().value.empty());
  EXPECT_FALSE(r.error().allowed.empty());
}

TEST(TrajectoryValidation, ErrorsNameTheFieldInEveryMode) {
  for (ScanMode m : {ScanMode::kRaster, ScanMode::kRasterIdle, ScanMode::kCircle, ScanMode::kSpiral,
                     ScanMode::kCycloid}) {
    SCOPED_TRACE(scan_mode_name(m));
    TrajectoryConfig c = base(m);
    ASSERT_TRUE(Trajectory::make(c)) << Trajectory::make(c).error().message();
    c.frame.lines = 70000;
    expect_error(c, "frame.lines");
    c = base(m);
    c.frame.pixels_per_line = 0;
    expect_error(c, "frame.pixels_per_line");
    c = base(m);
    c.frame.tip_speed_nm_s = 100.0;  // and line_rate_hz: both set
    expect_error(c, "frame.line_rate_hz");
    c = base(m);
    c.frame.line_rate_hz = 0.0;
    c.frame.tip_speed_nm_s = 100.0;  // no line length
    expect_error(c, "frame.line_length_nm");
    c = base(m);
    c.frame.sample_rate_hz = 200.0;  // too few samples for 32 pixels
    expect_error(c, "frame.sample_rate_hz");
    c = base(m);
    c.frame.overscan = -0.1;
    expect_error(c, "frame.overscan");
    c = base(m);
    c.frame.backward_speed_ratio = 0.0;
    expect_error(c, "frame.backward_speed_ratio");
    c = base(m);
    c.frame.line_rate_hz = 1e-6;  // a line of 1e10 samples
    expect_error(c, "frame.line_rate_hz");
  }
  TrajectoryConfig c = base(ScanMode::kRasterIdle);
  c.idle_speed_ratio = 0.5;
  expect_error(c, "idle_speed_ratio");
  c.idle_speed_ratio = NAN;
  expect_error(c, "idle_speed_ratio");
  c = base(ScanMode::kSpiral);
  c.spiral_turns = 0;
  expect_error(c, "spiral_turns");
  c = base(ScanMode::kCycloid);
  c.cycloid_radius = 0.0;
  expect_error(c, "cycloid_radius");
  c.cycloid_radius = 1.5;
  expect_error(c, "cycloid_radius");
  const Result<Trajectory> r = Trajectory::make(c);
  EXPECT_NE(r.error().message().find("cycloid_radius = 1.5"), std::string::npos)
      << r.error().message();
  c = base(ScanMode::kCycloid);
  c.frame.pixels_per_line = 200;  // 200 turns in a 1000-sample line: 5 samples a turn
  c.frame.sample_rate_hz = 10e3;
  expect_error(c, "frame.sample_rate_hz");
  c = base(ScanMode::kRaster);
  c.mode = static_cast<ScanMode>(9);
  expect_error(c, "mode");
}

}  // namespace
}  // namespace spmscan
