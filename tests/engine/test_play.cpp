// test_play.cpp: Engine::play_start — a calibration sequence played through the sim driver sample
// for sample, the sensor captured per sample with its tags aligned; refusals that change nothing;
// stop, emergency stop and what follows a play.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "calib/calib_sequence.hpp"
#include "offline_sim.hpp"

namespace spmscan::engine_test {
namespace {

using engine::PlayBuffer;
using engine::PlayOutcome;
using engine::State;
using engine::Status;

// A small identification drive (lib/calib) within the quick settings' ±150 V and 2e4 V/s.
std::shared_ptr<PlayBuffer> small_play() {
  CalibLimits lim;
  lim.max_volts = 100.0;
  lim.slew_v_per_s = 1e4;
  lim.sample_rate_hz = quick_setup().sample_rate_hz;
  CalibSequenceOptions o;
  o.major_hz = 10.0;
  o.settle_cycles = 0;
  o.recorded_cycles = 1;
  o.minor_turns = 2;
  o.reversal_points = {0.0};
  o.hold_levels = {0.5};
  o.hold_s = 0.02;
  o.rest_s = 0.01;
  auto seq = calib_sequence(lim, o);
  EXPECT_TRUE(seq.ok()) << seq.error().message();
  auto p = std::make_shared<PlayBuffer>();
  p->x_V = seq->drive;
  for (double v : seq->drive)
    p->y_V.push_back(-0.5 * v);
  return p;
}

bool final_outcome(const PlayBuffer& p) {
  const PlayOutcome o = p.outcome.load();
  return o != PlayOutcome::kPending && o != PlayOutcome::kRunning;
}

// The sensor record equals, sample for sample, the rows the driver delivered for the samples
// that carried the drive (from `first` on).
void expect_capture(const OfflineSim& sim, const PlayBuffer& p, std::int64_t first) {
  std::size_t differ = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto s = static_cast<std::size_t>(first) + k;
    if (!(p.sensor_x_nm[k] == sim.row(0, s) && p.sensor_y_nm[k] == sim.row(1, s))) ++differ;
  }
  EXPECT_EQ(differ, 0u) << "of " << p.size();
  EXPECT_EQ(p.captured.load(), p.size());
}

void play_and_check(std::uint32_t latency) {
  PlayRig rig(latency);
  auto p = small_play();
  ASSERT_GT(p->size(), 1000u);
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  rig.engine->step(1);
  EXPECT_EQ(rig.engine->status().state, State::kCalibrating);
  EXPECT_EQ(rig.engine->status().play_total, p->size());
  ASSERT_TRUE(rig.run_until([&](const Status& s) { return s.play_played > p->size() / 2; }));
  EXPECT_LT(rig.engine->status().play_played, p->size());
  EXPECT_EQ(rig.engine->status().state, State::kCalibrating);
  ASSERT_TRUE(rig.run_until([&](const Status&) { return final_outcome(*p); }));
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kDone);
  EXPECT_EQ(p->played.load(), p->size());
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.state == State::kIdle; }));
  const Status st = rig.engine->status();
  EXPECT_TRUE(st.parked);
  EXPECT_FALSE(st.memory_valid);
  EXPECT_EQ(st.fault, engine::Fault::kNone);
  EXPECT_EQ(st.play_played, p->size());
  EXPECT_EQ(st.play_captured, p->size());
  EXPECT_EQ(st.play_outcome, PlayOutcome::kDone);
  // Output sample for sample: X and Y as given, Z at park throughout.
  const std::int64_t first = rig.sim.find(p->x_V);
  ASSERT_GE(first, 0) << "the drive is not in the output";
  std::size_t y_differ = 0, z_moved = 0;
  for (std::size_t k = 0; k < p->size(); ++k) {
    y_differ += rig.sim.volts(1, first + k) != p->y_V[k];
    z_moved += rig.sim.volts(2, first + k) != 0.0;
  }
  EXPECT_EQ(y_differ, 0u);
  EXPECT_EQ(z_moved, 0u);
  expect_capture(rig.sim, *p, first);
}

TEST(EnginePlay, OutputsEverySampleAndCapturesTheSensorRows) {
  play_and_check(0);
}

// With input latency the last rows come after the last sample: the play waits for them.
TEST(EnginePlay, WaitsForTheRowsOfADriverWithInputLatency) {
  play_and_check(500);
}

TEST(EnginePlay, TheRampToTheFirstSampleKeepsTheSlewLimit) {
  PlayRig rig;
  auto p = small_play();
  for (double& v : p->x_V)
    v += 40.0;  // starts 40 V away from park
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  ASSERT_TRUE(rig.run_until([&](const Status&) { return final_outcome(*p); }));
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kDone);
  const std::int64_t first = rig.sim.find(p->x_V);
  // 1 V a sample at most (2e4 V/s at 20 kHz): at least ⌈x0⌉ − 1 samples before the first.
  ASSERT_GE(first, static_cast<std::int64_t>(std::ceil(p->x_V[0])) - 1);
  for (std::int64_t s = 1; s <= first; ++s)
    EXPECT_LE(std::abs(rig.sim.volts(0, s) - rig.sim.volts(0, s - 1)), 1.0 + 1e-12) << s;
  expect_capture(rig.sim, *p, first);
}

void expect_refused(PlayRig& rig, std::shared_ptr<PlayBuffer> p, const std::string& field,
                    const std::string& value) {
  const std::uint64_t done = rig.engine->status().commands_done;
  auto r = rig.engine->play_start(p);
  ASSERT_FALSE(r.ok()) << field;
  EXPECT_EQ(r.error().field, field);
  if (!value.empty()) {
    EXPECT_EQ(r.error().value, value);
  }
  EXPECT_FALSE(r.error().allowed.empty());
  rig.engine->step(5);
  EXPECT_EQ(rig.engine->status().state, State::kIdle);
  EXPECT_EQ(rig.engine->status().commands_done, done);
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kPending);
}

TEST(EnginePlay, ADriveBeyondTheLimitsOrTheSlewIsRefusedNamingTheSample) {
  PlayRig rig;
  rig.engine->step(2);
  auto p = small_play();
  p->x_V[5] = 150.5;  // the limits are ±150 V
  expect_refused(rig, p, "play.x_V[5]", "150.5");
  p = small_play();
  p->y_V[7] = p->y_V[6] + 1.5;  // 1 V a sample at most
  expect_refused(rig, p, "play.y_V[7]", "");
  p = small_play();
  p->x_V[3] = std::nan("");
  expect_refused(rig, p, "play.x_V[3]", "");
  p = small_play();
  p->y_V.pop_back();
  expect_refused(rig, p, "play.y_V", "");
  expect_refused(rig, std::make_shared<PlayBuffer>(), "play.x_V", "");
  // A narrowed limit is the one in force.
  engine::Settings s = rig.engine->settings();
  s.limits.channel[0].max_V = 90.0;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  p = small_play();
  std::size_t over = 0;
  while (p->x_V[over] <= 90.0)
    ++over;
  expect_refused(rig, p, "play.x_V[" + std::to_string(over) + "]", "");
}

TEST(EnginePlay, RefusedWithoutAPositionSensor) {
  MockDriver mock(1000);  // no sensor, as the null driver
  auto info = mock.configure(nlohmann::json::object(), quick_setup().sample_rate_hz);
  auto e = engine::Engine::make(quick_setup(), mock, info.value(), quick_settings());
  ASSERT_TRUE(e.ok());
  ASSERT_TRUE(e.value()->start_offline().ok());
  auto p = small_play();
  auto r = e.value()->play_start(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "driver");
  EXPECT_NE(r.error().message().find("sensor"), std::string::npos) << r.error().message();
  e.value()->step(5);
  EXPECT_EQ(e.value()->status().state, State::kIdle);
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kPending);
  e.value()->shutdown();
}

TEST(EnginePlay, RefusedWhileScanningAndWhileAPlayRuns) {
  PlayRig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.state == State::kScanning; }));
  auto p = small_play();
  auto r = rig.engine->play_start(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "state");
  EXPECT_EQ(r.error().kind, ErrorKind::kBusy);
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kPending);
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.state == State::kIdle; }));
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  auto second = small_play();
  auto r2 = rig.engine->play_start(second);  // before the RT thread took the first
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.error().kind, ErrorKind::kBusy);
  rig.engine->step(3);
  ASSERT_FALSE(rig.engine->play_start(second).ok());  // while it plays
  EXPECT_FALSE(rig.engine->scan_start().ok());
  EXPECT_FALSE(rig.engine->move_to({}).ok());
  EXPECT_EQ(second->outcome.load(), PlayOutcome::kPending);
  ASSERT_TRUE(rig.run_until([&](const Status&) { return final_outcome(*p); }));
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kDone);
}

TEST(EnginePlay, ScanStopMidPlayStopsAndParks) {
  PlayRig rig;
  auto p = small_play();
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  ASSERT_TRUE(rig.run_until([&](const Status& s) { return s.play_played > p->size() / 3; }));
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  rig.engine->step(1);
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kStopped);
  EXPECT_LT(p->played.load(), p->size());
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.state == State::kIdle; }));
  const Status st = rig.engine->status();
  EXPECT_TRUE(st.parked);
  EXPECT_EQ(st.fault, engine::Fault::kNone);
  EXPECT_EQ(st.play_outcome, PlayOutcome::kStopped);
  // Another play runs after it.
  auto again = small_play();
  ASSERT_TRUE(rig.engine->play_start(again).ok());
  ASSERT_TRUE(rig.run_until([&](const Status&) { return final_outcome(*again); }));
  EXPECT_EQ(again->outcome.load(), PlayOutcome::kDone);
}

TEST(EnginePlay, EmergencyStopEndsItInFaultAndResetsNothingElse) {
  PlayRig rig;
  const engine::Settings before = rig.engine->settings();
  auto p = small_play();
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  ASSERT_TRUE(rig.run_until([&](const Status& s) { return s.play_played > p->size() / 3; }));
  const std::uint64_t captured = p->captured.load();
  EXPECT_GT(captured, 0u);
  rig.engine->emergency_stop();
  rig.engine->step(1);
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kFault);
  EXPECT_EQ(rig.engine->status().state, State::kFault);
  EXPECT_EQ(rig.engine->status().fault, engine::Fault::kEmergencyStop);
  EXPECT_GE(p->captured.load(), captured);  // the record so far is kept
  EXPECT_FALSE(std::isnan(p->sensor_x_nm[0]));
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.parked; }));
  EXPECT_EQ(rig.engine->settings().limits.channel[0].max_V, before.limits.channel[0].max_V);
  EXPECT_FALSE(rig.engine->play_start(small_play()).ok());  // in fault
  ASSERT_TRUE(rig.engine->fault_reset().ok());
  ASSERT_TRUE(rig.run_until([](const Status& s) { return s.state == State::kIdle; }));
  EXPECT_EQ(rig.engine->status().play_outcome, PlayOutcome::kFault);
}

// The play goes through the limits stage as every drive does: limits narrowed below the drive
// while it plays clamp it, and the clamp latches kLimit.
TEST(EnginePlay, ALimitNarrowedWhileItPlaysLatchesTheLimitFault) {
  PlayRig rig;
  auto p = small_play();
  for (double& v : p->x_V)
    v *= 1.4;  // to ±140 V, within ±150 V and 1 V a sample
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  ASSERT_TRUE(rig.run_until([](const Status& st) { return st.state == State::kCalibrating; }));
  engine::Settings s = rig.engine->settings();
  s.limits.channel[0].min_V = -120.0;  // the frame (its correction to ±100 V) stays inside
  s.limits.channel[0].max_V = 120.0;
  auto applied = rig.engine->apply(s);
  ASSERT_TRUE(applied.ok()) << applied.error().message();
  ASSERT_TRUE(rig.run_until([&](const Status&) { return final_outcome(*p); }));
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kFault);
  EXPECT_EQ(rig.engine->status().fault, engine::Fault::kLimit);
  EXPECT_LT(p->played.load(), p->size());
}

TEST(EnginePlay, AScanAfterAPlayStartsWithTheCompulsoryCorrection) {
  engine::Settings s = quick_settings();
  s.creep = {engine::CreepSettings{}, engine::CreepSettings{}};
  PlayRig rig(0, s);
  auto p = small_play();
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  ASSERT_TRUE(rig.run_until([](const Status& st) { return st.state == State::kCalibrating; }));
  ASSERT_TRUE(rig.run_until([](const Status& st) { return st.state == State::kIdle; }));
  EXPECT_EQ(p->outcome.load(), PlayOutcome::kDone);
  EXPECT_FALSE(rig.engine->status().memory_valid);
  // The creep model followed the played drive: it holds the creep of that history.
  EXPECT_NE(rig.engine->status().creep_nm[0], 0.0);
  ASSERT_TRUE(rig.engine->scan_start().ok());
  rig.engine->step(1);
  EXPECT_EQ(rig.engine->status().state, State::kCorrecting);
  ASSERT_TRUE(rig.run_until([](const Status& st) { return st.state == State::kScanning; }));
  EXPECT_TRUE(rig.engine->status().memory_valid);
  ASSERT_TRUE(rig.run_until([](const Status& st) { return st.frame >= 1; }));
  EXPECT_EQ(rig.engine->status().fault, engine::Fault::kNone);
}

}  // namespace
}  // namespace spmscan::engine_test
