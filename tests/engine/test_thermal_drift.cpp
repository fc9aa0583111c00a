// test_thermal_drift.cpp: the self-heating estimate fed from the engine's own drive becomes the
// thermal drift component (issue 12 §6), off by default, and limited by the DriftLimiter.
#include <gtest/gtest.h>

#include <iostream>

#include "engine/thermal_stage.hpp"
#include "sim_scan.hpp"

namespace spmscan::engine_test {
namespace {

const engine::Snapshot* keep(engine::Renderer&) {
  return nullptr;
}

// A scanner that heats visibly within a few frames: 1 mJ per V·nm of loop, 50 K/W, τ = 1 s,
// β = 1e-5/K over 10 mm: Δl = 100 nm per K.
ThermalConfig hot() {
  ThermalConfig c;
  for (ThermalAxisConfig* a : {&c.x, &c.y}) {
    a->joule_per_v_nm = 1e-6;
    a->resistance_k_per_w = 50.0;
    a->time_constant_s = 1.0;
    a->beta_per_k = 1e-5;
    a->length_m = 0.01;
  }
  return c;
}

TEST(ThermalDrift, OffByDefaultTheComponentStaysZero) {
  const SimScan s = run_sim_scan(sim_snapshot(sim_settings()), sim_piezo({}), 2, keep);
  EXPECT_EQ(s.status.drift.components.thermal.x, 0.0);
  EXPECT_EQ(s.status.drift.components.thermal.y, 0.0);
}

TEST(ThermalDrift, TheDrivesLoopLossHeatsAndTheOffsetOpposesTheExpansion) {
  engine::Settings st = sim_settings();
  st.thermal = hot();
  const engine::Snapshot snap = sim_snapshot(st);
  ASSERT_TRUE(snap.thermal.has_value());
  const SimScan s = run_sim_scan(snap, sim_piezo({}), 3, keep);
  const AxisNm th = s.status.drift.components.thermal;
  std::cout << "thermal component after 3 frames: " << th.x << ", " << th.y << " nm\n";
  // Expansion towards +axis (direction +1, β > 0): the window moves towards −axis.
  EXPECT_LT(th.x, 0.0);
  EXPECT_LT(th.y, 0.0);
  // The fast axis (X) runs a loop every line, the slow one (Y) one a frame: X heats more.
  EXPECT_LT(th.x, th.y);
  // Limited: the applied offset keeps the window inside the loop's range.
  EXPECT_GE(s.status.drift.applied.x, snap.drift_limiter.offset_min().x);
}

// The stage alone: a closed rectangular loop of known area, one frame a second.
TEST(ThermalDrift, FrameLossIsTheClosedLoopsArea) {
  auto m = ThermalModel::make(hot());
  ASSERT_TRUE(m.ok());
  engine::ThermalStage t;
  t.take(m.value());
  // x: 0 → 2 V, h: 0 → 3 nm around a rectangle (∮ x dh = 2·3 = 6 V·nm), twice.
  const double xs[] = {0, 2, 2, 0, 0, 2, 2, 0, 0};
  const double hs[] = {0, 0, 3, 3, 0, 0, 3, 3, 0};
  RasterTag tags[9];
  for (auto& g : tags)
    g = RasterTag{0, kNoPixel, 0};
  tags[0].flags = tags[4].flags = tags[8].flags = RasterFlag::kFrameStart;
  t.scan_block({std::span<const double>{xs}, std::span<const double>{xs}},
               {std::span<const double>{hs}, std::span<const double>{hs}}, tags, 1.0);
  EXPECT_NEAR(t.frame_loss_v_nm()[0], 6.0, 1e-12);
  t.step(1.0);
  EXPECT_LT(t.offset().x, 0.0);
  t.idle();
  EXPECT_EQ(t.frame_loss_v_nm()[0], 0.0);
}

}  // namespace
}  // namespace spmscan::engine_test
