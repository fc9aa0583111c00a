// test_faults.cpp: fault injection end to end — a real spmscand whose driver fails or stalls,
// whose process is starved, whose state directory cannot be written; each fault visible in
// status.get and the log with its reason. (SIGTERM mid-scan: test_park.cpp.)
#include <signal.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>

#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

class FaultTest : public DaemonTest {
 protected:
  /// The tests' config on the null driver with these "inject" options (null: no injection).
  json null_config(const json& inject = nullptr) const {
    json c = config();
    c["driver"] = {{"name", "null"}, {"options", json::object()}};
    if (!inject.is_null()) c["driver"]["options"]["inject"] = inject;
    return c;
  }
  /// A small, quick frame, so that the scan is soon under way.
  void small_frame() {
    ASSERT_FALSE(ok("scan.frame.set", {{"size_x_nm", 800},
                                       {"size_y_nm", 800},
                                       {"pixels_per_line", 32},
                                       {"lines", 16},
                                       {"line_rate_hz", 5}})
                     .is_null());
  }
  /// Waits for a latched fault; the status then.
  json wait_fault(std::chrono::milliseconds timeout) {
    return wait_status([](const json& s) { return s.value("state", "") == "fault"; }, timeout,
                       "a latched fault");
  }
  /// Waits until every output is parked.
  json wait_parked(std::chrono::milliseconds timeout) {
    return wait_status(
        [](const json& s) {
          return s.contains("outputs") && s["outputs"].value("parked", false) &&
                 !s["outputs"].value("amplifier_enable", true);
        },
        timeout, "outputs parked");
  }
  /// True once the log holds `text`, waiting up to `timeout` (the daemon logs from its timer).
  bool log_says(const std::string& text, std::chrono::milliseconds timeout = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    do {
      if (stderr_text().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(50ms);
    } while (std::chrono::steady_clock::now() < deadline);
    return false;
  }
};

TEST_F(FaultTest, ADriverWriteThatFailsLatchesADriverErrorAndTheOutputsPark) {
  // At 10 ms periods the 400th write comes about 4 s after start: mid-scan.
  ASSERT_TRUE(start(null_config({{"fail_write_at", 400}})));
  small_frame();
  ASSERT_FALSE(scan_frames(1, 30s).is_null()) << "the scan never got under way";
  const json f = wait_fault(30s);
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(f["fault"].value("latched", false), true);
  EXPECT_EQ(f["fault"].value("text", ""), "driver error");
  const json p = wait_parked(10s);
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p.value("state", ""), "fault") << "the fault stays latched";
  for (const char* c : {"x_V", "y_V", "z_V"})
    EXPECT_EQ(number(p, std::string("/outputs/") + c, 1e9), 0.0) << c;
  EXPECT_TRUE(log_says("fault latched: driver error"));
  EXPECT_TRUE(log_says("write 400 failed by injection"));
  // The fault clears once parked, and the next scan runs (the failure was one write).
  EXPECT_FALSE(ok("fault.reset").is_null());
  EXPECT_FALSE(wait_state("idle", 5s).is_null());
}

TEST_F(FaultTest, AStalledDriverWriteStarvesTheRtLoopIntoOverrunsAndAnUnderrunFault) {
  // The 400th write sleeps 1.5 s: beyond the fixture's underrun_fault_s (1 s) and its 300 ms
  // lead, so the output runs dry while it moves.
  ASSERT_TRUE(start(null_config({{"stall_write_at", 400}, {"stall_s", 1.5}})));
  small_frame();
  ASSERT_FALSE(scan_frames(1, 30s).is_null()) << "the scan never got under way";
  const json f = wait_fault(30s);
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(f["fault"].value("text", ""), "output underrun");
  EXPECT_GE(number(f, "/overruns"), 100.0) << "1.5 s of 10 ms periods were skipped";
  EXPECT_GE(number(f, "/underrun_samples"), kSampleRateHz * 1.0);
  ASSERT_FALSE(wait_parked(10s).is_null());
  EXPECT_TRUE(log_says("fault latched: output underrun"));
  EXPECT_TRUE(log_says("RT period overrun(s)"));
}

TEST_F(FaultTest, AStoppedProcessStarvesTheRtLoopIntoOverrunsAndAnUnderrunFault) {
  ASSERT_TRUE(start(null_config()));
  small_frame();
  ASSERT_FALSE(scan_frames(1, 30s).is_null()) << "the scan never got under way";
  ASSERT_EQ(kill(daemon_.pid(), SIGSTOP), 0);
  std::this_thread::sleep_for(1500ms);  // the whole process, RT thread included
  ASSERT_EQ(kill(daemon_.pid(), SIGCONT), 0);
  const json f = wait_fault(10s);
  ASSERT_FALSE(f.is_null());
  EXPECT_EQ(f["fault"].value("text", ""), "output underrun");
  EXPECT_GE(number(f, "/overruns"), 100.0);
  ASSERT_FALSE(wait_parked(10s).is_null());
  EXPECT_TRUE(log_says("fault latched: output underrun"));
  EXPECT_TRUE(log_says("RT period overrun(s)"));
}

TEST_F(FaultTest, AnUnwritableStateDirectoryMakesTheSetterSaySaveErrorWithTheChangeInForce) {
  ASSERT_TRUE(start(null_config()));
  // Works for root too: the state directory is replaced by a regular file, so the save
  // cannot create its temp file (ENOTDIR) nor the directory (EEXIST).
  fs::remove_all(state_dir());
  std::ofstream(state_dir()) << "not a directory\n";
  const json before = ok("status.get");
  const json r = ok("scan.frame.set", {{"pixels_per_line", 40}});
  ASSERT_FALSE(r.is_null());
  ASSERT_TRUE(r.contains("save_error")) << r.dump();
  std::cout << "save_error: " << r["save_error"] << "\n";
  EXPECT_NE(r["save_error"].get<std::string>().find(state_dir().string()), std::string::npos);
  EXPECT_EQ(number(ok("scan.frame.get"), "/pixels_per_line"), 40.0) << "the change is in force";
  const json after = wait_status(
      [&](const json& s) {
        return number(s, "/settings_version") == number(r, "/settings_version");
      },
      5s, "the new settings in use");
  ASSERT_FALSE(after.is_null());
  EXPECT_EQ(after.value("state", ""), "idle");
  EXPECT_EQ(after["fault"].value("latched", true), false) << "a failed save is no fault";
  // The log line of a failed save comes with helper h5's change (not on this branch).
}

TEST_F(FaultTest, AFullStateFileSystemMakesTheSetterSaySaveErrorAndTheDaemonLives) {
  // "Full" as the kernel says it to a process: RLIMIT_FSIZE (systemd LimitFSIZE=), set on the
  // running daemon below the size of the tunables file that a 6000-knot drift table makes, but
  // far above the log's. A write beyond it fails with EFBIG — and raises SIGXFSZ, whose
  // default action kills the process with the outputs live: the daemon must ignore it. The
  // test process leaves SIGXFSZ at its default, so the daemon inherits that.
  ASSERT_EQ(signal(SIGXFSZ, SIG_DFL), SIG_DFL);
  ASSERT_TRUE(start(null_config()));
  const rlimit lim{256 * 1024, 256 * 1024};
  ASSERT_EQ(prlimit(daemon_.pid(), RLIMIT_FSIZE, &lim, nullptr), 0) << std::strerror(errno);
  json table = json::array();
  for (int k = 0; k < 6000; ++k)
    table.push_back({{"t_s", k * 0.5}, {"x_nm", (k % 7) * 0.25}, {"y_nm", -(k % 5) * 0.25}});
  const json r = ok("drift.set", {{"table", table}});
  ASSERT_FALSE(r.is_null()) << "no reply: the daemon " << (daemon_.running() ? "lives" : "died");
  ASSERT_TRUE(r.contains("save_error")) << r.dump().substr(0, 400);
  std::cout << "save_error: " << r["save_error"] << "\n";
  EXPECT_NE(r["save_error"].get<std::string>().find("too large"), std::string::npos);
  EXPECT_EQ(ok("drift.get")["table"].size(), 6000u) << "the change is in force";
  EXPECT_TRUE(daemon_.running());
  const json s = ok("status.get");
  EXPECT_EQ(s.value("state", ""), "idle");
  EXPECT_EQ(s["fault"].value("latched", true), false);
}

}  // namespace
}  // namespace spmscan::e2e
