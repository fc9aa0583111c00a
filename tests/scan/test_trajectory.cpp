// test_trajectory.cpp: Trajectory over every mode — names, raster delegation, bounds, steps,
// block splits, progress and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "scan/raster.hpp"
#include "scan/trajectory.hpp"
#include "test_trajectory_util.hpp"

namespace spmscan {
namespace {

using testing::expect_identical;
using testing::has;
using testing::largest_step;
using testing::render;
using testing::render_split;
using testing::Rendered;

RasterConfig small_frame() {
  RasterConfig c;
  c.pixels_per_line = 16;
  c.lines = 6;
  c.line_rate_hz = 5.0;
  c.sample_rate_hz = 4000.0;
  c.overscan = 0.1;
  c.return_lines = 2;
  return c;
}

TrajectoryConfig config_of(ScanMode m) {
  TrajectoryConfig c;
  c.mode = m;
  c.frame = small_frame();
  c.spiral_turns = 5;
  c.cycloid_radius = 0.05;
  return c;
}

TEST(Trajectory, ModeNamesRoundTrip) {
  for (ScanMode m : {ScanMode::kRaster, ScanMode::kRasterIdle, ScanMode::kCircle, ScanMode::kSpiral,
                     ScanMode::kCycloid}) {
    ScanMode back = ScanMode::kRaster;
    ASSERT_TRUE(scan_mode_from_name(scan_mode_name(m), &back)) << scan_mode_name(m);
    EXPECT_EQ(back, m);
  }
  EXPECT_STREQ(scan_mode_name(ScanMode::kRasterIdle), "raster_idle");
  ScanMode out = ScanMode::kCircle;
  EXPECT_FALSE(scan_mode_from_name("Raster", &out));
  EXPECT_FALSE(scan_mode_from_name("", &out));
  EXPECT_FALSE(scan_mode_from_name(nullptr, &out));
  EXPECT_EQ(out, ScanMode::kCircle);  // unchanged on failure
}

TEST(Trajectory, RasterDelegatesToRasterBitForBit) {
  const TrajectoryConfig c = config_of(ScanMode::kRaster);
  const Trajectory t = Trajectory::make(c).value();
  const Raster r = Raster::make(c.frame).value();
  EXPECT_EQ(t.frame_samples(), r.timing().frame_samples);
  EXPECT_DOUBLE_EQ(t.u_extent(), 1.2);
  EXPECT_DOUBLE_EQ(t.v_extent(), 1.0);

  const std::size_t n = 2 * t.frame_samples() + 77;
  TrajectoryState s;
  const Rendered a = render(t, s, n);
  RasterState rs;
  Rendered b{std::vector<double>(n), std::vector<double>(n), std::vector<RasterTag>(n)};
  r.fill(rs, b.u, b.v, b.tag);
  expect_identical(a, b);
  EXPECT_EQ(s, rs);

  double u0 = 0, v0 = 0;
  t.start_point(&u0, &v0);
  EXPECT_EQ(u0, a.u[0]);
  EXPECT_EQ(v0, a.v[0]);
  EXPECT_DOUBLE_EQ(u0, -1.2);
}

TEST(Trajectory, ProgressRunsThroughTheFrame) {
  for (ScanMode m : {ScanMode::kRaster, ScanMode::kRasterIdle, ScanMode::kCircle, ScanMode::kSpiral,
                     ScanMode::kCycloid}) {
    SCOPED_TRACE(scan_mode_name(m));
    const Result<Trajectory> r = Trajectory::make(config_of(m));
    ASSERT_TRUE(r) << r.error().message();
    const Trajectory& t = r.value();
    TrajectoryState s;
    EXPECT_EQ(t.progress(s), 0.0);
    const std::uint64_t f = t.frame_samples();
    std::vector<double> u(f / 4), v(f / 4);
    std::vector<RasterTag> g(f / 4);
    double last = 0.0;
    for (int q = 1; q <= 3; ++q) {
      t.fill(s, u, v, g);
      const double p = t.progress(s);
      EXPECT_NEAR(p, q * static_cast<double>(f / 4) / f, 1e-12);
      EXPECT_GT(p, last);
      last = p;
    }
    TrajectoryState whole;
    std::vector<double> uf(f), vf(f);
    std::vector<RasterTag> gf(f);
    t.fill(whole, uf, vf, gf);
    EXPECT_EQ(whole.frame, 1u);
    EXPECT_EQ(t.progress(whole), 0.0);  // the next frame's start
  }
}

TEST(Trajectory, RasterErrorsNameTheFrameField) {
  TrajectoryConfig c = config_of(ScanMode::kRaster);
  c.frame.lines = 0;
  Result<Trajectory> r = Trajectory::make(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "frame.lines");
  EXPECT_EQ(r.error().value, "0");
  c = config_of(ScanMode::kRaster);
  c.frame.sample_rate_hz = 100.0;
  r = Trajectory::make(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "frame.sample_rate_hz");
  EXPECT_NE(r.error().allowed.find("Hz"), std::string::npos) << r.error().allowed;
}

// A spread of configurations per mode: rate or tip speed, overscan, speed ratios, one line.
std::vector<TrajectoryConfig> variants() {
  std::vector<TrajectoryConfig> out;
  for (ScanMode m : {ScanMode::kRaster, ScanMode::kRasterIdle, ScanMode::kCircle, ScanMode::kSpiral,
                     ScanMode::kCycloid}) {
    TrajectoryConfig c = config_of(m);
    out.push_back(c);
    c.frame.overscan = 0.0;
    c.frame.backward_speed_ratio = 2.5;
    c.idle_speed_ratio = 7.0;
    c.spiral_constant_linear_speed = false;
    out.push_back(c);
    c = config_of(m);
    c.frame.line_rate_hz = 0.0;
    c.frame.tip_speed_nm_s = 3000.0;
    c.frame.line_length_nm = 500.0;
    c.frame.lines = 1;
    c.frame.return_lines = 1;
    c.frame.backward_speed_ratio = 0.5;
    c.spiral_turns = 1;
    c.cycloid_radius = 0.3;
    out.push_back(c);
  }
  return out;
}

std::string describe(const TrajectoryConfig& c) {
  return std::string(scan_mode_name(c.mode)) + " lines " + std::to_string(c.frame.lines) +
         " overscan " + std::to_string(c.frame.overscan) +
         (c.frame.tip_speed_nm_s != 0 ? " by tip speed" : " by line rate");
}

TEST(Trajectory, AnyBlockSplitGivesTheSameSamples) {
  for (const TrajectoryConfig& c : variants()) {
    SCOPED_TRACE(describe(c));
    const Trajectory t = Trajectory::make(c).value();
    const std::size_t n = 2 * t.frame_samples() + t.frame_samples() / 3;
    TrajectoryState s;
    const Rendered whole = render(t, s, n);
    for (unsigned seed : {1u, 2u}) {
      expect_identical(whole, render_split(t, n, seed, 97));
      expect_identical(whole, render_split(t, n, seed + 10, 5));
    }
  }
}

TEST(Trajectory, ExtentsBoundEverySampleAndFramesStartAtTheStartPoint) {
  for (const TrajectoryConfig& c : variants()) {
    SCOPED_TRACE(describe(c));
    const Trajectory t = Trajectory::make(c).value();
    const std::uint64_t f = t.frame_samples();
    TrajectoryState s;
    const Rendered r = render(t, s, 2 * f + 1);
    double u_max = 0.0, v_max = 0.0;
    for (std::size_t i = 0; i < r.u.size(); ++i) {
      u_max = std::max(u_max, std::abs(r.u[i]));
      v_max = std::max(v_max, std::abs(r.v[i]));
      EXPECT_EQ(has(r.tag[i], RasterFlag::kFrameStart), i % f == 0) << i;
    }
    EXPECT_LE(u_max, t.u_extent() + 1e-12);
    EXPECT_LE(v_max, t.v_extent() + 1e-12);
    EXPECT_GT(u_max, 0.9 * t.u_extent());  // the bounds are tight, not merely safe
    const bool rows = c.mode != ScanMode::kCircle && c.mode != ScanMode::kSpiral;
    if (!rows || c.frame.lines > 1) {
      EXPECT_GT(v_max, 0.5 * t.v_extent());
    }
    double u0 = 0, v0 = 0;
    t.start_point(&u0, &v0);
    for (std::uint64_t i : {std::uint64_t{0}, f, 2 * f}) {
      EXPECT_EQ(r.u[i], u0) << i;
      EXPECT_EQ(r.v[i], v0) << i;
    }
  }
}

TEST(Trajectory, NoStepExceedsTheBoundAcrossLinesFramesAndTheWrap) {
  for (const TrajectoryConfig& c : variants()) {
    SCOPED_TRACE(describe(c));
    const Trajectory t = Trajectory::make(c).value();
    TrajectoryState s;
    const Rendered r = render(t, s, 2 * t.frame_samples() + 2);
    const double worst = largest_step(r);
    EXPECT_LE(worst, t.max_step() * (1.0 + 1e-9)) << "bound " << t.max_step();
    EXPECT_GT(worst, 0.5 * t.max_step()) << "bound " << t.max_step();
  }
}

TEST(Trajectory, ImageSamplesCarryAColumnAndFrameEndsOnce) {
  for (const TrajectoryConfig& c : variants()) {
    SCOPED_TRACE(describe(c));
    const Trajectory t = Trajectory::make(c).value();
    TrajectoryState s;
    const Rendered r = render(t, s, t.frame_samples());
    std::vector<int> seen(c.frame.pixels_per_line, 0);
    int ends = 0;
    std::size_t last_image = 0;
    for (std::size_t i = 0; i < r.tag.size(); ++i) {
      const RasterTag& g = r.tag[i];
      if (has(g, RasterFlag::kImage)) {
        ASSERT_LT(g.pixel, static_cast<std::uint32_t>(c.frame.pixels_per_line)) << i;
        ++seen[g.pixel];
        last_image = i;
        EXPECT_FALSE(has(g, RasterFlag::kReturn)) << i;
      } else {
        EXPECT_EQ(g.pixel, kNoPixel) << i;
      }
      ends += has(g, RasterFlag::kFrameEnd) ? 1 : 0;
    }
    EXPECT_EQ(ends, 1);
    EXPECT_TRUE(has(r.tag[last_image], RasterFlag::kFrameEnd));
    for (int p = 0; p < c.frame.pixels_per_line; ++p)
      EXPECT_GT(seen[p], 0) << "column " << p;
  }
}

TEST(Trajectory, AStateOfAnotherTrajectoryRestartsAtTheNextFrame) {
  for (const TrajectoryConfig& c : variants()) {
    SCOPED_TRACE(describe(c));
    const Trajectory t = Trajectory::make(c).value();
    TrajectoryState s{4, 100000, 3};
    EXPECT_EQ(t.progress(s), 0.0);
    const Rendered r = render(t, s, 3);
    EXPECT_TRUE(has(r.tag[0], RasterFlag::kFrameStart));
    EXPECT_EQ(s, (TrajectoryState{5, 0, 3}));
  }
}

}  // namespace
}  // namespace spmscan
