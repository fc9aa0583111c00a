// test_pipeline.cpp: the stage functions over spans — limits, cross-fade, the moving window —
// and the offline range check of a full-size frame.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "engine/pipeline.hpp"
#include "engine_fixture.hpp"

namespace spmscan::engine {
namespace {

TEST(Pipeline, LimitChannelClampsThenSlews) {
  std::vector<double> v{0.0, 5.0, 100.0, 100.0, -100.0, NAN};
  double prev = 0.0;
  const LimitStats st = limit_channel(v, -10.0, 10.0, 2.0, &prev);
  EXPECT_EQ(v, (std::vector<double>{0.0, 2.0, 4.0, 6.0, 4.0, 4.0}));
  EXPECT_EQ(st.clamped, 4u);  // 100, 100, −100, and NaN (held at the last output)
  EXPECT_EQ(prev, 4.0);
}

TEST(Pipeline, CrossfadeMovesTheWeightOneStepASample) {
  std::vector<double> comp(10, 1.0), lin(10, 0.0), out(10);
  const double w = crossfade(comp, lin, 1.0, 0.0, 0.25, out);
  EXPECT_EQ(w, 0.0);
  EXPECT_EQ(out[0], 0.75);
  EXPECT_EQ(out[3], 0.0);
}

TEST(Pipeline, MovingWindowRampsTheTargets) {
  WindowConfig a, b;
  b.centre_x_nm = 100.0;
  auto wa = Window::make(a), wb = Window::make(b);
  std::vector<double> u(4, 0.0), v(4, 0.0), x(4), y(4);
  map_targets(wa.value(), wb.value(), {}, {}, true, u, v, x, y);
  EXPECT_EQ(x, (std::vector<double>{25.0, 50.0, 75.0, 100.0}));
  map_targets(wa.value(), wb.value(), {}, {}, false, u, v, x, y);
  EXPECT_EQ(x, (std::vector<double>(4, 100.0)));
}

TEST(Pipeline, RangeCheckOfAFullSizeFrame) {
  EngineSetup setup;  // 100 kHz
  Settings s = engine_test::quick_settings();
  s.trajectory.frame.pixels_per_line = 256;
  s.trajectory.frame.lines = 256;
  s.trajectory.frame.line_rate_hz = 1.0;  // 12.9 M samples a frame at the engine's rate
  auto snap = make_snapshot(s, setup, s.limits);
  ASSERT_TRUE(snap.ok()) << snap.error().message();
  const auto t0 = std::chrono::steady_clock::now();
  const RangeCheck r = frame_range(snap.value(), {});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("range check of a 256×256 frame: %.1f ms\n", ms);  // reported, never asserted
  EXPECT_TRUE(r.ok);
  EXPECT_NEAR(r.min_V[0], -100.0, 1.0);  // the correction's saturation drive
  EXPECT_GT(r.max_V[0], 0.0);
  EXPECT_LT(r.max_V[0], 100.0);
}

}  // namespace
}  // namespace spmscan::engine
