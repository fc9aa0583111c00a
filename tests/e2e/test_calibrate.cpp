// test_calibrate.cpp: calibrate.run through spmscand on the sim driver — the run identifies from
// the sensor, saves a profile, and a scan compensated with it follows the intended lines (judged
// by the sim's TRUE displacement) better than the uncompensated drive.
#include <iostream>

#include "daemon_fixture.hpp"
#include "frame_geometry.hpp"

namespace spmscan::e2e {
namespace {

using CalibrateTest = DaemonTest;

// Short options: about 25 s of drive for both axes at the sim's real-time rate.
const json kOptions = {{"settle_cycles", 1},
                       {"recorded_cycles", 1},
                       {"minor_turns", 4},
                       {"hold_s", 0.5},
                       {"rest_s", 0.3}};

// The true-position residual of the first complete frame after sample `from` (before `to`).
double frame_rms(const RecordLog& log, const FrameModel& m, std::uint64_t from, std::uint64_t to) {
  for (const auto& f : complete_frames(log.records)) {
    if (log.records[f.begin].sample <= from || log.records[f.end - 1].sample >= to) continue;
    EXPECT_TRUE(contiguous(log.records, f.begin, f.end));
    const Intended in = intended(m, log.records, f);
    EXPECT_EQ(in.tag_mismatches, 0u);
    return rms_image_error(log.records, f, in);
  }
  ADD_FAILURE() << "no complete frame between samples " << from << " and " << to;
  return -1.0;
}

TEST_F(CalibrateTest, ARunSavesAProfileThatCompensatesTheTruePositionBetterThanTheLinearDrive) {
  ASSERT_TRUE(start());
  const json started = ok("calibrate.run", {{"profile", "cal"}, {"options", kOptions}});
  ASSERT_TRUE(started.is_object());
  EXPECT_EQ(started["started"], true);
  std::cout << "calibrate.run → " << started.dump() << "\n";
  // The control path answers during the run; the status shows its progress.
  const json during = wait_status(
      [](const json& s) { return s.value("state", "") == "calibrating"; }, 20s, "calibrating");
  ASSERT_TRUE(during.is_object());
  EXPECT_EQ(during["calibration"]["state"], "running");
  json s;
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  while (std::chrono::steady_clock::now() < deadline) {
    s = ok("calibrate.status");
    const std::string st = s.value("state", "");
    if (st != "running" && st != "identifying") break;
    std::this_thread::sleep_for(200ms);
  }
  ASSERT_EQ(s.value("state", ""), "done") << s.dump(2);
  std::cout << "calibrate.status → " << s.dump() << "\n";
  for (const char* axis : {"x", "y"}) {
    EXPECT_LT(s["result"][axis]["mean_rel_percent"].get<double>(), 5.0) << axis;
    EXPECT_GT(s["result"][axis]["predicted_residual_percent"].get<double>(), 0.0) << axis;
  }
  ASSERT_TRUE(wait_state("idle", 20s).is_object());

  const json frame{{"centre_x_nm", 0},  {"centre_y_nm", 0},  {"size_x_nm", 1400},
                   {"size_y_nm", 1400}, {"angle_deg", 0},    {"pixels_per_line", 64},
                   {"lines", 12},       {"line_rate_hz", 2}, {"backward_speed_ratio", 1},
                   {"overscan", 0.05}};
  ASSERT_FALSE(ok("scan.frame.set", frame).is_null());
  const json applied = ok("scan.frame.get");
  ASSERT_FALSE(ok("model.profiles", {{"action", "select"}, {"name", "cal"}}).is_null());
  std::uint64_t marks[3] = {};
  marks[0] = static_cast<std::uint64_t>(number(ok("status.get"), "/samples"));
  ASSERT_FALSE(scan_frames(1, 60s).is_null());
  ASSERT_FALSE(ok("scan.stop").is_null());
  marks[1] = static_cast<std::uint64_t>(number(wait_state("idle", 20s), "/samples"));
  // The default profile with the HCE off: the linear drive.
  ASSERT_FALSE(ok("model.profiles", {{"action", "select"}, {"name", "default"}}).is_null());
  ASSERT_FALSE(ok("model.set", {{"hce_enabled", false}}).is_null());
  ASSERT_FALSE(wait_status([](const json& st) { return number(st, "/hce/blend") == 0.0; }, 20s,
                           "HCE cross-faded off")
                   .is_null());
  ASSERT_FALSE(scan_frames(1, 60s).is_null());
  ASSERT_EQ(stop(), 0);
  marks[2] = UINT64_MAX;

  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(record_path(), &log, &error)) << error;
  ASSERT_TRUE(log.header.flags & record_format::kHasTruePosition);
  const FrameModel m = frame_model(applied, kSampleRateHz);
  const double cal = frame_rms(log, m, marks[0], marks[1]);
  const double off = frame_rms(log, m, marks[1], marks[2]);
  const double size = m.window.size_x_nm;
  std::cout << "calibrated profile: RMS " << cal << " nm (" << 100 * cal / size
            << " % of the window); HCE off: " << off << " nm (" << 100 * off / size << " %)\n";
  EXPECT_GT(cal, 0.0);
  EXPECT_LT(cal, off);
}

TEST_F(CalibrateTest, CancelEndsThePlayParksAndSavesNothing) {
  ASSERT_TRUE(start());
  ASSERT_TRUE(ok("calibrate.run", {{"profile", "cal"}}).is_object());
  ASSERT_TRUE(wait_status([](const json& s) { return s.value("state", "") == "calibrating"; }, 20s,
                          "calibrating")
                  .is_object());
  EXPECT_EQ(ok("calibrate.cancel")["cancelled"], true);
  ASSERT_TRUE(wait_state("idle", 20s).is_object());
  json s;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  do {
    s = ok("calibrate.status");
    std::this_thread::sleep_for(50ms);
  } while (s.value("state", "") == "running" && std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(s["state"], "cancelled") << s.dump();
  const json list = ok("model.profiles", {{"action", "list"}});
  for (const json& p : list["profiles"])
    EXPECT_NE(p["name"], "cal");
}

}  // namespace
}  // namespace spmscan::e2e
