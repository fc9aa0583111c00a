// test_gpio_dac_engine.cpp: a scan end to end through the gpio_dac driver's recording back end
// (the engine offline, as tests/engine runs it) — the frames decoded from the recorded lines
// move the axes and carry the sync outputs; the interlock latches a fault and the engine parks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "engine/engine_fixture.hpp"
#include "fixtures/dac_fixture.hpp"
#include "fixtures/gpio_rig.hpp"

namespace spmscan {
namespace {

using engine::State;
using engine::Status;

struct GpioRig {
  GpioDacDriver dac;
  std::unique_ptr<engine::Engine> engine;
  engine::EngineSetup setup = engine_test::quick_setup();

  explicit GpioRig(const nlohmann::json& options) {
    setup.rt_priority = 0;  // the outcome, not the timing, is under test
    auto info = dac.configure(options, setup.sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    auto e = engine::Engine::make(setup, dac, info.value(), engine_test::quick_settings());
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
  }
  bool wait(const std::function<bool(const Status&)>& pred, double timeout_s = 20.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (pred(engine->status())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
};

// Per sample (after the start outputs), the X, Y, Z codes decoded from its three words.
std::vector<std::array<std::uint32_t, 3>> sample_codes(const GpioDacDriver& d) {
  const auto ev = test::decode_recording(d);
  std::vector<std::array<std::uint32_t, 3>> out;
  EXPECT_EQ(ev.size() % 4, 0u);
  for (std::size_t i = 0; i + 3 < ev.size(); i += 4) {
    std::array<std::uint32_t, 3> s{};
    for (int k = 0; k < 3; ++k)
      s[k] = test::bits_value(ev[i + k].text.substr(11));  // "w0:" + command + address
    EXPECT_EQ(ev[i + 3].text, "ldac");
    out.push_back(s);
  }
  return out;
}

constexpr std::uint32_t kParkCode = 32768;  // 0 V of −300 … 300 V, 16 bits

TEST(GpioDacEngine, AScanRunsThroughTheRecordingBackEnd) {
  GpioRig rig(test::gpio_ad5686_options());
  ASSERT_TRUE(rig.engine->start().ok());
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.frame >= 2; }))
      << "state " << static_cast<int>(rig.engine->status().state) << " fault "
      << static_cast<int>(rig.engine->status().fault) << " underrun samples "
      << rig.engine->status().underrun_samples;
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.parked && s.state == State::kIdle; }));
  // Samples the emulated output lacked (a starved test thread): the engine runs the trajectory
  // past them, so their strokes' line starts are never output.
  const std::uint64_t lost = rig.engine->status().underrun_samples;
  rig.engine->shutdown();
  const auto codes = sample_codes(rig.dac);
  ASSERT_GT(codes.size(), 5000u);  // two frames at 20 kHz
  // The scan moved X over tens of volts (1 code = 600 V / 65535) and ended at park.
  std::uint32_t lo = kParkCode, hi = kParkCode;
  for (const auto& s : codes) {
    lo = std::min(lo, s[0]);
    hi = std::max(hi, s[0]);
  }
  EXPECT_GT(hi - lo, 20.0 / (600.0 / 65535.0));
  EXPECT_EQ(codes.front()[0], kParkCode);
  EXPECT_EQ(codes.back()[0], kParkCode);
  EXPECT_EQ(codes.back()[1], kParkCode);
  // Between two frame-sync rises the line sync rose once per stroke of the frame.
  const SpiWiring& w = rig.dac.gpio().wiring;
  std::vector<int> strokes_per_frame;
  int strokes = -1;
  for (const LineTransition& t : rig.dac.recording()->transitions()) {
    if (t.line == w.frame_sync && t.level) {
      if (strokes >= 0) strokes_per_frame.push_back(strokes);
      strokes = 0;
    }
    if (t.line == w.line_sync && t.level && strokes >= 0) ++strokes;
  }
  ASSERT_GE(strokes_per_frame.size(), 1u);
  const auto& frame = engine_test::quick_settings().trajectory.frame;
  for (int n : strokes_per_frame) {
    // One stroke per image line (forward and backward alternate), then the return.
    const int strokes_expected = static_cast<int>(frame.lines + frame.return_lines);
    if (lost == 0) {
      EXPECT_EQ(n, strokes_expected);
    }
    EXPECT_LE(n, strokes_expected);
    EXPECT_GE(n, strokes_expected - 1 - static_cast<int>(lost / 200));
  }
}

TEST(GpioDacEngine, TheInterlockLatchesAFaultAndTheEngineParks) {
  nlohmann::json o = test::gpio_ad5686_options();
  o["recording"] = {{"interlock_at_sample", 12000}};  // 0.6 s in: mid-scan
  GpioRig rig(o);
  ASSERT_TRUE(rig.engine->start().ok());
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.state == State::kFault; }));
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.parked; }));
  const Status s = rig.engine->status();
  EXPECT_EQ(s.fault, engine::Fault::kDriverFault);
  EXPECT_EQ(s.driver_fault, DriverFaultKind::kInterlock);
  EXPECT_EQ(s.unreachable_channels, 0u);
  EXPECT_EQ(s.driver_fault_sample, 11999u);  // the 12000th sample output (engine samples from 0)
  rig.engine->shutdown();
  const auto codes = sample_codes(rig.dac);
  ASSERT_GT(codes.size(), 12000u);
  EXPECT_NE(codes[12000][0], kParkCode);  // codes[0] is activate's start outputs;  // away from
                                          // park when the interlock opened …
  EXPECT_EQ(codes.back()[0], kParkCode);  // … and ramped back
  EXPECT_EQ(codes.back()[1], kParkCode);
}

}  // namespace
}  // namespace spmscan
