// test_frame_geometry.cpp: rotation, centre offset and drift velocity land on the simulated piezo
// where they were asked.
#include <iostream>
#include <numbers>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"
#include "model/units.hpp"

namespace spmscan::e2e {
namespace {

using FrameGeometryTest = DaemonTest;

// Reads the record once the daemon has stopped; the complete frames in it.
std::vector<FrameSpan> recorded_frames(const fs::path& path, RecordLog* log) {
  std::string error;
  EXPECT_TRUE(read_record_log(path, log, &error)) << error;
  return complete_frames(log->records);
}

// A 3:1 window rotated by 30° about an offset centre: the true image-sample cloud's mean is the
// centre and its major axis (the fast axis, three times the slow one's spread) the rotation.
// The bounds allow the compensation error (≤ 1 % of the window, test_scan_accuracy) in the
// worst case of all of it along one direction.
TEST_F(FrameGeometryTest, RotationAndCentreOffsetLandWhereAsked) {
  ASSERT_TRUE(start());
  const double angle_deg = 30, cx = 150, cy = -100, sx = 1200, sy = 400;
  ASSERT_FALSE(ok("scan.frame.set", {{"centre_x_nm", cx},
                                     {"centre_y_nm", cy},
                                     {"size_x_nm", sx},
                                     {"size_y_nm", sy},
                                     {"angle_deg", angle_deg},
                                     {"pixels_per_line", 64},
                                     {"lines", 12},
                                     {"line_rate_hz", 3},
                                     {"overscan", 0.05}})
                   .is_null());
  ASSERT_FALSE(scan_frames(1, 40s).is_null());
  ASSERT_EQ(stop(), 0);

  RecordLog log;
  const auto frames = recorded_frames(record_path(), &log);
  ASSERT_FALSE(frames.empty());
  const Cloud c = image_cloud(log.records, frames.front(), kSampleRateHz);
  std::cout << "centre (" << c.centre_x << ", " << c.centre_y << ") nm, major axis "
            << c.major_rad / kRadPerDeg << "°, spreads " << c.sd_major << " / " << c.sd_minor
            << " nm\n";
  EXPECT_NEAR(c.centre_x, cx, 0.01 * sx);
  EXPECT_NEAR(c.centre_y, cy, 0.01 * sx);
  EXPECT_NEAR(axis_angle_diff(c.major_rad, angle_deg * kRadPerDeg), 0.0, 1.0 * kRadPerDeg);
  // A uniform line of length L has a spread of L/√12: the cloud has the window's size too.
  EXPECT_NEAR(c.sd_major, sx / std::sqrt(12.0), 0.02 * sx);
  EXPECT_NEAR(c.sd_minor, sy / std::sqrt(12.0), 0.02 * sx);
}

// A drift velocity moves the window at that rate: the centres of consecutive frames lie on a
// line whose slope is the velocity. Frame centres average out the compensation error (it
// repeats frame after frame), so 5 % of the rate is ample.
TEST_F(FrameGeometryTest, DriftVelocityShiftsTheWindowAtTheSetRate) {
  ASSERT_TRUE(start());
  const double vx = 40, vy = -25;  // nm/s
  ASSERT_FALSE(ok("scan.frame.set", {{"size_x_nm", 600},
                                     {"size_y_nm", 600},
                                     {"pixels_per_line", 32},
                                     {"lines", 8},
                                     {"line_rate_hz", 5},
                                     {"overscan", 0.05}})
                   .is_null());
  // The user's velocity alone: the sensor's estimate (on by default with the sim's sensor)
  // would add its own correction as the window moves over the loop (its HCE error changes).
  ASSERT_FALSE(
      ok("drift.set", {{"velocity_nm_s", {{"x", vx}, {"y", vy}}}, {"sensor", {{"enabled", false}}}})
          .is_null());
  ASSERT_FALSE(scan_frames(5, 60s).is_null());
  ASSERT_EQ(stop(), 0);

  RecordLog log;
  const auto frames = recorded_frames(record_path(), &log);
  ASSERT_GE(frames.size(), 4u);
  // Least-squares slope of the centres over the frames' mean times.
  double st = 0, sx = 0, sy = 0, stt = 0, stx = 0, sty = 0;
  const double n = static_cast<double>(frames.size());
  for (const auto& f : frames) {
    const Cloud c = image_cloud(log.records, f, kSampleRateHz);
    st += c.mean_t_s;
    sx += c.centre_x;
    sy += c.centre_y;
    stt += c.mean_t_s * c.mean_t_s;
    stx += c.mean_t_s * c.centre_x;
    sty += c.mean_t_s * c.centre_y;
  }
  const double det = n * stt - st * st;
  const double slope_x = (n * stx - st * sx) / det, slope_y = (n * sty - st * sy) / det;
  std::cout << frames.size() << " frames, centre velocity (" << slope_x << ", " << slope_y
            << ") nm/s, asked (" << vx << ", " << vy << ")\n";
  EXPECT_NEAR(slope_x, vx, 0.05 * std::abs(vx));
  EXPECT_NEAR(slope_y, vy, 0.05 * std::abs(vy));
}

}  // namespace
}  // namespace spmscan::e2e
