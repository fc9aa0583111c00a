// engine_fixture.hpp: a quick engine (20 kHz, 1 ms periods) on the mock driver, and helpers
// that wait for states and judge the recorded output.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/engine.hpp"
#include "mock_driver.hpp"

namespace spmscan::engine_test {

/// 20 kHz, 1 ms periods, 8 periods of lead, SCHED_FIFO at a low priority, no memory lock.
inline engine::EngineSetup quick_setup() {
  engine::EngineSetup s;
  s.sample_rate_hz = 20e3;
  s.period_s = 1e-3;
  s.lead_periods = 8;
  s.rt_priority = 10;
  s.lock_memory = false;
  return s;
}

/// A loop of a ±100 V, ±5 µm axis.
inline LoopParams test_loop() {
  LoopParams p;
  p.a = 20.0;
  p.bx = 100.0;
  p.by = 5000.0;
  p.m = 3;
  p.n = 3;
  return p;
}

/// An 8-line, 16-pixel raster at 25 Hz (0.2 s a frame, 10 % overscan) in a 2 µm window;
/// ±150 V limits.
inline engine::Settings quick_settings() {
  engine::Settings s;
  s.trajectory.frame.pixels_per_line = 16;
  s.trajectory.frame.lines = 8;
  s.trajectory.frame.line_rate_hz = 25.0;
  s.trajectory.frame.return_lines = 2;
  s.trajectory.frame.overscan = 0.1;  // the slow axis steps inside the overscan, smoothly
  s.window.size_x_nm = 2000.0;
  s.window.size_y_nm = 2000.0;
  s.loops = {test_loop(), test_loop()};
  for (auto& c : s.limits.channel) {
    c.min_V = -150.0;
    c.max_V = 150.0;
    c.slew_V_per_s = 2e4;
    c.park_V = 0.0;
  }
  s.limits.centre_slew_nm_s = 2e4;
  s.limits.size_slew_nm_s = 2e4;
  s.limits.rotation_slew_rad_s = 2.0;
  s.correction.slew_v_per_s = 1e4;
  s.correction.settle_s = 0.01;
  return s;
}

/// An engine on a mock driver, started.
struct Rig {
  explicit Rig(engine::EngineSetup setup = quick_setup(),
               engine::Settings settings = quick_settings(), std::size_t record = 400000)
      : driver(record) {
    auto info = driver.configure(nlohmann::json::object(), setup.sample_rate_hz);
    auto e = engine::Engine::make(setup, driver, info.value(), settings);
    if (!e) ADD_FAILURE() << e.error().message();
    engine = std::move(e.value());
    auto r = engine->start();
    if (!r) ADD_FAILURE() << r.error().message();
  }
  ~Rig() {
    if (engine) engine->shutdown();
  }

  /// Waits (up to timeout_s) until pred(status) holds; true when it did.
  bool wait(const std::function<bool(const engine::Status&)>& pred, double timeout_s = 5.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (pred(engine->status())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  /// Waits until the engine is in state s.
  bool wait_state(engine::State s, double timeout_s = 5.0) {
    return wait([s](const engine::Status& st) { return st.state == s; }, timeout_s);
  }

  /// Largest |Δ| between consecutive recorded samples of channel c.
  double max_step(int c) const {
    double m = std::abs(driver.volts(c, 0) - 0.0);
    for (std::size_t i = 1; i < driver.recorded(); ++i)
      m = std::max(m, std::abs(driver.volts(c, i) - driver.volts(c, i - 1)));
    return m;
  }

  MockDriver driver;
  std::unique_ptr<engine::Engine> engine;
};

}  // namespace spmscan::engine_test
