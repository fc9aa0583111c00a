// test_access.cpp: access control end to end — TCP token login, the token file and bind rules,
// the socket directory, the privilege drop, and a failed tunable save in the log.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

constexpr const char* kToken = "e2e-token-0123456789abcdef0123456789";

/// A free loopback port (bound and released; a tiny race with other processes is tolerable).
unsigned short free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

class AccessTest : public DaemonTest {
 protected:
  fs::path token_path() const { return dir_ / "token"; }
  /// config() with TCP on 127.0.0.1:port_ and the token file written with `mode`.
  json tcp_config(mode_t mode = 0600) {
    std::ofstream(token_path()) << kToken << "\n";
    ::chmod(token_path().c_str(), mode);
    json c = config();
    c["api"]["tcp"] = {{"enabled", true},
                       {"address", "127.0.0.1"},
                       {"port", port_},
                       {"token_file", token_path().string()}};
    return c;
  }
  /// Runs `spmscand --check-config` on `cfg`; its exit code.
  int check_config(const json& cfg) {
    std::ofstream(config_path()) << cfg.dump(2);
    if (!spawn({"--config", config_path().string(), "--check-config"})) return -1;
    return daemon_.wait(15s).value_or(-1);
  }
  /// The Uid: line of /proc/<pid>/status (or of a task's, with `task`).
  std::string uid_line(const std::string& status_path) const {
    std::ifstream in(status_path);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("Uid:", 0) == 0) return line;
    return "";
  }
  unsigned short port_ = free_port();
};

// M1: with TCP on, nothing runs before auth.login — not emergency_stop, not limits.set; a
// wrong token is refused; the right one opens the connection.
TEST_F(AccessTest, TcpMethodsBeforeLoginAreRefusedAndDoNotRun) {
  ASSERT_TRUE(start(tcp_config()));
  const json limits_before = ok("limits.get");
  const json status_before = ok("status.get");
  ASSERT_TRUE(status_before.is_object());
  ASSERT_NE(status_before.value("state", ""), "fault");

  RpcClient tcp;
  ASSERT_TRUE(tcp.connect_tcp(port_)) << tcp.error();
  json r = tcp.call("emergency_stop");
  EXPECT_EQ(r["error"]["code"], -32010) << r;
  r = tcp.call("limits.set", {{"z", {{"max_V", 5}, {"min_V", -5}}}});
  EXPECT_EQ(r["error"]["code"], -32010) << r;
  r = tcp.call("status.get");
  EXPECT_EQ(r["error"]["code"], -32010) << r;
  EXPECT_EQ(ok("limits.get"), limits_before) << "limits.set before auth.login changed the limits";
  const json status_after = ok("status.get");
  EXPECT_EQ(status_after.value("state", ""), status_before.value("state", ""));
  EXPECT_EQ(status_after["fault"], status_before["fault"]) << "emergency_stop ran";

  r = tcp.call("auth.login", {{"token", "wrong-wrong-wrong-wrong"}});
  EXPECT_EQ(r["error"]["code"], -32011) << r;
  r = tcp.call("emergency_stop");
  EXPECT_EQ(r["error"]["code"], -32010) << r;
  EXPECT_EQ(ok("status.get").value("state", ""), status_before.value("state", ""));

  r = tcp.call("auth.login", {{"token", kToken}});
  EXPECT_EQ(r["result"]["authenticated"], true) << r;
  r = tcp.call("limits.set", {{"z", {{"max_V", 5}, {"min_V", -5}}}});
  EXPECT_TRUE(r.contains("result")) << r;
  r = tcp.call("emergency_stop");
  EXPECT_TRUE(r.contains("result")) << r;
  EXPECT_TRUE(wait_state("fault", 10s).is_object()) << "emergency_stop after auth.login runs";
  EXPECT_NE(ok("limits.get"), limits_before);
}

TEST_F(AccessTest, AGroupReadableTokenFileStopsTheStartNamingFileAndMode) {
  std::ofstream(config_path()) << tcp_config(0644).dump(2);
  ASSERT_TRUE(spawn({"--config", config_path().string()}));
  EXPECT_EQ(daemon_.wait(15s).value_or(-1), 2);
  const std::string err = stderr_text();
  EXPECT_NE(err.find(token_path().string()), std::string::npos) << err;
  EXPECT_NE(err.find("mode 0644"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(socket_path())) << "a refused config must not open the socket";
}

TEST_F(AccessTest, TcpWithoutATokenFileIsRefusedByCheckConfig) {
  json c = tcp_config();
  c["api"]["tcp"].erase("token_file");
  EXPECT_EQ(check_config(c), 2);
  EXPECT_NE(stderr_text().find("/api/tcp/token_file"), std::string::npos) << stderr_text();
}

TEST_F(AccessTest, ANonLoopbackBindNeedsAllowRemoteAndIsWarnedAbout) {
  json c = tcp_config();
  c["api"]["tcp"]["address"] = "0.0.0.0";
  EXPECT_EQ(check_config(c), 2);
  EXPECT_NE(stderr_text().find("/api/tcp/address"), std::string::npos) << stderr_text();
  EXPECT_NE(stderr_text().find("allow_remote"), std::string::npos) << stderr_text();
  c["api"]["tcp"]["allow_remote"] = true;
  EXPECT_EQ(check_config(c), 0) << stderr_text();
  ASSERT_TRUE(start(c));
  RpcClient tcp;
  ASSERT_TRUE(tcp.connect_tcp(port_)) << tcp.error();
  EXPECT_EQ(tcp.call("status.get")["error"]["code"], -32010);
  EXPECT_NE(stderr_text().find("not a loopback address"), std::string::npos) << stderr_text();
}

TEST_F(AccessTest, AHostNameIsNotABindAddress) {
  json c = tcp_config();
  c["api"]["tcp"]["address"] = "localhost";
  EXPECT_EQ(check_config(c), 2);
  EXPECT_NE(stderr_text().find("/api/tcp/address"), std::string::npos) << stderr_text();
}

TEST_F(AccessTest, ASocketDirectoryWritableByOthersStopsTheStart) {
  ASSERT_EQ(::chmod(runtime_dir().c_str(), 0777), 0);
  std::ofstream(config_path()) << config().dump(2);
  ASSERT_TRUE(spawn({"--config", config_path().string()}));
  EXPECT_NE(daemon_.wait(15s).value_or(0), 0);
  const std::string err = stderr_text();
  EXPECT_NE(err.find(runtime_dir().string()), std::string::npos) << err;
  EXPECT_NE(err.find("mode 0777"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(socket_path()));
}

// run_as_user: every thread of the daemon (the RT one too) ends up as that user, and the
// daemon still serves; the data directory is created 0750 and given to it.
TEST_F(AccessTest, RunAsUserDropsEveryThreadAfterTheStart) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to drop from";
  json c = config();
  c["run_as_user"] = "nobody";
  ASSERT_TRUE(start(c));
  ASSERT_TRUE(
      wait_status([](const json& s) { return s.contains("state"); }, 10s, "a status").is_object());
  const passwd* nobody = ::getpwnam("nobody");
  ASSERT_NE(nobody, nullptr);
  const std::string u = std::to_string(nobody->pw_uid);
  const std::string want = "Uid:\t" + u + "\t" + u + "\t" + u + "\t" + u;
  const std::string proc = "/proc/" + std::to_string(daemon_.pid());
  EXPECT_EQ(uid_line(proc + "/status"), want);
  int tasks = 0;
  for (const auto& t : fs::directory_iterator(proc + "/task")) {
    EXPECT_EQ(uid_line(t.path().string() + "/status"), want) << t.path();
    ++tasks;
  }
  EXPECT_GE(tasks, 2) << "the API and the RT thread";
  EXPECT_NE(stderr_text().find("privileges: running as nobody"), std::string::npos)
      << stderr_text();
  struct stat st {};
  ASSERT_EQ(::stat((state_dir() / "data").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0750u);
  EXPECT_EQ(st.st_uid, nobody->pw_uid);
}

TEST_F(AccessTest, AnUnknownRunAsUserIsRefusedNamingIt) {
  json c = config();
  c["run_as_user"] = "no-such-user-spmscan";
  EXPECT_EQ(check_config(c), 2);
  EXPECT_NE(stderr_text().find("no-such-user-spmscan"), std::string::npos) << stderr_text();
  EXPECT_NE(stderr_text().find("/run_as_user"), std::string::npos) << stderr_text();
}

// Low: a change in force but not saved is in the reply and in the log, with the path and the
// errno text. chmod does not stop root, so the state directory is replaced by a regular file
// once the daemon runs: every save then fails with ENOTDIR, as root too.
TEST_F(AccessTest, AFailedTunableSaveIsLoggedWithPathAndReason) {
  ASSERT_TRUE(start());
  fs::remove_all(state_dir());
  std::ofstream(state_dir()) << "not a directory\n";
  const json r = ok("scan.frame.set", {{"lines", 64}});
  ASSERT_TRUE(r.is_object());
  ASSERT_TRUE(r.contains("save_error")) << r;
  const std::string tmp = state_dir().string();  // the directory that cannot be made
  EXPECT_NE(r["save_error"].get<std::string>().find(tmp), std::string::npos) << r;
  std::string err;
  for (int i = 0; i < 200; ++i) {
    err = stderr_text();
    if (err.find("not saved") != std::string::npos) break;
    std::this_thread::sleep_for(20ms);
  }
  const std::size_t at = err.find("not saved");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string line =
      err.substr(err.rfind('\n', at) + 1, err.find('\n', at) - err.rfind('\n', at));
  EXPECT_NE(line.find("warn"), std::string::npos) << line;
  EXPECT_NE(line.find(tmp), std::string::npos) << line;
  EXPECT_NE(line.find(std::strerror(ENOTDIR)), std::string::npos) << line;
}

}  // namespace
}  // namespace spmscan::e2e
