// test_crash_restart.cpp: SIGKILL mid-scan, then a new spmscand on the same state directory —
// it reports the unclean stop and the last outputs (status.get and the log), starts from those
// outputs (the sim's piezo too) and ramps them to park within the slew limit; a clean stop is
// reported as clean; a corrupt output page is refused with a warning and the daemon runs.
#include <cmath>
#include <iostream>

#include "daemon_fixture.hpp"
#include "record_log.hpp"

namespace spmscan::e2e {
namespace {

class CrashRestartTest : public DaemonTest {
 protected:
  static constexpr double kSlew = 5e3;  // V/s: a ramp from ~100 V takes ~400 samples

  json crash_config(const fs::path& record) const {
    json cfg = config();
    for (const char* axis : {"x", "y"})
      cfg["limits"][axis] = {
          {"min_V", -300}, {"max_V", 300}, {"slew_V_per_s", kSlew}, {"park_V", 0}};
    cfg["limits"]["z"] = {{"min_V", -10}, {"max_V", 10}, {"slew_V_per_s", kSlew}, {"park_V", 0}};
    cfg["driver"]["options"]["record_path"] = record.string();
    return cfg;
  }

  /// Starts a scan of a large frame and waits until an output is > 40 V away from park.
  json scan_far_from_park() {
    if (ok("scan.frame.set", {{"size_x_nm", 1400},
                              {"size_y_nm", 1400},
                              {"pixels_per_line", 64},
                              {"lines", 32},
                              {"line_rate_hz", 2},
                              {"overscan", 0.05}})
            .is_null())
      return nullptr;
    if (ok("scan.start").is_null()) return nullptr;
    return wait_status(
        [](const json& s) {
          return s.value("state", "") == "scanning" &&
                 std::max(std::abs(number(s, "/outputs/x_V", 0)),
                          std::abs(number(s, "/outputs/y_V", 0))) > 40.0;
        },
        60s, "an output 40 V from park");
  }

  static double out(const json& s, const char* axis) {
    return number(s, std::string("/outputs/") + axis + "_V", std::nan(""));
  }
};

TEST_F(CrashRestartTest, SigkillMidScanIsReportedAndTheRestartRampsFromTheLastOutputs) {
  ASSERT_TRUE(start(crash_config(dir_ / "run1.rec")));
  ASSERT_FALSE(scan_far_from_park().is_null());
  // Held mid-scan (amplifier on, outputs away from park), so the status is the last output.
  ASSERT_FALSE(ok("scan.pause").is_null());
  const json held = wait_state("paused", 10s);
  ASSERT_FALSE(held.is_null());
  const json last = ok("status.get");
  ASSERT_TRUE(last["outputs"]["amplifier_enable"].get<bool>());
  const pid_t old_pid = daemon_.pid();
  client_.close();
  EXPECT_EQ(daemon_.stop(SIGKILL, 5s), 128 + SIGKILL);

  ASSERT_TRUE(start(crash_config(dir_ / "run2.rec")));
  const json s = ok("status.get");
  ASSERT_TRUE(s.contains("last_run") && s["last_run"].is_object()) << s.dump();
  const json& lr = s["last_run"];
  EXPECT_TRUE(lr["valid"].get<bool>());
  EXPECT_FALSE(lr["clean"].get<bool>()) << "the SIGKILL was reported as a clean stop";
  EXPECT_EQ(lr["pid"].get<std::int64_t>(), old_pid);
  EXPECT_EQ(lr["state"], "paused");
  EXPECT_TRUE(lr["same_boot"].get<bool>());
  EXPECT_TRUE(lr["outputs"]["amplifier_enable"].get<bool>());
  EXPECT_FALSE(lr["outputs"]["parked"].get<bool>());
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_NEAR(number(lr, std::string("/outputs/") + axis + "_V"), out(last, axis), 1e-9) << axis;
    EXPECT_NEAR(number(lr, std::string("/resumed_from/") + axis + "_V"), out(last, axis), 1e-9)
        << axis;
  }
  EXPECT_NE(stderr_text().find("did not stop cleanly"), std::string::npos);
  EXPECT_NE(stderr_text().find("starting from the last outputs"), std::string::npos);
  ASSERT_FALSE(wait_status(
                   [](const json& st) {
                     return st.value("state", "") == "idle" && st["outputs"]["parked"].get<bool>();
                   },
                   10s, "parked")
                   .is_null());
  ASSERT_EQ(stop(), 0);

  // The new run's first outputs are the old ones (not 0 V), ramped to park within the slew.
  RecordLog log;
  std::string error;
  ASSERT_TRUE(read_record_log(dir_ / "run2.rec", &log, &error)) << error;
  const auto& r = log.records;
  ASSERT_GT(r.size(), 10u);
  const double step = kSlew / kSampleRateHz;
  const double from[3] = {out(last, "x"), out(last, "y"), out(last, "z")};
  const double first[3] = {r[0].x_V, r[0].y_V, r[0].z_V};
  double worst = 0;
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(std::abs(first[c] - from[c]), step * (1 + 1e-9)) << "channel " << c << " jumped";
  for (std::size_t i = 1; i < r.size(); ++i) {
    worst = std::max({worst, std::abs(r[i].x_V - r[i - 1].x_V), std::abs(r[i].y_V - r[i - 1].y_V),
                      std::abs(r[i].z_V - r[i - 1].z_V)});
  }
  EXPECT_LE(worst, step * (1 + 1e-9));
  EXPECT_EQ(r.back().x_V, 0.0);
  EXPECT_EQ(r.back().y_V, 0.0);
  const double travel = std::max(std::abs(from[0]), std::abs(from[1]));
  EXPECT_GT(travel, 40.0);
  EXPECT_GE(static_cast<double>(r.size()), travel / step - 1.0);
  // The sim's piezo started where the voltage had left it: displaced the way the volts point.
  const double far = std::abs(from[0]) > std::abs(from[1]) ? from[0] : from[1];
  const double far_true = std::abs(from[0]) > std::abs(from[1]) ? r[0].true_x_nm : r[0].true_y_nm;
  EXPECT_GT(far_true * far, 0.0) << "true displacement " << far_true << " nm at " << far << " V";
  EXPECT_GT(std::abs(far_true), 50.0) << "the sim started from 0 V";
  std::cout << "restart from (" << from[0] << ", " << from[1] << ", " << from[2] << ") V, first "
            << "sample (" << first[0] << ", " << first[1] << ") V, true " << r[0].true_x_nm << ", "
            << r[0].true_y_nm << " nm; worst step " << worst << " V (limit " << step << "), "
            << r.size() << " samples to park\n";

  // After that clean stop the next start says so and starts at park.
  ASSERT_TRUE(start(crash_config(dir_ / "run3.rec")));
  const json s3 = ok("status.get");
  EXPECT_TRUE(s3["last_run"]["clean"].get<bool>()) << s3["last_run"].dump();
  EXPECT_TRUE(s3["last_run"]["resumed_from"].is_null());
  EXPECT_TRUE(s3["outputs"]["parked"].get<bool>());
  EXPECT_NE(stderr_text().find("last run stopped cleanly"), std::string::npos);
}

TEST_F(CrashRestartTest, SigkillWhileScanningRecordsTheMovingOutputs) {
  ASSERT_TRUE(start(crash_config(dir_ / "run1.rec")));
  const json before = scan_far_from_park();
  ASSERT_FALSE(before.is_null());
  const auto t0 = std::chrono::steady_clock::now();
  const json last = ok("status.get");
  client_.close();
  EXPECT_EQ(daemon_.stop(SIGKILL, 5s), 128 + SIGKILL);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  ASSERT_TRUE(start(crash_config(dir_ / "run2.rec")));
  const json lr = ok("status.get")["last_run"];
  ASSERT_TRUE(lr.is_object());
  EXPECT_FALSE(lr["clean"].get<bool>());
  EXPECT_EQ(lr["state"], "scanning");
  EXPECT_TRUE(lr["outputs"]["amplifier_enable"].get<bool>());
  // The page is at most the time from that status to the kill (plus one period) newer.
  const double bound = kSlew * (elapsed + 0.01) + 1e-9;
  for (const char* axis : {"x", "y"}) {
    EXPECT_LE(std::abs(number(lr, std::string("/outputs/") + axis + "_V") - out(last, axis)), bound)
        << axis;
  }
  EXPECT_NE(stderr_text().find("did not stop cleanly"), std::string::npos);
}

TEST_F(CrashRestartTest, ACorruptOutputPageIsRefusedWithAWarningAndTheDaemonRuns) {
  std::ofstream(state_dir() / "outputs.page") << std::string(4096, 'Z');
  ASSERT_TRUE(start(crash_config(dir_ / "run1.rec")));
  const json s = ok("status.get");
  ASSERT_TRUE(s["last_run"].is_object()) << s.dump();
  EXPECT_FALSE(s["last_run"]["valid"].get<bool>());
  EXPECT_NE(s["last_run"]["error"].get<std::string>().find("bad magic"), std::string::npos);
  EXPECT_EQ(s["state"], "idle");
  EXPECT_TRUE(s["outputs"]["parked"].get<bool>());
  EXPECT_NE(stderr_text().find("refused, ignored: bad magic"), std::string::npos);
  ASSERT_FALSE(scan_far_from_park().is_null()) << "the daemon does not scan";
}

}  // namespace
}  // namespace spmscan::e2e
