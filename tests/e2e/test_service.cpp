// test_service.cpp: spmscand as a systemd service — notify protocol, config errors, no-argument
// start, and the unit file.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "daemon_fixture.hpp"
#include "notify_socket.hpp"

namespace spmscan::e2e {
namespace {

using ServiceTest = DaemonTest;

// Type=notify with WatchdogSec: READY=1 once the engine runs, WATCHDOG=1 while its heartbeat
// advances, STOPPING=1 when SIGTERM starts the park.
TEST_F(ServiceTest, NotifiesReadyWatchdogAndStopping) {
  NotifySocket notify((dir_ / "notify.sock").string());
  ASSERT_TRUE(notify.ok());
  // 200 ms: the daemon pings at half of it, so a few pings arrive within a second.
  ASSERT_TRUE(start(config(),
                    {"NOTIFY_SOCKET=" + (dir_ / "notify.sock").string(), "WATCHDOG_USEC=200000"}));
  std::vector<std::string> seen;
  ASSERT_TRUE(notify.await("READY=1", 15s, &seen)) << "seen: " << ::testing::PrintToString(seen);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), "WATCHDOG=1"), 0) << "WATCHDOG=1 before READY=1";
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(notify.await("WATCHDOG=1", 5s, &seen))
        << "ping " << i << "; seen: " << ::testing::PrintToString(seen);
  ASSERT_EQ(::kill(daemon_.pid(), SIGTERM), 0);
  EXPECT_TRUE(notify.await("STOPPING=1", 10s, &seen)) << ::testing::PrintToString(seen);
  EXPECT_EQ(daemon_.wait(15s).value_or(-1), 0);
}

// A config that fails validation: exit status 2 and the JSON path of the field on stderr.
TEST_F(ServiceTest, BadConfigExitsTwoNamingTheJsonPath) {
  struct Case {
    json config;
    std::string path;
  };
  json rate = config(), unknown = config(), driver = config();
  rate["engine"]["sample_rate_hz"] = 5e6;
  unknown["api"]["socket_paht"] = "/tmp/x.sock";
  driver["driver"]["name"] = "no-such-driver";
  for (const Case& c : {Case{rate, "/engine/sample_rate_hz"}, Case{unknown, "/api/socket_paht"},
                        Case{driver, "/driver/name"}}) {
    std::ofstream(config_path()) << c.config.dump();
    ASSERT_TRUE(spawn({"--config", config_path().string()}));
    EXPECT_EQ(daemon_.wait(15s).value_or(-1), 2) << c.path;
    EXPECT_NE(stderr_text().find(c.path), std::string::npos) << stderr_text();
  }
  // Not JSON at all: still 2, naming the file.
  std::ofstream(config_path()) << "{\"engine\": ";
  ASSERT_TRUE(spawn({"--config", config_path().string()}));
  EXPECT_EQ(daemon_.wait(15s).value_or(-1), 2);
  EXPECT_NE(stderr_text().find(config_path().string()), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(socket_path())) << "a refused config must not open the socket";
}

// No arguments: the embedded default, with the socket under $RUNTIME_DIRECTORY and the
// tunables under $STATE_DIRECTORY.
TEST_F(ServiceTest, RunsWithNoArgumentsUnderTheServiceDirectories) {
  ASSERT_TRUE(spawn({}));
  ASSERT_TRUE(connect());
  const json info = ok("server.info");
  ASSERT_TRUE(info.is_object());
  const json status = ok("status.get");
  ASSERT_TRUE(status.is_object());
  EXPECT_NE(status.value("state", ""), "fault") << status.dump();
  // A tunable set through the API lands in the state directory.
  ASSERT_FALSE(ok("scan.frame.set", {{"lines", 64}}).is_null());
  EXPECT_TRUE(fs::exists(state_dir() / "tunables.json"));
  EXPECT_EQ(stop(), 0);
  EXPECT_FALSE(fs::exists(socket_path())) << "the socket file outlived the daemon";
}

// The unit file systemd would load: `systemd-analyze verify` must accept it without a warning
// (unknown keys and bad values are only warnings, so its output must be empty too).
TEST_F(ServiceTest, SystemdAnalyzeVerifiesTheUnit) {
  if (std::system("command -v systemd-analyze >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  std::ifstream in(SPMSCAND_UNIT);
  ASSERT_TRUE(in) << SPMSCAND_UNIT;
  // The installed path does not exist in a build tree: point ExecStart at the built binary.
  std::string text;
  bool replaced = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ExecStart=", 0) == 0) {
      const auto args = line.find(' ');
      line = std::string("ExecStart=") + SPMSCAND +
             (args == std::string::npos ? std::string() : line.substr(args));
      replaced = true;
    }
    text += line + "\n";
  }
  ASSERT_TRUE(replaced) << "no ExecStart= in " << SPMSCAND_UNIT;
  std::ofstream(dir_ / "spmscand.service") << text;
  const std::string cmd = "systemd-analyze verify " + (dir_ / "spmscand.service").string() + " > " +
                          (dir_ / "verify.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream out(dir_ / "verify.txt");
  const std::string report{std::istreambuf_iterator<char>(out), {}};
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << report;
  EXPECT_EQ(report, "") << "systemd-analyze warned";
}

}  // namespace
}  // namespace spmscan::e2e
