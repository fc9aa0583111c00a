// test_frame_range.cpp: the range check from turning points against the full render of every
// mode, and its work on frames of 10⁹ samples and 65536 turns.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "engine/frame_range.hpp"
#include "engine_fixture.hpp"

namespace spmscan::engine {
namespace {

constexpr ScanMode kModes[] = {ScanMode::kRaster, ScanMode::kRasterIdle, ScanMode::kCircle,
                               ScanMode::kSpiral, ScanMode::kCycloid};

// Exact agreement for the linear drives and Z (the same samples turn), 1 µV of rounding.
constexpr double kExactV = 1e-6;

struct Case {
  Settings settings;
  AxisNm drift{};
};

// A random small frame of mode m: window, rotation, calibration, plane, loops, HCE options.
Case random_case(std::mt19937_64& rng, ScanMode m) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto pick = [&](double lo, double hi) { return lo + (hi - lo) * U(rng); };
  Case c;
  Settings& s = c.settings;
  s = engine_test::quick_settings();
  TrajectoryConfig& t = s.trajectory;
  t.mode = m;
  t.frame.pixels_per_line = 4 + static_cast<int>(pick(0, 28));
  t.frame.lines = 2 * (1 + static_cast<int>(pick(0, 8)));
  t.frame.return_lines = 2;
  t.frame.overscan = U(rng) < 0.3 ? 0.0 : pick(0.0, 0.3);
  t.frame.backward_speed_ratio = U(rng) < 0.5 ? 1.0 : pick(0.5, 2.0);
  t.frame.line_rate_hz = pick(20.0, 80.0);
  t.spiral_turns = 1 + static_cast<int>(pick(0, 12));
  t.spiral_constant_linear_speed = U(rng) < 0.5;
  t.cycloid_radius = pick(0.05, 0.4);
  t.idle_speed_ratio = pick(1.0, 6.0);
  if (m == ScanMode::kCycloid) t.frame.line_rate_hz = pick(2.0, 6.0);
  if (m == ScanMode::kSpiral) t.frame.line_rate_hz = pick(5.0, 40.0);
  WindowConfig& w = s.window;
  w.size_x_nm = pick(500.0, 5000.0);
  w.size_y_nm = pick(500.0, 5000.0);
  w.centre_x_nm = pick(-1500.0, 1500.0);
  w.centre_y_nm = pick(-1500.0, 1500.0);
  w.rotation_rad = pick(-3.2, 3.2);
  if (U(rng) < 0.5)
    w.calibration = {pick(0.9, 1.1), pick(-0.1, 0.1), pick(-0.1, 0.1), pick(0.9, 1.1)};
  w.plane_gx = pick(-0.05, 0.05);
  w.plane_gy = pick(-0.05, 0.05);
  s.z_volts_per_nm = pick(-0.5, 0.5);
  for (LoopParams& p : s.loops) {
    p.a = pick(5.0, 60.0);
    p.m = U(rng) < 0.5 ? 1 : 3;  // m = 1: the drive peaks inside the branch (an ellipse)
    p.n = U(rng) < 0.3 ? 1 : 3;
    p.x0 = pick(-10.0, 10.0);
    p.dalpha1_rad = U(rng) < 0.3 ? pick(-0.3, 0.3) : 0.0;
  }
  s.hce_enabled = U(rng) < 0.75;
  const double law = U(rng);
  for (HceOptions& o : s.hce) {
    o.minor_loops = law < 0.2 ? MinorLoopLaw::kCongruent : MinorLoopLaw::kScaled;
    o.minor_split_exponent = law > 0.7 ? pick(0.6, 2.5) : 1.0;
  }
  for (auto& l : s.limits.channel) {
    l.min_V = -300.0;
    l.max_V = 300.0;
  }
  c.drift = {pick(-300.0, 300.0), pick(-300.0, 300.0)};
  return c;
}

TEST(FrameRange, EqualsTheFullRenderOverRandomFramesOfEveryMode) {
  EngineSetup setup = engine_test::quick_setup();  // 20 kHz
  std::mt19937_64 rng(20240610);
  int compared = 0, refused = 0;
  double worst_over = 0.0;
  for (int i = 0; i < 400; ++i) {
    const ScanMode mode = kModes[i % 5];
    const Case c = random_case(rng, mode);
    auto snap = make_snapshot(c.settings, setup, c.settings.limits);
    if (!snap) {  // a window beyond the compensable range, too few samples a pixel: drawn again
      ++refused;
      continue;
    }
    const RangeCheck ref = frame_range_render(snap.value(), c.drift);
    const RangeCheck got = frame_range(snap.value(), c.drift);
    ++compared;
    const bool comp = c.settings.hce_enabled;
    for (int ch = 0; ch < 3; ++ch) {
      SCOPED_TRACE(::testing::Message()
                   << "case " << i << " mode " << scan_mode_name(mode) << " channel " << ch
                   << " hce " << comp << " p " << c.settings.hce[0].minor_split_exponent);
      // Never narrower than the render: conservative.
      EXPECT_GE(got.max_V[ch], ref.max_V[ch] - kExactV);
      EXPECT_LE(got.min_V[ch], ref.min_V[ch] + kExactV);
      // The same samples turn: the linear drives and Z agree exactly; a compensated drive may
      // exceed the render where a branch peaks between two samples, by less than a sample's step.
      const double tol = (ch == 2 || !comp) ? kExactV : 0.005 * (ref.max_V[ch] - ref.min_V[ch]);
      EXPECT_LE(got.max_V[ch] - ref.max_V[ch], tol);
      EXPECT_LE(ref.min_V[ch] - got.min_V[ch], tol);
      if (ch < 2 && comp) {
        const double over = std::max(got.max_V[ch] - ref.max_V[ch], ref.min_V[ch] - got.min_V[ch]);
        worst_over = std::max(worst_over, over / (ref.max_V[ch] - ref.min_V[ch]));
      }
    }

    EXPECT_EQ(got.ok, ref.ok);
  }
  std::printf("compared %d frames (%d drawn again); widest compensated excess %.3g of the range\n",
              compared, refused, worst_over);
  EXPECT_GE(compared, 200);
}

}  // namespace
}  // namespace spmscan::engine

namespace spmscan::engine {
namespace {

// The default frame of config/spmscand.json (128 × 128 at 2 Hz) at the daemon's 100 kHz.
Settings default_frame() {
  Settings s = engine_test::quick_settings();
  s.trajectory.frame.pixels_per_line = 128;
  s.trajectory.frame.lines = 128;
  s.trajectory.frame.line_rate_hz = 2.0;
  return s;
}

// Checks s and returns the check; the work must stay below `budget` evaluations.
RangeCheck checked(const Settings& s, std::uint64_t budget, const char* what) {
  EngineSetup setup;  // 100 kHz
  auto snap = make_snapshot(s, setup, s.limits);
  EXPECT_TRUE(snap.ok()) << what << ": " << snap.error().message();
  if (!snap) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const RangeCheck r = frame_range(snap.value(), {});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %llu samples a frame, range check work %llu, %.0f ms (reported only)\n", what,
              static_cast<unsigned long long>(snap->trajectory.frame_samples()),
              static_cast<unsigned long long>(r.work), ms);
  EXPECT_LT(r.work, budget) << what;
  return r;
}

TEST(FrameRange, SixteenThousandPixelsALineCostLines) {
  Settings s = default_frame();
  s.trajectory.frame.pixels_per_line = 16384;  // 3.25 M samples a frame
  const RangeCheck r = checked(s, 50000, "raster 16384 pixels");
  EXPECT_TRUE(r.ok);
  s.trajectory.mode = ScanMode::kSpiral;  // the outer turn of 50 000 samples holds them
  s.trajectory.spiral_turns = 64;
  EXPECT_TRUE(checked(s, 100000, "spiral 64 turns, 16384 pixels").ok);
}

TEST(FrameRange, SixtyFiveThousandSpiralTurnsCostTurns) {
  Settings s = default_frame();
  s.trajectory.mode = ScanMode::kSpiral;
  s.trajectory.spiral_turns = 65536;  // 1.6·10⁹ samples a frame
  EXPECT_TRUE(checked(s, 20'000'000, "spiral 65536 turns").ok);
  s.trajectory.spiral_constant_linear_speed = false;
  s.trajectory.frame.line_rate_hz = 5.0;  // 1.3·10⁹ samples a frame
  EXPECT_TRUE(checked(s, 20'000'000, "spiral 65536 turns at constant angular speed").ok);
  s.trajectory.spiral_constant_linear_speed = true;
  s.trajectory.frame.line_rate_hz = 2.0;
  s.trajectory.frame.pixels_per_line = 16384;
  EXPECT_TRUE(checked(s, 20'000'000, "spiral 65536 turns, 16384 pixels").ok);
}

TEST(FrameRange, ASlowFourThousandSquareFrameIsCheckedAndJudged) {
  Settings s = default_frame();
  s.trajectory.frame.pixels_per_line = 4096;
  s.trajectory.frame.lines = 4096;
  s.trajectory.frame.line_rate_hz = 0.1;  // 2.05·10⁹ samples a frame
  s.window.rotation_rad = 0.3;
  const RangeCheck ok = checked(s, 1'000'000, "raster 4096 × 4096 at 0.1 Hz");
  EXPECT_TRUE(ok.ok);
  EXPECT_GT(ok.max_V[0], 0.0);
  // The same frame against limits it exceeds: refused with the drive it reaches.
  s.limits.channel[0].max_V = 0.5 * ok.max_V[0];
  EngineSetup setup;
  auto snap = make_snapshot(s, setup, s.limits);
  ASSERT_TRUE(snap.ok()) << snap.error().message();
  const auto refused = check_frame_range(snap.value(), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().field, "frame");
  EXPECT_NE(refused.error().reason.find("X drive reaches"), std::string::npos);
  EXPECT_NE(refused.error().reason.find("above limits.x.max_V"), std::string::npos);
}

}  // namespace
}  // namespace spmscan::engine
