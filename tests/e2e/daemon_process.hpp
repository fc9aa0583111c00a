// daemon_process.hpp: one spmscand child process — posix_spawn with its own environment, wait,
// stop.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace spmscan::e2e {

namespace fs = std::filesystem;

/// Variables the daemon reads from systemd; the child gets only those a test sets.
inline bool is_service_variable(const std::string& entry) {
  for (const char* name :
       {"RUNTIME_DIRECTORY=", "STATE_DIRECTORY=", "CONFIGURATION_DIRECTORY=", "NOTIFY_SOCKET=",
        "WATCHDOG_USEC=", "WATCHDOG_PID=", "LISTEN_FDS=", "LISTEN_PID="})
    if (entry.rfind(name, 0) == 0) return true;
  return false;
}

/// A child process whose stdout and stderr go to files (a pipe could fill and stall it).
class DaemonProcess {
 public:
  DaemonProcess() = default;
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;
  ~DaemonProcess() {
    if (running()) stop(SIGKILL, std::chrono::seconds(5));
  }

  /// Starts `binary args…` with this process' environment less the service variables, plus
  /// `env` ("NAME=value"); false (with error()) when posix_spawn fails.
  bool spawn(const std::string& binary, const std::vector<std::string>& args,
             const std::vector<std::string>& env, const fs::path& out, const fs::path& err) {
    std::vector<std::string> argv_s{binary};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e)
      if (!is_service_variable(*e)) env_s.emplace_back(*e);
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<char*> argv, envp;
    for (auto& a : argv_s)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    for (auto& e : env_s)
      envp.push_back(e.data());
    envp.push_back(nullptr);

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, binary.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      error_ = "posix_spawn " + binary + ": " + std::strerror(rc);
      pid_ = -1;
      return false;
    }
    exit_code_.reset();
    return true;
  }

  /// True while the child has not exited (reaps it when it has).
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    if (r == pid_) exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return false;
  }

  /// The exit code once the child exited within `timeout` (128 + signal when killed).
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return exit_code_;
  }

  /// Sends `sig`, waits up to `timeout`, then SIGKILLs; returns the exit code and whether the
  /// SIGKILL was needed.
  int stop(int sig, std::chrono::milliseconds timeout, bool* killed = nullptr) {
    if (killed) *killed = false;
    if (!running()) return exit_code_.value_or(-1);
    ::kill(pid_, sig);
    if (const auto code = wait(timeout)) return *code;
    if (killed) *killed = true;
    ::kill(pid_, SIGKILL);
    return wait(std::chrono::seconds(10)).value_or(-1);
  }

  pid_t pid() const { return pid_; }                           ///< the child, −1 once reaped
  std::optional<int> exit_code() const { return exit_code_; }  ///< set once reaped
  const std::string& error() const { return error_; }          ///< why spawn() failed

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string error_;
};

}  // namespace spmscan::e2e
