// test_creep_feedforward.cpp: the creep feed-forward in the RT path, judged on the sim driver's
// creeping piezo by its true displacement, and its state through the correction and states.
#include <gtest/gtest.h>

#include <iostream>

#include "sim_scan.hpp"

namespace spmscan::engine_test {
namespace {

const engine::Snapshot* keep(engine::Renderer&) {
  return nullptr;
}

// The sim's creep (creep: true) without the feed-forward leaves the creep of the move to
// saturation and of every line in the image; the log law of the compensator (γ = 0.015/decade,
// t0 = 0.1 s, the sim's nominal creep), run through the correction and the scan, takes most of
// it out. Frame 2 of the offset window, RMS of |true − target|.
TEST(CreepFeedForward, ReducesTheResidualOnACreepingSimByAFactor) {
  const PiezoConfig piezo = sim_piezo({{"creep", true}});
  engine::Settings off = sim_settings();
  engine::Settings on = off;
  on.creep = {engine::CreepSettings{}, engine::CreepSettings{}};
  const SimScan a = run_sim_scan(sim_snapshot(off), piezo, 2, keep);
  const SimScan b = run_sim_scan(sim_snapshot(on), piezo, 2, keep);
  ASSERT_EQ(a.rms_nm.size(), 2u);
  ASSERT_EQ(b.rms_nm.size(), 2u);
  std::cout << "frame 2 RMS: creep feed-forward off " << a.rms_nm[1] << " nm, on " << b.rms_nm[1]
            << " nm (window 477 nm)\n";
  EXPECT_LT(b.rms_nm[1], a.rms_nm[1] / 1.6);  // measured 54.8 → 30.6 nm (1.79×)
  EXPECT_NE(b.status.creep_nm[0], 0.0);
  EXPECT_EQ(a.status.creep_nm[0], 0.0);
}

// Without creep in the sim or the profile, the stage is a pass-through: the same drive bit for
// bit as before it existed is not checkable here, but the residual must be the hysteresis one.
TEST(CreepFeedForward, OffIsAPassThrough) {
  const PiezoConfig piezo = sim_piezo(nlohmann::json::object());
  const SimScan a = run_sim_scan(sim_snapshot(sim_settings()), piezo, 1, keep);
  ASSERT_EQ(a.rms_nm.size(), 1u);
  EXPECT_EQ(a.status.creep_nm[1], 0.0);
  EXPECT_EQ(a.status.creep_held_samples, 0u);
}

}  // namespace
}  // namespace spmscan::engine_test
