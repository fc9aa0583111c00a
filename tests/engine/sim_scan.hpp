// sim_scan.hpp: the renderer offline on two axes of the sim driver's piezo, judged by the sim's
// true displacement — the engine's own RT path without the clock.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "drivers/sim_driver.hpp"
#include "engine/renderer.hpp"
#include "engine/snapshot.hpp"
#include "sim/piezo.hpp"

namespace spmscan::engine_test {

inline constexpr double kSimRate = 10e3;  ///< samples per second of the offline scans

/// The default profile's loop (config/spmscand.json), identified on the sim's default scanner.
inline LoopParams sim_loop() {
  LoopParams p;
  p.a = 31.26;
  p.bx = 299.91;
  p.by = 953.93;
  p.m = 1;
  p.n = 5;
  p.dalpha1_rad = -1.4624;
  p.dalpha2_rad = -0.3873;
  return p;
}

/// A 64 px × 16 line raster at 2 Hz of the 477 nm window centred at (+572, +572) nm,
/// ±300 V limits, on the sim loop.
inline engine::Settings sim_settings() {
  engine::Settings s;
  s.trajectory.frame.pixels_per_line = 64;
  s.trajectory.frame.lines = 16;
  s.trajectory.frame.line_rate_hz = 2.0;
  s.trajectory.frame.overscan = 0.05;
  s.window.size_x_nm = 477.0;
  s.window.size_y_nm = 477.0;
  s.window.centre_x_nm = 572.0;
  s.window.centre_y_nm = 572.0;
  s.loops = {sim_loop(), sim_loop()};
  for (auto& c : s.limits.channel) {
    c.min_V = -300.0;
    c.max_V = 300.0;
    c.slew_V_per_s = 2e5;
  }
  return s;
}

/// The sim driver's piezo at kSimRate with its "piezo" options (e.g. {"creep": true}).
inline PiezoConfig sim_piezo(const nlohmann::json& piezo) {
  SimDriver d;
  auto info = d.configure(nlohmann::json{{"piezo", piezo}}, kSimRate);
  EXPECT_TRUE(info.ok()) << (info ? "" : info.error().message());
  return d.piezo_config();
}

/// What one offline scan measured.
struct SimScan {
  std::vector<double> rms_nm;  ///< per complete frame: RMS |true − target| on image samples
  std::vector<std::uint64_t> starts;  ///< sample index of each compulsory correction's start
  engine::Status status{};            ///< the status at the end
};

/// Starts a scan from rest at 0 V and renders `frames` frames (1 ms blocks), stepping both sim
/// axes with the drive; `each_block` may change the snapshot between blocks (it returns the
/// snapshot to use, or nullptr to keep the present one).
template <class F>
SimScan run_sim_scan(const engine::Snapshot& snap, const PiezoConfig& piezo, int frames,
                     F&& each_block) {
  engine::EngineSetup setup;
  setup.sample_rate_hz = kSimRate;
  engine::Renderer r(setup, snap, 10);
  auto mx = SimPiezo::make(piezo), my = SimPiezo::make(piezo);
  EXPECT_TRUE(mx.ok() && my.ok());
  SimPiezo px = mx.value(), py = my.value();
  px.reset(0);
  py.reset(0);
  EXPECT_TRUE(r.command({engine::Command::Kind::kStart, {}}));
  SimScan out;
  double sum2 = 0;
  std::size_t count = 0;
  std::uint64_t frame = 0, sample = 0;
  engine::State last = engine::State::kIdle;
  while (r.status().frame < static_cast<std::uint64_t>(frames) && sample < 1u << 26) {
    if (const engine::Snapshot* next = each_block(r)) r.use(*next);
    OutputBlock b;
    const engine::State rendering = r.state();  // the state the block is rendered in
    const std::size_t n = r.render(10, &b);
    if (rendering == engine::State::kCorrecting && last != engine::State::kCorrecting)
      out.starts.push_back(b.first_sample);
    last = rendering;
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = px.step(b.volts[0][i]) - b.target_x_nm[i];
      const double ey = py.step(b.volts[1][i]) - b.target_y_nm[i];
      if (b.tags[i].flags & RasterFlag::kImage) {
        sum2 += ex * ex + ey * ey;
        ++count;
      }
    }
    sample += n;
    if (r.status().frame != frame) {
      frame = r.status().frame;
      out.rms_nm.push_back(count ? std::sqrt(sum2 / count) : 0.0);
      sum2 = 0;
      count = 0;
    }
    EXPECT_NE(r.state(), engine::State::kFault) << "fault " << static_cast<int>(r.status().fault);
    if (r.state() == engine::State::kFault) break;
  }
  out.status = r.status();
  return out;
}

/// The snapshot of s (no range check: these scans stay well inside the loops).
inline engine::Snapshot sim_snapshot(const engine::Settings& s) {
  engine::EngineSetup setup;
  setup.sample_rate_hz = kSimRate;
  auto snap = engine::make_snapshot(s, setup, s.limits);
  EXPECT_TRUE(snap.ok()) << (snap ? "" : snap.error().message());
  return snap.value();
}

}  // namespace spmscan::engine_test
