// test_sensor_drift.cpp: the sensor's drift estimate — a drifting plant measured once a frame
// through noise and a repeatable error; the limited correction holds the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scan/sensor_drift.hpp"

namespace spmscan {
namespace {

// A plant whose position drifts at v (nm/s) with a repeatable error R at the measured point:
// error = R + drift(t) + correction(t) (+ noise). Frames of `period` s; returns the residual
// drift + correction at each frame's measurement.
struct Plant {
  AxisNm repeatable{7.0, -3.0};
  AxisNm v{0.05, -0.03};
  double noise_nm = 0.0;
  std::mt19937 rng{5};

  SensorFrameError measure(const SensorDriftState& s, double t) {
    std::normal_distribution<double> n(0.0, noise_nm);
    const AxisNm c = sensor_drift_offset(s, t);
    const double nx = noise_nm > 0 ? n(rng) : 0.0, ny = noise_nm > 0 ? n(rng) : 0.0;
    return {{repeatable.x + v.x * t + c.x + nx, repeatable.y + v.y * t + c.y + ny}, t};
  }
  AxisNm residual(const SensorDriftState& s, double t) const {
    const AxisNm c = sensor_drift_offset(s, t);
    return {v.x * t + c.x, v.y * t + c.y};
  }
};

// Runs `frames` frames of `period` seconds, measured 0.1 period into each frame; returns the
// state after the last frame end.
SensorDriftState run(Plant& p, const SensorDriftConfig& c, int frames, double period,
                     SensorDriftState s = {}) {
  for (int k = 0; k < frames; ++k) {
    const double t0 = k * period;
    const SensorFrameError m = p.measure(s, t0 + 0.1 * period);
    s = sensor_drift_update(s, c, m, t0 + period);
  }
  return s;
}

TEST(SensorDrift, ConstantDriftIsCancelledAndTheResidualStopsGrowing) {
  Plant p;
  const SensorDriftConfig c;
  const double period = 6.0;
  SensorDriftState s = run(p, c, 12, period);
  EXPECT_EQ(s.frames, 12u);
  EXPECT_NEAR(s.velocity_nm_s.x, -0.05, 1e-3);
  EXPECT_NEAR(s.velocity_nm_s.y, 0.03, 1e-3);
  // The residual against the first frame's (the reference) stays put, where uncorrected it
  // grows 0.05 nm/s × 72 s = 3.6 nm.
  const AxisNm r0{p.v.x * 0.1 * period, p.v.y * 0.1 * period};
  const AxisNm r = p.residual(s, 12 * period + 0.1 * period);
  EXPECT_NEAR(r.x, r0.x, 0.05);
  EXPECT_NEAR(r.y, r0.y, 0.05);
}

TEST(SensorDrift, NoiseIsAveragedAndTheVelocityStaysNearTheTruth) {
  Plant p;
  p.noise_nm = 0.05;
  SensorDriftState s = run(p, {}, 40, 6.0);
  EXPECT_NEAR(s.velocity_nm_s.x, -0.05, 0.015);
  EXPECT_NEAR(s.velocity_nm_s.y, 0.03, 0.015);
}

TEST(SensorDrift, StepAndVelocityAreLimited) {
  Plant p;
  p.v = {5.0, 0.0};  // far faster than allowed
  SensorDriftConfig c;
  c.max_step_nm = 0.5;
  c.max_velocity_nm_s = 0.2;
  SensorDriftState prev{};
  SensorDriftState s{};
  for (int k = 0; k < 10; ++k) {
    prev = s;
    const double t0 = k * 1.0;
    s = sensor_drift_update(s, c, p.measure(s, t0 + 0.1), t0 + 1.0);
    EXPECT_LE(std::abs(s.velocity_nm_s.x), 0.2 + 1e-12);
    const double before = sensor_drift_offset(prev, t0 + 1.0).x;
    EXPECT_LE(std::abs(s.offset_nm.x - before), 0.5 + 1e-12) << "frame " << k;
  }
  EXPECT_NEAR(s.velocity_nm_s.x, -0.2, 1e-12);
}

TEST(SensorDrift, AnOutlierFrameIsRejectedAndChangesNothing) {
  Plant p;
  SensorDriftState s = run(p, {}, 5, 6.0);
  SensorFrameError m = p.measure(s, 30.6);
  m.error_nm.x += 100.0;  // a crash, a glitch: not drift
  const SensorDriftState r = sensor_drift_update(s, {}, m, 36.0);
  EXPECT_EQ(r.rejected, 1u);
  EXPECT_EQ(r.frames, s.frames);
  EXPECT_EQ(sensor_drift_offset(r, 40.0), sensor_drift_offset(s, 40.0));
}

TEST(SensorDrift, RepeatedOutliersBecomeTheNewReference) {
  Plant p;
  SensorDriftState s = run(p, {}, 5, 6.0);
  p.repeatable.x += 100.0;  // the memory state changed for good
  for (int k = 5; k < 5 + SensorDriftConfig::kRejectsToRereference; ++k)
    s = sensor_drift_update(s, {}, p.measure(s, k * 6.0 + 0.6), (k + 1) * 6.0);
  EXPECT_EQ(s.rejected, static_cast<std::uint32_t>(SensorDriftConfig::kRejectsToRereference - 1));
  EXPECT_TRUE(s.referenced);
  EXPECT_NEAR(s.ref_nm.x, p.measure(s, s.last_t_s).error_nm.x, 1.0);
}

// After a freeze (new geometry) the next frame is the reference, continuous with the offset:
// no step; the velocity carries on.
TEST(SensorDrift, FreezeKeepsTheOffsetAndItsVelocity) {
  Plant p;
  SensorDriftState s = run(p, {}, 6, 6.0);
  const SensorDriftState f = sensor_drift_freeze(s);
  EXPECT_FALSE(f.referenced);
  EXPECT_EQ(f.velocity_nm_s, s.velocity_nm_s);
  p.repeatable = {-40.0, 25.0};  // a different frame: another repeatable error
  const SensorDriftState n = sensor_drift_update(f, {}, p.measure(f, 36.6), 42.0);
  EXPECT_TRUE(n.referenced);
  EXPECT_NEAR(sensor_drift_offset(n, 42.0).x, sensor_drift_offset(f, 42.0).x, 1e-12);
  EXPECT_NEAR(sensor_drift_offset(n, 42.0).y, sensor_drift_offset(f, 42.0).y, 1e-12);
}

TEST(SensorDrift, BoundsNameTheField) {
  SensorDriftConfig c;
  c.max_step_nm = -1;
  auto r = sensor_drift_check(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "max_step_nm");
  c = {};
  c.max_velocity_nm_s = SensorDriftConfig::kMaxVelocityNmS * 2;
  r = sensor_drift_check(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "max_velocity_nm_s");
  c.max_velocity_nm_s = NAN;
  EXPECT_FALSE(sensor_drift_check(c));
  EXPECT_TRUE(sensor_drift_check({}));
}

}  // namespace
}  // namespace spmscan
