// test_park.cpp: SIGTERM in the middle of a scan ramps every output to park within the slew limit,
// then spmscand exits 0.
#include <cmath>
#include <iostream>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"

namespace spmscan::e2e {
namespace {

using ParkTest = DaemonTest;

TEST_F(ParkTest, SigtermMidScanParksWithinTheSlewLimitAndExitsZero) {
  // A slew limit low enough that the park from ~250 V takes hundreds of samples, high enough
  // for a 2 Hz line (a 1.1 × 1400 nm stroke in 0.25 s needs ≈ 1.5 kV/s).
  constexpr double kSlew = 20e3, kPark[3] = {5.0, -5.0, 0.0};
  json cfg = config();
  const char* axes[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c)
    cfg["limits"][axes[c]] = {{"min_V", c < 2 ? -300 : -10},
                              {"max_V", c < 2 ? 300 : 10},
                              {"slew_V_per_s", kSlew},
                              {"park_V", kPark[c]}};
  ASSERT_TRUE(start(cfg));
  ASSERT_FALSE(ok("scan.frame.set", {{"size_x_nm", 1400},
                                     {"size_y_nm", 1400},
                                     {"pixels_per_line", 64},
                                     {"lines", 32},
                                     {"line_rate_hz", 2},
                                     {"overscan", 0.05}})
                   .is_null());
  ASSERT_FALSE(ok("scan.start").is_null());
  // Well into the frame, far from the park values.
  const json scanning = wait_status(
      [](const json& s) {
        return s.value("state", "") == "scanning" && number(s, "/scan/progress") > 0.2;
      },
      40s, "scanning at 20 % of the frame");
  ASSERT_FALSE(scanning.is_null());
  ASSERT_EQ(stop(), 0) << "exit status after SIGTERM";

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  const auto& r = log.records;
  ASSERT_GT(r.size(), 2u);
  ASSERT_TRUE(contiguous(r, 0, r.size())) << "the record has a gap";
  // No step of any output beyond slew/sample_rate, over the whole run (park included); the
  // bound allows the rounding of one subtraction.
  const double max_step = kSlew / kSampleRateHz;
  double worst[3] = {};
  std::size_t last_image = 0;
  for (std::size_t i = 1; i < r.size(); ++i) {
    const double d[3] = {r[i].x_V - r[i - 1].x_V, r[i].y_V - r[i - 1].y_V, r[i].z_V - r[i - 1].z_V};
    for (int c = 0; c < 3; ++c)
      worst[c] = std::max(worst[c], std::abs(d[c]));
    if (r[i].flags & RasterFlag::kImage) last_image = i;
  }
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(worst[c], max_step * (1 + 1e-9)) << axes[c] << " stepped beyond the slew limit";
  // The scan ran until the signal: the ramp starts far from park and ends on it.
  ASSERT_GT(last_image, 0u);
  const Record& from = r[last_image];
  const Record& end = r.back();
  const double travel = std::max(std::abs(from.x_V - kPark[0]), std::abs(from.y_V - kPark[1]));
  std::cout << "park from (" << from.x_V << ", " << from.y_V << ") V over "
            << r.size() - 1 - last_image << " samples; worst steps " << worst[0] << ", " << worst[1]
            << ", " << worst[2] << " V (limit " << max_step << ")\n";
  EXPECT_GT(travel, 20.0) << "SIGTERM did not land mid-scan";
  EXPECT_GE(static_cast<double>(r.size() - 1 - last_image), travel / max_step - 1.0)
      << "reached park faster than the slew limit allows";
  EXPECT_NEAR(end.x_V, kPark[0], 1e-9);
  EXPECT_NEAR(end.y_V, kPark[1], 1e-9);
  EXPECT_NEAR(end.z_V, kPark[2], 1e-9);
  EXPECT_EQ(end.enable, 0) << "amplifier enable still on at exit";
}

}  // namespace
}  // namespace spmscan::e2e
