// test_modbus_fixture.hpp: a real pymodbus server (tests/drivers/modbus_server.py, Debian
// python3-pymodbus) started with /usr/bin/python3 on a free loopback port or a socat pty pair,
// its datastore dumped on request — the independent reader of what the Modbus driver wrote.
#pragma once

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace spmscan::modbus_test {

inline const char* kPython = "/usr/bin/python3";
inline std::string server_script() {
  return std::string(SPMSCAN_SOURCE_DIR) + "/tests/drivers/modbus_server.py";
}

/// True when Debian's pymodbus (and pyserial's asyncio) import.
inline bool have_pymodbus() {
  return std::system("/usr/bin/python3 -c 'import pymodbus.server' >/dev/null 2>&1") == 0;
}

/// Skips outside CI, fails under CI=true: the Modbus tests must run in CI.
#define SPMSCAN_REQUIRE_PYMODBUS()                                                  \
  do {                                                                              \
    if (!::spmscan::modbus_test::have_pymodbus()) {                                 \
      const char* ci = std::getenv("CI");                                           \
      if (ci != nullptr && std::string(ci) == "true")                               \
        FAIL() << "python3-pymodbus is missing (scripts/bootstrap.sh installs it)"; \
      GTEST_SKIP() << "python3-pymodbus is missing";                                \
    }                                                                               \
  } while (0)

/// A loopback TCP port nobody listens on now.
inline int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

inline pid_t spawn(const std::vector<std::string>& argv, const std::string& stderr_path = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!stderr_path.empty()) {
      FILE* f = std::freopen(stderr_path.c_str(), "w", stderr);
      (void)f;
    }
    std::vector<char*> a;
    for (const auto& s : argv)
      a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid;
}

inline bool wait_for(const std::function<bool()>& pred, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

/// One pymodbus server process: TCP on a free loopback port, or RTU on a serial device.
class Server {
 public:
  /// extra: more arguments ("--registers", "256", "--preset", "0", "123", …).
  explicit Server(std::vector<std::string> extra = {}, std::string rtu_device = {})
      : extra_(std::move(extra)), rtu_(std::move(rtu_device)) {
    dir_ = std::filesystem::temp_directory_path() /
           ("spmscan_modbus_" + std::to_string(::getpid()) + "_" + std::to_string(++count()));
    std::filesystem::create_directories(dir_);
    port_ = rtu_.empty() ? free_port() : 0;
  }
  ~Server() {
    stop();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  /// Starts the process and waits until it listens; false when it did not.
  bool start() {
    const std::string ready = (dir_ / "ready").string();
    std::filesystem::remove(ready);
    std::vector<std::string> argv = {kPython,     server_script(), "--dump",
                                     dump_path(), "--ready",       ready};
    if (rtu_.empty()) {
      argv.insert(argv.end(), {"--tcp", std::to_string(port_)});
    } else {
      argv.insert(argv.end(), {"--rtu", rtu_});
    }
    argv.insert(argv.end(), extra_.begin(), extra_.end());
    pid_ = spawn(argv, (dir_ / "server.log").string());
    return wait_for([&] { return std::filesystem::exists(ready) || !alive(); }) && alive();
  }
  bool alive() {
    if (pid_ <= 0) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }
  /// SIGKILL: the link drops as when a module loses power or the cable is pulled.
  void kill() { signal_and_reap(SIGKILL); }
  void stop() { signal_and_reap(SIGTERM); }

  /// The datastore now: {"holding": [...], "input": [...], "writes": [[address, [words]], …]}.
  nlohmann::json dump() {
    std::filesystem::remove(dump_path());
    ::kill(pid_, SIGUSR1);
    if (!wait_for([&] { return std::filesystem::exists(dump_path()); })) return nullptr;
    std::ifstream in(dump_path());
    return nlohmann::json::parse(in);
  }
  int port() const { return port_; }
  /// The arguments of the next start() (a restart on the same port or device).
  void set_extra(std::vector<std::string> extra) { extra_ = std::move(extra); }
  std::string log() const {
    std::ifstream in(dir_ / "server.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  static int& count() {
    static int n = 0;
    return n;
  }
  std::string dump_path() const { return (dir_ / "dump.json").string(); }
  void signal_and_reap(int sig) {
    if (pid_ <= 0) return;
    ::kill(pid_, sig);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
  }

  std::vector<std::string> extra_;
  std::string rtu_;
  std::filesystem::path dir_;
  int port_ = 0;
  pid_t pid_ = -1;
};

/// A pseudo-terminal pair from `socat -d -d pty,raw,echo=0 pty,raw,echo=0`.
class PtyPair {
 public:
  PtyPair() {
    log_ = std::filesystem::temp_directory_path() /
           ("spmscan_socat_" + std::to_string(::getpid()) + ".log");
    pid_ = spawn({"/usr/bin/socat", "-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"}, log_.string());
    wait_for([&] {
      std::ifstream in(log_);
      std::string line;
      names_.clear();
      const std::regex re("PTY is (/dev/pts/[0-9]+)");
      while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, re)) names_.push_back(m[1]);
      }
      return names_.size() == 2;
    });
  }
  ~PtyPair() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
    std::error_code ec;
    std::filesystem::remove(log_, ec);
  }
  bool ok() const { return names_.size() == 2; }
  const std::string& a() const { return names_[0]; }
  const std::string& b() const { return names_[1]; }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::vector<std::string> names_;
};

}  // namespace spmscan::modbus_test
