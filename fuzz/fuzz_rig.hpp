// fuzz_rig.hpp: the daemon's API on a real engine (null driver, embedded default config) behind a
// real rpc::Server, for the fuzz targets — the tests' service rig without GoogleTest or sockets.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "api/methods.hpp"
#include "api/persistence.hpp"
#include "config/config.hpp"
#include "drivers/driver.hpp"
#include "engine/engine.hpp"
#include "harness.hpp"
#include "rpc/server.hpp"

namespace spmscan::fuzz {

/// A scratch directory on tmpfs (/dev/shm, else /tmp), one per process, removed at exit.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string tmpl = std::filesystem::exists("/dev/shm") ? "/dev/shm/spmscan-fuzz-XXXXXX"
                                                           : "/tmp/spmscan-fuzz-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) harness_failure("cannot create " + tmpl);
    static std::string keep = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return tmpl;
  }();
  return dir;
}

/// The embedded default config on the null driver, state in `state_dir`, no RT privileges, an
/// 8-line default frame.
/// The embedded default is parsed once per process (a copy per rig).
inline config::DaemonConfig rig_config(const std::string& state_dir) {
  static const config::DaemonConfig embedded = [] {
    auto c = config::load("");
    if (!c) harness_failure("embedded default config refused: " + c.error().message());
    return c.value();
  }();
  config::DaemonConfig cfg = embedded;
  cfg.driver = "null";
  cfg.state_dir = state_dir;
  cfg.setup.rt_priority = 0;
  cfg.setup.lock_memory = false;
  // A small default frame: a rig is built for every input that changed it, and its cost is the
  // frame's range check (O(lines)); a request may still ask for any frame.
  cfg.defaults.trajectory.frame.lines = 8;
  cfg.defaults.trajectory.frame.pixels_per_line = 16;
  return cfg;
}

/// Engine (not started: nothing renders in the background, so every input runs the same way) +
/// server + context, as main builds them. The state directory starts empty.
struct Rig {
  explicit Rig(const std::string& state_dir)
      : cfg(rig_config(state_dir)), persistence(cfg.state_dir) {
    std::error_code ec;
    std::filesystem::remove_all(state_dir, ec);
    std::filesystem::create_directories(state_dir, ec);
    driver = make_driver(cfg.driver);
    if (!driver) harness_failure("no null driver");
    auto info = driver->configure(cfg.driver_options, cfg.setup.sample_rate_hz);
    if (!info) harness_failure("null driver refused: " + info.error().message());
    std::vector<std::string> warnings;
    const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
    auto e = engine::Engine::make(cfg.setup, *driver, info.value(), initial, cfg.hard_limits);
    if (!e) harness_failure("engine refused: " + e.error().message());
    engine = std::move(e.value());
    server = std::make_unique<rpc::Server>(io, cfg.api);
    ctx = std::make_unique<api::Context>(api::Context{*engine, cfg, persistence});
    api::register_methods(*server, *ctx);
  }
  ~Rig() {
    if (engine) engine->shutdown();
  }
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  config::DaemonConfig cfg;
  api::Persistence persistence;
  std::unique_ptr<Driver> driver;
  std::unique_ptr<engine::Engine> engine;
  boost::asio::io_context io;
  std::unique_ptr<rpc::Server> server;
  std::unique_ptr<api::Context> ctx;
};

}  // namespace spmscan::fuzz
