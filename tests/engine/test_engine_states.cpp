// test_engine_states.cpp: the engine's states on the mock driver — scan, stop, pause, move,
// emergency stop and faults — judged on every recorded sample.
#include <gtest/gtest.h>

#include "engine_fixture.hpp"

namespace spmscan::engine_test {
namespace {

using engine::Fault;
using engine::State;
using engine::Status;

// The slew limit of the quick settings, one sample's worth, with rounding room.
constexpr double kMaxStepV = 2e4 / 20e3 + 1e-9;

TEST(EngineStates, ScanRunsThroughItsStatesAndStopsAtPark) {
  Rig rig;
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 5; }));
  EXPECT_TRUE(rig.engine->ready());
  EXPECT_TRUE(rig.engine->alive());
  EXPECT_EQ(rig.engine->status().state, State::kIdle);
  EXPECT_FALSE(rig.engine->status().amplifier_enable);

  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kCorrecting));
  ASSERT_TRUE(rig.wait_state(State::kApproach));
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  EXPECT_TRUE(rig.engine->status().memory_valid);
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.frame >= 1; }));
  // A second scan_start while scanning is refused, naming the state.
  auto again = rig.engine->scan_start();
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().field, "state");
  EXPECT_EQ(again.error().value, "scanning");

  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
  const Status s = rig.engine->status();
  EXPECT_TRUE(s.parked);
  EXPECT_FALSE(s.memory_valid);
  EXPECT_FALSE(s.amplifier_enable);
  EXPECT_EQ(s.fault, Fault::kNone);
  EXPECT_EQ(s.clamped_samples, 0u);
  rig.engine->shutdown();

  // Every recorded sample: steps within the slew limit, the enable on while the drive moved.
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(rig.max_step(c), kMaxStepV) << "channel " << c;
  const std::size_t n = rig.driver.recorded();
  ASSERT_GT(n, 8000u);
  bool saw_image = false, saw_enable = false;
  for (std::size_t i = 0; i < n; ++i) {
    saw_image = saw_image || (rig.driver.flags(i) & RasterFlag::kImage);
    saw_enable = saw_enable || rig.driver.enable(i);
    if (!rig.driver.enable(i)) {  // disabled only while parked
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(rig.driver.volts(c, i), 0.0) << "sample " << i;
    }
  }
  EXPECT_TRUE(saw_image);
  EXPECT_TRUE(saw_enable);
  EXPECT_EQ(rig.driver.volts(0, n - 1), 0.0);
  // The correction reached the lower saturation drive (−bx) before the approach.
  double lowest = 0;
  for (std::size_t i = 0; i < n; ++i)
    lowest = std::min(lowest, rig.driver.volts(0, i));
  EXPECT_NEAR(lowest, -100.0, 1.0);
}

TEST(EngineStates, FrameDoneEventsAndProgress) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.frame >= 2; }));
  engine::Engine::Event e;
  int frames = 0, states = 0;
  while (rig.engine->poll_event(&e)) {
    frames += e.kind == engine::Engine::Event::Kind::kFrameDone;
    states += e.kind == engine::Engine::Event::Kind::kStateChanged;
  }
  EXPECT_GE(frames, 2);
  EXPECT_GE(states, 3);  // correcting, approach, scanning
  const Status s = rig.engine->status();
  EXPECT_GE(s.frame_progress, 0.0);
  EXPECT_LE(s.frame_progress, 1.0);
}

TEST(EngineStates, PauseHoldsTheOutputsAndResumeContinues) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ASSERT_TRUE(rig.engine->scan_pause().ok());
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  const Status held = rig.engine->status();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const Status later = rig.engine->status();
  EXPECT_GT(later.samples, held.samples);  // still writing every period
  EXPECT_EQ(later.output_V, held.output_V);
  EXPECT_TRUE(later.amplifier_enable);
  EXPECT_FALSE(rig.engine->scan_pause().ok());
  ASSERT_TRUE(rig.engine->scan_resume().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.frame >= 1; }));
  EXPECT_EQ(rig.engine->status().fault, Fault::kNone);
  rig.engine->shutdown();
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(rig.max_step(c), kMaxStepV) << "channel " << c;
}

TEST(EngineStates, EmergencyStopLatchesAndRampsToPark) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  rig.engine->emergency_stop();
  // scan_start is refused at once, before the RT thread has even seen the stop.
  auto refused = rig.engine->scan_start();
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().value, "fault");
  ASSERT_TRUE(rig.wait_state(State::kFault));
  Status s = rig.engine->status();
  EXPECT_EQ(s.fault, Fault::kEmergencyStop);
  EXPECT_FALSE(s.amplifier_enable);
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.parked; }));
  // Latched: parked but still in fault until fault_reset.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.engine->status().state, State::kFault);
  EXPECT_FALSE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.engine->fault_reset().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
  EXPECT_EQ(rig.engine->status().fault, Fault::kNone);
  EXPECT_FALSE(rig.engine->fault_reset().ok());  // nothing latched any more
  // The memory was lost: the next scan corrects again.
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kCorrecting));
  rig.engine->shutdown();
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(rig.max_step(c), kMaxStepV) << "channel " << c;
}

TEST(EngineStates, FaultResetRefusedUntilParked) {
  engine::Settings s = quick_settings();
  for (auto& c : s.limits.channel)
    c.slew_V_per_s = 1e4;  // a 100 V ramp takes 10 ms
  Rig rig(quick_setup(), s);
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.output_V[0] < -90.0; }));
  rig.engine->emergency_stop();
  ASSERT_TRUE(rig.wait_state(State::kFault));
  if (!rig.engine->status().parked) {
    auto r = rig.engine->fault_reset();
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().reason.find("park"), std::string::npos);
  }
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.parked; }));
  EXPECT_TRUE(rig.engine->fault_reset().ok());
}

TEST(EngineStates, InjectedDeviceErrorLatchesDriverFault) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  rig.driver.inject(DriverCode::kDeviceError);
  ASSERT_TRUE(rig.wait_state(State::kFault));
  EXPECT_EQ(rig.engine->status().fault, Fault::kDriverError);
  EXPECT_FALSE(rig.engine->status().amplifier_enable);
  rig.driver.inject(DriverCode::kOk);
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.parked; }));
  EXPECT_EQ(rig.engine->status().state, State::kFault);
  EXPECT_TRUE(rig.engine->fault_reset().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
}

TEST(EngineStates, QueueStayingFullLatches) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kCorrecting));
  rig.driver.inject(DriverCode::kQueueFull);
  ASSERT_TRUE(rig.wait_state(State::kFault));
  EXPECT_EQ(rig.engine->status().fault, Fault::kDriverQueueFull);
  rig.driver.inject(DriverCode::kOk);
}

TEST(EngineStates, MoveFromIdleCorrectsFirstThenArrives) {
  Rig rig;
  engine::MoveRequest m;
  m.x_nm = 300.0;
  m.y_nm = -200.0;
  m.speed_nm_s = 1e5;
  m.approach_nm = 50.0;
  ASSERT_TRUE(rig.engine->move_to(m).ok());
  ASSERT_TRUE(rig.wait_state(State::kCorrecting));
  ASSERT_TRUE(rig.wait_state(State::kMoving));
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  const Status s = rig.engine->status();
  EXPECT_NEAR(s.target_x_nm, 300.0, 1e-6);
  EXPECT_NEAR(s.target_y_nm, -200.0, 1e-6);
  EXPECT_TRUE(s.memory_valid);
  EXPECT_FALSE(rig.engine->scan_resume().ok());  // a move leaves no scan to resume
  // Refused while scanning.
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  auto r = rig.engine->move_to(m);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "state");
  rig.engine->shutdown();
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(rig.max_step(c), kMaxStepV) << "channel " << c;
}

TEST(EngineStates, MoveOutsideTheCompensableRangeIsRefused) {
  Rig rig;
  engine::MoveRequest m;
  m.x_nm = 6000.0;  // the loop reaches ±5000 nm
  auto r = rig.engine->move_to(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("compensable"), std::string::npos) << r.error().message();
  EXPECT_EQ(rig.engine->status().state, State::kIdle);
}

TEST(EngineStates, OverrunIsCountedSkippedAndNeverBursted) {
  Rig rig;
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.heartbeat > 5; }));
  const std::size_t lead = 8 * 20;      // lead_periods × samples per period
  rig.driver.stall_next_write(0.0095);  // late by nine and a half periods: ≥ 5 with margin
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.overruns >= 5; }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const Status s = rig.engine->status();
  EXPECT_GE(s.overruns, 5u);  // no upper bound: a loaded machine adds overruns of its own
  EXPECT_GT(s.wake_latency_max_us, 4000u);
  rig.engine->shutdown();
  for (std::size_t k = 0; k < rig.driver.blocks(); ++k)
    ASSERT_LE(rig.driver.block_size(k), lead) << "block " << k;
}

TEST(EngineStates, LongStallWhileScanningLatchesUnderrun) {
  engine::EngineSetup setup = quick_setup();
  setup.underrun_fault_s = 0.005;
  Rig rig(setup);
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  rig.driver.stall_next_write(0.03);
  ASSERT_TRUE(rig.wait_state(State::kFault));
  const Status s = rig.engine->status();
  EXPECT_EQ(s.fault, Fault::kUnderrun);
  EXPECT_GT(s.underrun_samples, 100u);
}

TEST(EngineStates, ShortUnderrunKeepsTheScanInTime) {
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  const Status before = rig.engine->status();
  rig.driver.stall_next_write(0.02);  // 8 ms of lead, 20 ms of stall: ~12 ms dry
  ASSERT_TRUE(rig.wait([&](const Status& s) { return s.underrun_samples > 0; }, 2.0));
  const Status after = rig.engine->status();
  EXPECT_EQ(after.state, State::kScanning);
  EXPECT_GT(after.underrun_samples, 100u);
  EXPECT_LT(after.underrun_samples, 400u);
  EXPECT_GT(after.heartbeat, before.heartbeat);
  rig.engine->shutdown();
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(rig.max_step(c), kMaxStepV) << "channel " << c;
}

}  // namespace
}  // namespace spmscan::engine_test
