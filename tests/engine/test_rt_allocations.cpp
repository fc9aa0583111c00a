// test_rt_allocations.cpp: the RT thread allocates (and frees) nothing after it starts, across
// a scan with window changes, HCE toggling, pause/resume, a move, an emergency stop and reset,
// and across plays (done, stopped, emergency-stopped) with their sensor capture.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>

#include "common/alloc_counter.hpp"
#include "drivers/sim_driver.hpp"
#include "engine/output_page.hpp"
#include "engine/rt_thread.hpp"
#include "engine_fixture.hpp"

namespace spmscan::engine_test {
namespace {

using engine::State;
using engine::Status;

struct ClearHook {
  ~ClearHook() { engine::set_rt_thread_hook(nullptr); }
};

TEST(RtAllocations, NoneInTheRtThreadAcrossAFullSession) {
  ClearHook clear;
  engine::set_rt_thread_hook([] { test::watch_this_thread(); });
  test::reset_watched();
  Rig rig;
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  // A sanity check that the counter sees this thread's allocations when asked to.
  test::watch_this_thread();
  int* volatile probe = new int(1);  // volatile: the new/delete pair may not be elided
  delete probe;
  test::watch_this_thread(false);
  EXPECT_EQ(test::watched_calls(), 2u);
  test::reset_watched();

  engine::Settings s = rig.engine->settings();
  s.window.centre_x_nm = 300.0;
  s.window.rotation_rad = 0.2;
  s.window.size_x_nm = 1500.0;
  s.drift.velocity_nm_s = {50.0, -20.0};
  s.drift.table = {{0.0, {0.0, 0.0}}, {0.05, {10.0, 5.0}}};
  ASSERT_TRUE(rig.engine->apply(s).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.hce_enabled = false;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  s.hce_enabled = true;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.frame >= 1; }));
  ASSERT_TRUE(rig.engine->scan_pause().ok());
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  engine::MoveRequest m;
  m.x_nm = 100.0;
  m.y_nm = 100.0;
  m.speed_nm_s = 1e5;
  ASSERT_TRUE(rig.engine->move_to(m).ok());
  ASSERT_TRUE(rig.wait_state(State::kMoving));
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  ASSERT_TRUE(rig.engine->scan_pause().ok());
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  ASSERT_TRUE(rig.engine->scan_resume().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  rig.engine->emergency_stop();
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.state == State::kFault && st.parked; }));
  ASSERT_TRUE(rig.engine->fault_reset().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  rig.engine->shutdown();
  engine::Engine::Event e;
  int events = 0;
  while (rig.engine->poll_event(&e))
    ++events;
  EXPECT_GT(events, 10);
  EXPECT_EQ(rig.engine->status().fault, engine::Fault::kNone);
  EXPECT_EQ(test::watched_calls(), 0u);
}

// The output page's RT write (every period): plain stores, nothing allocated or freed.
TEST(RtAllocations, NoneInTheOutputPageWrite) {
  char tmpl[] = "/tmp/spmscan-page-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::filesystem::path dir = tmpl;
  {
    engine::OutputPage page = engine::OutputPage::open((dir / "outputs.page").string());
    ASSERT_TRUE(page.mapped()) << page.error();
    Status st;
    page.begin(st);
    test::reset_watched();
    test::watch_this_thread();
    for (int k = 0; k < 10000; ++k) {
      st.heartbeat = static_cast<std::uint64_t>(k);
      st.output_V = {0.001 * k, -0.002 * k, 0.0};
      page.store(st);
    }
    test::watch_this_thread(false);
    EXPECT_EQ(test::watched_calls(), 0u);
    const auto again = engine::OutputPage::open((dir / "outputs.page").string());
    ASSERT_TRUE(again.previous().ok()) << again.previous().error().message;
    EXPECT_EQ(again.previous().value().heartbeat, 9999u);
  }
  std::filesystem::remove_all(dir);
}

// A session whose RT thread writes the output page every period allocates nothing either.
TEST(RtAllocations, NoneInTheRtThreadWithTheOutputPage) {
  ClearHook clear;
  char tmpl[] = "/tmp/spmscan-page-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::filesystem::path dir = tmpl;
  engine::set_rt_thread_hook([] { test::watch_this_thread(); });
  test::reset_watched();
  {
    engine::EngineSetup setup = quick_setup();
    setup.output_page_path = (dir / "outputs.page").string();
    Rig rig(setup);
    ASSERT_TRUE(rig.engine->output_page().mapped()) << rig.engine->output_page().error();
    ASSERT_TRUE(rig.engine->scan_start().ok());
    ASSERT_TRUE(rig.wait_state(State::kScanning));
    ASSERT_TRUE(rig.wait([](const Status& st) { return st.frame_progress > 0.2; }));
    rig.engine->emergency_stop();
    ASSERT_TRUE(rig.wait([](const Status& st) { return st.state == State::kFault && st.parked; }));
    rig.engine->shutdown();
  }
  EXPECT_EQ(test::watched_calls(), 0u);
  const auto page = engine::OutputPage::open((dir / "outputs.page").string());
  ASSERT_TRUE(page.previous().ok()) << page.previous().error().message;
  EXPECT_TRUE(page.previous().value().clean);
  EXPECT_EQ(page.previous().value().fault, engine::Fault::kEmergencyStop);
  std::filesystem::remove_all(dir);
}

// With the creep feed-forward, the thermal estimate and corrections between frames on, a scan
// whose window changes, a pause, a move and a stop allocate nothing in the RT thread either.
TEST(RtAllocations, NoneWithCreepThermalAndFrameCorrections) {
  ClearHook clear;
  engine::set_rt_thread_hook([] { test::watch_this_thread(); });
  test::reset_watched();
  engine::Settings s = quick_settings();
  s.creep = {engine::CreepSettings{}, engine::CreepSettings{}};
  s.correction_max_error_nm = 1e-6;  // every frame end that leaves a loop open corrects
  for (ThermalAxisConfig* a : {&s.thermal.x, &s.thermal.y}) {
    a->joule_per_v_nm = 1e-6;
    a->resistance_k_per_w = 10.0;
    a->time_constant_s = 1.0;
    a->beta_per_k = 1e-6;
    a->length_m = 0.01;
  }
  Rig rig(quick_setup(), s);
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait_state(State::kScanning));
  s = rig.engine->settings();
  s.window.centre_x_nm = 200.0;
  s.window.size_x_nm = 1500.0;
  ASSERT_TRUE(rig.engine->apply(s).ok());
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.frame >= 2; }));
  // A pause is refused while a correction between frames runs: try until it is taken.
  bool paused = false;
  for (int k = 0; k < 200 && !paused; ++k) {
    ASSERT_TRUE(rig.wait_state(State::kScanning));
    paused = rig.engine->scan_pause().ok();
  }
  ASSERT_TRUE(paused);
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  engine::MoveRequest m;
  m.x_nm = 100.0;
  m.y_nm = 100.0;
  m.speed_nm_s = 1e5;
  ASSERT_TRUE(rig.engine->move_to(m).ok());
  ASSERT_TRUE(rig.wait_state(State::kMoving));
  ASSERT_TRUE(rig.wait_state(State::kPaused));
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.wait_state(State::kIdle));
  rig.engine->shutdown();
  const Status st = rig.engine->status();
  EXPECT_EQ(st.fault, engine::Fault::kNone);
  EXPECT_NE(st.creep_nm[0], 0.0);
  EXPECT_GE(st.frame_corrections, 1u);
  EXPECT_EQ(test::watched_calls(), 0u);
}

// Plays on the sim driver (its sensor rows captured every period): one to its end, one stopped,
// one ended by an emergency stop, then the reset and a scan — nothing allocated or freed.
TEST(RtAllocations, NoneInTheRtThreadAcrossPlays) {
  ClearHook clear;
  engine::set_rt_thread_hook([] { test::watch_this_thread(); });
  test::reset_watched();
  SimDriver sim;
  engine::EngineSetup setup = quick_setup();
  setup.lead_periods = 16;
  auto info =
      sim.configure(nlohmann::json{{"piezo", {{"mechanics", false}}}}, setup.sample_rate_hz);
  ASSERT_TRUE(info.ok()) << info.error().message();
  auto made = engine::Engine::make(setup, sim, info.value(), quick_settings());
  ASSERT_TRUE(made.ok()) << made.error().message();
  engine::Engine& e = *made.value();
  ASSERT_TRUE(e.start().ok());
  auto wait = [&e](const std::function<bool(const Status&)>& pred) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < end && !pred(e.status()))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return pred(e.status());
  };
  auto drive = [] {  // 0.1 s: to 20 V and back
    auto p = std::make_shared<engine::PlayBuffer>();
    for (int k = 0; k < 2000; ++k) {
      p->x_V.push_back(0.02 * (k < 1000 ? k : 2000 - k));
      p->y_V.push_back(-0.5 * p->x_V.back());
    }
    return p;
  };
  auto ended = [](const engine::PlayBuffer& p) {
    const auto o = p.outcome.load();
    return o != engine::PlayOutcome::kPending && o != engine::PlayOutcome::kRunning;
  };
  auto done = drive();
  ASSERT_TRUE(e.play_start(done).ok());
  ASSERT_TRUE(wait([&](const Status& st) { return ended(*done) && st.state == State::kIdle; }));
  EXPECT_EQ(done->outcome.load(), engine::PlayOutcome::kDone);
  EXPECT_EQ(done->captured.load(), done->size());
  auto stopped = drive();
  ASSERT_TRUE(e.play_start(stopped).ok());
  ASSERT_TRUE(wait([](const Status& st) { return st.play_played > 500; }));
  ASSERT_TRUE(e.scan_stop().ok());
  ASSERT_TRUE(wait([&](const Status& st) { return ended(*stopped) && st.state == State::kIdle; }));
  EXPECT_EQ(stopped->outcome.load(), engine::PlayOutcome::kStopped);
  auto faulted = drive();
  ASSERT_TRUE(e.play_start(faulted).ok());
  ASSERT_TRUE(wait([](const Status& st) { return st.play_played > 500; }));
  e.emergency_stop();
  ASSERT_TRUE(wait([](const Status& st) { return st.state == State::kFault && st.parked; }));
  EXPECT_EQ(faulted->outcome.load(), engine::PlayOutcome::kFault);
  ASSERT_TRUE(e.fault_reset().ok());
  ASSERT_TRUE(wait([](const Status& st) { return st.state == State::kIdle; }));
  ASSERT_TRUE(e.scan_start().ok());
  ASSERT_TRUE(wait([](const Status& st) { return st.state == State::kScanning; }));
  e.shutdown();
  EXPECT_EQ(e.status().fault, engine::Fault::kNone);
  EXPECT_EQ(test::watched_calls(), 0u);
}

}  // namespace
}  // namespace spmscan::engine_test
