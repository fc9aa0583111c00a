// bench_engine.cpp: the engine's whole per-period pipeline rendered offline into the null driver,
// against the HCE block of the same two axes alone; the range check of a frame against the full
// render it stands for.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <vector>

#include "bench_report.hpp"
#include "config/config.hpp"
#include "drivers/driver.hpp"
#include "engine/frame_range.hpp"
#include "engine/renderer.hpp"
#include "engine/snapshot.hpp"
#include "hce/axis.hpp"
#include "model/loop.hpp"

namespace {

using namespace spmscan;

// Skips a benchmark, saying why on stderr too (the JSON reporter drops skipped runs).
void skip(benchmark::State& state, const std::string& why) {
  std::cerr << "bench_engine: " << why << "\n";
  state.SkipWithError(why.c_str());
}

// The daemon's embedded default (sim-identified loop, 100 kHz, 1 ms period, 128 × 128 at
// 2 Hz), with the default profile's loops as the daemon's initial settings take them.
struct Setup {
  config::DaemonConfig cfg;
  engine::Settings settings;
  std::size_t block = 0;  // samples per RT period
};

Setup daemon_default() {
  auto cfg = config::load("");
  if (!cfg) {
    std::cerr << "bench_engine: embedded default refused: " << cfg.error().message() << "\n";
    std::exit(1);
  }
  Setup s{*cfg, cfg->defaults, 0};
  const auto& profile = cfg->profiles.at(cfg->defaults.profile);
  s.settings.loops = profile.loops;
  profile.apply_to(s.settings);
  s.block = static_cast<std::size_t>(cfg->setup.sample_rate_hz * cfg->setup.period_s + 0.5);
  return s;
}

// Renderer (trajectory → window → HCE → plane → limits) plus the null driver's write, one RT
// period per iteration, in the scanning state (the correction and approach are run first).
// The figure's target (issue #11 §4): ≥ 50 M samples/s and ≥ 0.85 × BM_HceTwoAxes.
void render_null(benchmark::State& state, bool stage_timing) {
  Setup s = daemon_default();
  s.cfg.setup.stage_timing = stage_timing;
  const auto snap = engine::make_snapshot(s.settings, s.cfg.setup, s.cfg.hard_limits);
  if (!snap) {
    skip(state, "snapshot refused: " + snap.error().message());
    return;
  }
  auto driver = make_driver("null");
  // The deepest FIFO the driver allows (42 s at 100 kHz): once a run outpaces even that, the
  // remaining blocks are refused by the same check every write makes.
  const auto info = driver->configure({{"fifo_samples", 1u << 22}}, s.cfg.setup.sample_rate_hz);
  if (!info || driver->activate() != DriverCode::kOk) {
    skip(state, "null driver refused: " + (info ? driver->last_error() : info.error().message()));
    return;
  }
  engine::Renderer r(s.cfg.setup, *snap, s.block);
  r.command({engine::Command::Kind::kStart, {}});
  OutputBlock block;
  for (int i = 0; i < 1000000 && r.state() != engine::State::kScanning; ++i)
    r.render(s.block, &block);
  if (r.state() != engine::State::kScanning) {
    skip(state,
         std::string("the engine never reached scanning; state ") + engine::state_name(r.state()));
    return;
  }
  std::uint64_t samples = 0;
  for (auto _ : state) {
    samples += r.render(s.block, &block);
    benchmark::DoNotOptimize(driver->write(block));
  }
  driver->deactivate();
  state.counters["items"] = static_cast<double>(s.block);
  state.counters["rendered"] = static_cast<double>(samples);
}

// The daemon's default: no stage timing (engine.stage_timing = false).
void BM_EngineRenderNull(benchmark::State& state) {
  render_null(state, false);
}
BENCHMARK(BM_EngineRenderNull);

// The same with engine.stage_timing = true: two clock reads a stage every block.
void BM_EngineRenderNullStageTiming(benchmark::State& state) {
  render_null(state, true);
}
BENCHMARK(BM_EngineRenderNullStageTiming);

// Baseline: the HCE of both axes alone over the same blocks of targets (a 2 Hz triangle on X,
// a slow ramp on Y, 90 % of the range), i.e. the share of the pipeline that is compensation.
void BM_HceTwoAxes(benchmark::State& state) {
  const Setup s = daemon_default();
  std::vector<HceAxis> axes;
  for (int a = 0; a < 2; ++a) {
    auto loop = Loop::make(s.settings.loops[a]);
    auto axis = loop ? HceAxis::make(*loop, s.settings.hce[a]) : Result<HceAxis>(loop.error());
    if (!axis) {
      skip(state, "loop refused: " + axis.error().message());
      return;
    }
    axes.push_back(*axis);
    axes.back().reset(-1.0);
  }
  const double fs = s.cfg.setup.sample_rate_hz, by = s.settings.loops[0].by;
  const std::size_t frame = static_cast<std::size_t>(fs / 2.0) * 64;
  std::vector<double> tx(frame), ty(frame), dx(s.block), dy(s.block);
  for (std::size_t i = 0; i < frame; ++i) {
    const double ph = static_cast<double>(i % static_cast<std::size_t>(fs / 2.0)) / (fs / 2.0);
    tx[i] = 0.9 * by * (ph < 0.5 ? 4 * ph - 1 : 3 - 4 * ph);
    ty[i] = 0.9 * by * (2.0 * static_cast<double>(i) / static_cast<double>(frame) - 1.0);
  }
  std::size_t at = 0;
  for (auto _ : state) {
    if (at + s.block > frame) at = 0;
    axes[0].drive_block({tx.data() + at, s.block}, dx);
    axes[1].drive_block({ty.data() + at, s.block}, dy);
    benchmark::DoNotOptimize(dx.data());
    benchmark::DoNotOptimize(dy.data());
    at += s.block;
  }
  state.counters["items"] = static_cast<double>(s.block);
}
BENCHMARK(BM_HceTwoAxes);

// The range check (engine::frame_range) of the daemon's default settings with a changed frame.
void range_check(benchmark::State& state, bool render, ScanMode mode, int pixels, int lines,
                 int turns) {
  Setup s = daemon_default();
  s.settings.trajectory.mode = mode;
  s.settings.trajectory.frame.pixels_per_line = pixels;
  s.settings.trajectory.frame.lines = lines;
  s.settings.trajectory.spiral_turns = turns;
  const auto snap = engine::make_snapshot(s.settings, s.cfg.setup, s.cfg.hard_limits);
  if (!snap) {
    skip(state, "snapshot refused: " + snap.error().message());
    return;
  }
  std::uint64_t work = 0;
  for (auto _ : state) {
    const engine::RangeCheck r =
        render ? engine::frame_range_render(*snap, {}) : engine::frame_range(*snap, {});
    work = r.work;
    benchmark::DoNotOptimize(r.max_V[0]);
  }
  state.counters["work"] = static_cast<double>(work);
  state.counters["frame_samples"] = static_cast<double>(snap->trajectory.frame_samples());
}

void BM_RangeCheckRaster512(benchmark::State& state) {
  range_check(state, false, ScanMode::kRaster, 512, 512, 0);
}
BENCHMARK(BM_RangeCheckRaster512);

void BM_RangeCheckSpiral65536(benchmark::State& state) {
  range_check(state, false, ScanMode::kSpiral, 128, 128, 65536);
}
BENCHMARK(BM_RangeCheckSpiral65536);

// Baseline: the full render of a small frame (16 × 16 at 2 Hz, 2 × 450 000 samples).
void BM_RangeRenderRaster16(benchmark::State& state) {
  range_check(state, true, ScanMode::kRaster, 16, 16, 0);
}
BENCHMARK(BM_RangeRenderRaster16);

}  // namespace

int main(int argc, char** argv) {
  return spmscan::bench::run_and_report(
      argc, argv,
      {{"engine render into the null driver, one core (100 kHz, 1 ms blocks)",
        "BM_EngineRenderNull", "BM_HceTwoAxes", "Msamples/s", true},
       {"engine render into the null driver with engine.stage_timing on, vs off",
        "BM_EngineRenderNullStageTiming", "BM_EngineRenderNull", "Msamples/s", true},
       {"range check of a 512 × 512 raster at 2 Hz (26 M samples a frame), vs the full render "
        "of a 16 × 16 frame",
        "BM_RangeCheckRaster512", "BM_RangeRenderRaster16", "ns/check"},
       {"range check of a 65536-turn spiral (1.6 G samples a frame), vs the full render of a "
        "16 × 16 frame",
        "BM_RangeCheckSpiral65536", "BM_RangeRenderRaster16", "ns/check"}});
}
