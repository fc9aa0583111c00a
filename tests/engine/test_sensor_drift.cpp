// test_sensor_drift.cpp: the drift the sim's position sensor sees between frames becomes the
// sensor drift component in the RT path, and the true residual stops growing from frame to
// frame (issue 12 §6); off, or without a sensor, the component stays 0.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "sim_scan.hpp"

namespace spmscan::engine_test {
namespace {

struct DriftScan {
  std::vector<AxisNm> mean_nm;  ///< per complete frame: mean true − intended on image samples
  engine::Status status{};
};

// The renderer on two sim axes, the sim's sensor fed back as input rows (columns 0, 1) after
// every block when `sensor` is set. Intended = target − the applied drift offset (no user
// drift here): what the scan wants the tip at.
DriftScan run(const engine::Snapshot& snap, const PiezoConfig& piezo, int frames, bool sensor) {
  engine::EngineSetup setup;
  setup.sample_rate_hz = kSimRate;
  engine::Renderer r(setup, snap, 10);
  SimPiezo px = SimPiezo::make(piezo).value(), py = SimPiezo::make(piezo).value();
  px.reset(0);
  py.reset(0);
  EXPECT_TRUE(r.command({engine::Command::Kind::kStart, {}}));
  DriftScan out;
  double sx = 0, sy = 0;
  std::size_t count = 0;
  std::uint64_t frame = 0, sample = 0;
  std::uint64_t tags[10];
  double rows[20];
  while (r.status().frame < static_cast<std::uint64_t>(frames) && sample < 1u << 27) {
    OutputBlock b;
    const std::size_t n = r.render(10, &b);
    const AxisNm off = r.status().drift.applied;
    for (std::size_t i = 0; i < n; ++i) {
      const double ex = px.step(b.volts[0][i]) - (b.target_x_nm[i] - off.x);
      const double ey = py.step(b.volts[1][i]) - (b.target_y_nm[i] - off.y);
      tags[i] = b.first_sample + i;
      rows[2 * i] = px.sensor();
      rows[2 * i + 1] = py.sensor();
      if (b.tags[i].flags & RasterFlag::kImage) {
        sx += ex;
        sy += ey;
        ++count;
      }
    }
    if (sensor) r.sensor_rows({tags, n}, {rows, 2 * n}, 2, 0, 1);
    sample += n;
    if (r.status().frame != frame) {
      frame = r.status().frame;
      out.mean_nm.push_back(count ? AxisNm{sx / count, sy / count} : AxisNm{});
      sx = sy = 0;
      count = 0;
    }
    if (r.state() == engine::State::kFault) {
      ADD_FAILURE() << "fault";
      break;
    }
  }
  out.status = r.status();
  return out;
}

PiezoConfig drifting() {
  return sim_piezo({{"drift", true}});
}

// The growth of the mean residual from frame `from` to frame `to` (nm, the larger axis).
double growth(const DriftScan& s, std::size_t from, std::size_t to) {
  const AxisNm a = s.mean_nm.at(from - 1), b = s.mean_nm.at(to - 1);
  return std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
}

TEST(SensorDrift, TheSensorsDriftEstimateStopsTheResidualGrowing) {
  engine::Settings st = sim_settings();
  const engine::Snapshot snap = sim_snapshot(st);
  const DriftScan off = run(snap, drifting(), 10, false);
  const DriftScan on = run(snap, drifting(), 10, true);
  ASSERT_EQ(on.mean_nm.size(), 10u);
  std::cout << "mean residual growth frame 4 → 10: no sensor " << growth(off, 4, 10)
            << " nm, sensor " << growth(on, 4, 10) << " nm; component "
            << on.status.drift.components.sensor.x << ", " << on.status.drift.components.sensor.y
            << " nm; velocity " << on.status.drift.sensor.velocity_nm_s.x << " nm/s\n";
  for (std::size_t k = 0; k < on.mean_nm.size(); ++k)
    std::cout << "frame " << k + 1 << ": off " << off.mean_nm[k].x << ", " << off.mean_nm[k].y
              << "  on " << on.mean_nm[k].x << ", " << on.mean_nm[k].y << " nm\n";
  // The estimate needs two frames after the first (frames 1, after the approach, and 2 are
  // the two memory states); from frame 4 on it holds the residual. The step the frame mean
  // makes at frame 4 is the HCE's: any moving drift offset (a user velocity alike) changes the
  // X memory's turning points line by line and its mean error with them, once.
  EXPECT_GT(growth(off, 4, 10), 1.0);  // 0.05 nm/s × 6 frames × 4.5 s = 1.35 nm
  EXPECT_LT(growth(on, 4, 10), 0.25 * growth(off, 4, 10));
  EXPECT_TRUE(on.status.drift.sensor.on);
  EXPECT_GE(on.status.drift.sensor.frames, 8u);
  EXPECT_NEAR(on.status.drift.sensor.velocity_nm_s.x, -0.05, 0.02);
  EXPECT_LT(on.status.drift.components.sensor.x, -2.0);
  EXPECT_FALSE(off.status.drift.sensor.on);  // no sensor rows: nothing attached
  EXPECT_EQ(off.status.drift.components.sensor.x, 0.0);
}

TEST(SensorDrift, DisabledTheComponentStaysZero) {
  engine::Settings st = sim_settings();
  st.drift_sensor.enabled = false;
  const DriftScan s = run(sim_snapshot(st), drifting(), 4, true);
  EXPECT_FALSE(s.status.drift.sensor.on);
  EXPECT_EQ(s.status.drift.components.sensor.x, 0.0);
  EXPECT_EQ(s.status.drift.components.sensor.y, 0.0);
}

TEST(SensorDrift, BoundsAreCheckedInTheSnapshot) {
  engine::Settings st = sim_settings();
  st.drift_sensor.max_velocity_nm_s = -1;
  engine::EngineSetup setup;
  setup.sample_rate_hz = kSimRate;
  auto snap = engine::make_snapshot(st, setup, st.limits);
  ASSERT_FALSE(snap);
  EXPECT_EQ(snap.error().field, "drift.sensor.max_velocity_nm_s");
}

}  // namespace
}  // namespace spmscan::engine_test
