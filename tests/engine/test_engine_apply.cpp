// test_engine_apply.cpp: apply() — refusals that change nothing, and the slewed, cross-faded
// changes it lets through while a scan runs.
#include <gtest/gtest.h>

#include "engine_fixture.hpp"

namespace spmscan::engine_test {
namespace {

using engine::State;
using engine::Status;

TEST(EngineApply, OutOfRangeFrameIsRefusedNamingChannelAndOvershoot) {
  Rig rig;
  const std::uint64_t version = rig.engine->status().settings_version;
  engine::Settings s = quick_settings();
  s.window.centre_x_nm = 3000.0;  // X targets 2 … 4 µm: drives far above 20 V
  s.limits.channel[0].max_V = 20.0;
  auto r = rig.engine->apply(s);
  ASSERT_FALSE(r.ok());
  const ParamError& e = r.error();
  EXPECT_EQ(e.kind, ErrorKind::kRange);
  EXPECT_EQ(e.field, "frame");
  EXPECT_NE(e.reason.find("X drive reaches "), std::string::npos) << e.message();
  EXPECT_NE(e.reason.find(" V above limits.x.max_V"), std::string::npos) << e.message();
  EXPECT_NE(e.allowed.find("20.0"), std::string::npos) << e.message();
  // The overshoot the reason names is the reached value minus the limit.
  const double reached = std::stod(e.value);
  const std::size_t at = e.reason.find(", ") + 2;
  EXPECT_NEAR(std::stod(e.reason.substr(at)), reached - 20.0, 0.1) << e.message();
  // Nothing changed.
  EXPECT_EQ(rig.engine->settings().window.centre_x_nm, 0.0);
  EXPECT_EQ(rig.engine->settings().limits.channel[0].max_V, 150.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(rig.engine->status().settings_version, version);
  // check_range reports the same range without applying.
  const engine::RangeCheck rc = rig.engine->check_range(s);
  EXPECT_FALSE(rc.ok);
  EXPECT_NEAR(rc.max_V[0], reached, 0.1);
}

TEST(EngineApply, TargetsOutsideTheCompensableRangeAreRefused) {
  Rig rig;
  engine::Settings s = quick_settings();
  s.window.centre_y_nm = 4500.0;  // rows up to 5.5 µm; the loop reaches 5 µm
  auto r = rig.engine->apply(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "frame");
  EXPECT_EQ(r.error().kind, ErrorKind::kRange);
  EXPECT_NE(r.error().reason.find("model.loops[1]"), std::string::npos) << r.error().message();
}

TEST(EngineApply, InvalidFieldsAreNamedByTheirSettingsPath) {
  Rig rig;
  engine::Settings s = quick_settings();
  s.trajectory.frame.lines = 0;
  EXPECT_EQ(rig.engine->apply(s).error().field, "trajectory.frame.lines");
  s = quick_settings();
  s.loops[1].bx = -1.0;
  EXPECT_EQ(rig.engine->apply(s).error().field, "model.loops[1].bx");
  s = quick_settings();
  s.limits.channel[1].max_V = 200.0;  // wider than the hard limit (the initial 150 V)
  EXPECT_EQ(rig.engine->apply(s).error().field, "limits.y.max_V");
  s = quick_settings();
  s.correction.slew_v_per_s = 5e4;  // faster than the channels may slew
  EXPECT_EQ(rig.engine->apply(s).error().field, "correction.slew_v_per_s");
  EXPECT_EQ(rig.engine->apply(s).error().kind, ErrorKind::kInvalid);
}

TEST(EngineApply, LoopChangeWhileScanningIsRefusedAndAcceptedWhenIdle) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  engine::Settings s = rig.engine->settings();
  s.loops[0].a = 25.0;
  auto r = rig.engine->apply(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "model.loops");
  EXPECT_EQ(r.error().kind, ErrorKind::kBusy);
  EXPECT_NE(r.error().reason.find("model.loops cannot change while scanning"), std::string::npos);
  EXPECT_NE(r.error().reason.find("stop the scan first"), std::string::npos);
  EXPECT_EQ(rig.engine->settings().loops[0].a, 20.0);
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
  EXPECT_TRUE(rig.engine->apply(s).ok());
  EXPECT_EQ(rig.engine->settings().loops[0].a, 25.0);
}

TEST(EngineApply, HceOffWhileScanningCrossFadesWithoutAJump) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  const std::uint64_t limited = rig.engine->status().slew_limited_samples;
  engine::Settings s = rig.engine->settings();
  s.hce_enabled = false;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  bool between = false;
  ASSERT_TRUE(rig.wait([&](const Status& st) {
    between = between || (st.hce_blend > 0.0f && st.hce_blend < 1.0f);
    return st.hce_blend == 0.0f;
  }));
  EXPECT_TRUE(between);  // the fade took several periods (one line: 400 samples, 20 ms)
  EXPECT_FALSE(rig.engine->status().hce_enabled);
  s.hce_enabled = true;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.hce_blend == 1.0f; }));
  const Status end = rig.engine->status();
  EXPECT_EQ(end.state, State::kScanning);
  // The drive never had to be slew-limited: the fade itself is smooth (a switch would jump by
  // the loop's width, ~20 V, against 1 V a sample).
  EXPECT_EQ(end.slew_limited_samples, limited);
  EXPECT_EQ(end.clamped_samples, 0u);
}

TEST(EngineApply, WindowCentreChangeIsSlewedAtTheSetRate) {
  engine::Settings s = quick_settings();
  s.window.size_x_nm = 2.0;  // a tiny window: the targets are the centre within 1 nm
  s.window.size_y_nm = 2.0;
  Rig rig(quick_setup(), s);
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  const std::size_t from = rig.driver.recorded();
  s.window.centre_x_nm = 400.0;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  ASSERT_TRUE(rig.wait([](const Status& st) { return std::abs(st.target_x_nm - 400.0) < 1.0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  rig.engine->shutdown();
  // 2e4 nm/s at 20 kHz: 1 nm a sample, so 100 samples move at most 100 nm (+ the window).
  const std::size_t to = rig.driver.recorded();
  std::size_t first_move = 0, arrived = 0;
  for (std::size_t i = from; i + 100 < to; ++i) {
    if (rig.driver.enable(i + 100) && rig.driver.enable(i)) {
      ASSERT_LE(std::abs(rig.driver.target_x(i + 100) - rig.driver.target_x(i)), 102.0) << i;
    }
    if (!first_move && rig.driver.target_x(i) > 5.0) first_move = i;
    if (!arrived && rig.driver.target_x(i) > 399.0) arrived = i;
  }
  ASSERT_GT(first_move, 0u);
  ASSERT_GT(arrived, first_move);
  EXPECT_GE(arrived - first_move, 380u);  // 400 nm at 1 nm a sample
  EXPECT_LE(arrived - first_move, 420u);
}

}  // namespace
}  // namespace spmscan::engine_test
