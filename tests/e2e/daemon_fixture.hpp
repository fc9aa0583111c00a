// daemon_fixture.hpp: a GoogleTest fixture that runs spmscand on the sim driver in a temp
// directory.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon_process.hpp"
#include "rpc_client.hpp"

namespace spmscan::e2e {

using nlohmann::json;
using namespace std::chrono_literals;

/// The sample rate of the tests' daemon: a fifth of the embedded default keeps the sim piezo
/// (and the record file) cheap while a 2–5 Hz line still has thousands of samples.
inline constexpr double kSampleRateHz = 20e3;

/// A fresh directory with runtime/ and state/ per test, the daemon started in it, a client on
/// its socket, and the daemon stopped (SIGTERM, then SIGKILL) at teardown. A failing test
/// prints the daemon's stderr.
class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/spmscand-e2e-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    fs::create_directory(runtime_dir());
    fs::create_directory(state_dir());
  }

  void TearDown() override {
    if (daemon_.running()) {
      bool killed = false;
      const int code = daemon_.stop(SIGTERM, 15s, &killed);
      EXPECT_FALSE(killed) << "spmscand ignored SIGTERM for 15 s";
      EXPECT_EQ(code, 0) << "spmscand's exit status after SIGTERM";
    }
    if (HasFailure()) dump_stderr();
    if (!getenv("SPMSCAN_E2E_KEEP")) fs::remove_all(dir_);
  }

  fs::path runtime_dir() const { return dir_ / "runtime"; }
  fs::path state_dir() const { return dir_ / "state"; }
  fs::path socket_path() const { return runtime_dir() / "spmscand.sock"; }
  fs::path record_path() const { return dir_ / "sim.rec"; }
  fs::path config_path() const { return dir_ / "spmscand.json"; }
  fs::path stderr_path() const { return dir_ / "stderr.txt"; }

  /// The tests' configuration: the shipped config/spmscand.json with the sim driver recording
  /// every sample into record_path(), at kSampleRateHz. This shared VM stalls a thread for up
  /// to ~160 ms at times (measured), so the tests wake every 10 ms and keep 300 ms of samples
  /// ahead: they judge the physics, not the latency (bench/ measures that).
  json config() const {
    std::ifstream in(SPMSCAND_CONFIG);
    json c = json::parse(in, nullptr, false);
    if (c.is_discarded()) {
      ADD_FAILURE() << SPMSCAND_CONFIG << " is not JSON";
      return json::object();
    }
    c["engine"]["sample_rate_hz"] = kSampleRateHz;
    c["engine"]["period_s"] = 0.01;
    c["engine"]["lead_periods"] = 30;
    c["engine"]["underrun_fault_s"] = 1.0;
    c["driver"] = {{"name", "sim"}, {"options", {{"record_path", record_path().string()}}}};
    c["api"]["socket_path"] = socket_path().string();
    return c;
  }

  /// The environment of a systemd service whose directories are this test's.
  std::vector<std::string> service_env() const {
    return {"RUNTIME_DIRECTORY=" + runtime_dir().string(),
            "STATE_DIRECTORY=" + state_dir().string()};
  }

  /// Spawns spmscand with `args` (and service_env() plus `env`); stderr goes to stderr_path().
  bool spawn(const std::vector<std::string>& args, std::vector<std::string> env = {}) {
    const auto base = service_env();
    env.insert(env.begin(), base.begin(), base.end());
    if (!daemon_.spawn(SPMSCAND, args, env, dir_ / "stdout.txt", stderr_path())) {
      ADD_FAILURE() << daemon_.error();
      return false;
    }
    return true;
  }

  /// Writes `cfg` and starts the daemon on it, waits for its socket and connects client_.
  bool start(const json& cfg, std::vector<std::string> env = {}) {
    std::ofstream(config_path()) << cfg.dump(2);
    return spawn({"--config", config_path().string()}, std::move(env)) && connect();
  }
  bool start() { return start(config()); }  ///< start(config())

  /// Connects client_ once the daemon's socket accepts, or fails after 15 s or when the
  /// daemon exits first.
  bool connect(const fs::path& socket) {
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!daemon_.running()) {
        ADD_FAILURE() << "spmscand exited with " << daemon_.exit_code().value_or(-1)
                      << " before listening";
        return false;
      }
      if (client_.connect(socket.string())) return true;
      std::this_thread::sleep_for(20ms);
    }
    ADD_FAILURE() << "no socket at " << socket << " after 15 s: " << client_.error();
    return false;
  }
  bool connect() { return connect(socket_path()); }  ///< connect(socket_path())

  /// SIGTERM, wait up to 15 s (then SIGKILL); the exit code.
  int stop() {
    client_.close();
    bool killed = false;
    const int code = daemon_.stop(SIGTERM, 15s, &killed);
    EXPECT_FALSE(killed) << "spmscand ignored SIGTERM for 15 s";
    return code;
  }

  /// The "result" of a call; a test failure (and null) when the daemon answers with an error.
  json ok(const std::string& method, const json& params = nullptr) {
    const json r = client_.call(method, params);
    if (!r.is_object() || !r.contains("result")) {
      ADD_FAILURE() << method << " " << params.dump() << " → "
                    << (r.is_null() ? client_.error() : r.dump());
      return nullptr;
    }
    return r["result"];
  }

  /// The error object of a call that must be refused; a test failure when it succeeded.
  json refused(const std::string& method, const json& params) {
    const json r = client_.call(method, params);
    if (!r.is_object() || !r.contains("error")) {
      ADD_FAILURE() << method << " " << params.dump()
                    << " was not refused: " << (r.is_null() ? client_.error() : r.dump());
      return json::object();
    }
    return r["error"];
  }

  /// The number at a JSON pointer of `j` ("/scan/frame"), or `fallback` when there is none.
  static double number(const json& j, const std::string& pointer, double fallback = -1.0) {
    const json::json_pointer p(pointer);
    return j.contains(p) && j[p].is_number() ? j[p].get<double>() : fallback;
  }

  /// Polls status.get every 20 ms until `done(status)`, for at most `timeout`; the last status.
  json wait_status(const std::function<bool(const json&)>& done, std::chrono::milliseconds timeout,
                   const std::string& what) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    json s;
    while (std::chrono::steady_clock::now() < deadline) {
      s = client_.call("status.get");
      if (s.contains("result") && done(s["result"])) return s["result"];
      std::this_thread::sleep_for(20ms);
    }
    ADD_FAILURE() << "timed out waiting for " << what << "; last status " << s.dump();
    return nullptr;
  }

  /// Waits until `frames` frames are complete since scan.start.
  json wait_frames(std::uint64_t frames, std::chrono::milliseconds timeout) {
    return wait_status(
        [&](const json& s) { return number(s, "/scan/frame") >= static_cast<double>(frames); },
        timeout, std::to_string(frames) + " frames");
  }
  /// scan.start, then waits until the engine has taken it (the correction or approach began:
  /// until then status still holds the previous scan's frame count) and `frames` frames are done.
  json scan_frames(std::uint64_t frames, std::chrono::milliseconds timeout) {
    if (ok("scan.start").is_null()) return nullptr;
    const json begun = wait_status(
        [](const json& s) {
          const std::string st = s.value("state", "");
          return st == "correcting" || st == "approach" ||
                 (st == "scanning" && number(s, "/scan/frame") == 0.0);
        },
        timeout, "scan.start taken");
    return begun.is_null() ? begun : wait_frames(frames, timeout);
  }
  /// Waits until the engine's state is `state` ("idle", "scanning", …).
  json wait_state(const std::string& state, std::chrono::milliseconds timeout) {
    return wait_status([&](const json& s) { return s.value("state", "") == state; }, timeout,
                       "state " + state);
  }

  /// The daemon's stderr so far.
  std::string stderr_text() const {
    std::ifstream in(stderr_path(), std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void dump_stderr() const {
    std::cerr << "---- spmscand stderr (" << stderr_path() << ") ----\n"
              << stderr_text() << "---- end of spmscand stderr ----\n";
  }

  fs::path dir_;
  DaemonProcess daemon_;
  RpcClient client_;
};

}  // namespace spmscan::e2e
