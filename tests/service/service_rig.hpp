// service_rig.hpp: the API methods on a real engine (null driver, embedded default config) behind
// a real rpc::Server, called through handle_line; state in a temporary directory.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "api/methods.hpp"
#include "api/persistence.hpp"
#include "config/config.hpp"
#include "drivers/driver.hpp"
#include "engine/engine.hpp"
#include "rpc/server.hpp"

namespace spmscan::service_test {

/// A fresh directory under /tmp, removed afterwards.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/spmscan-service-XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }  ///< the directory

 private:
  std::string path_;
};

/// The embedded default config on the null driver, no RT privileges asked for.
inline config::DaemonConfig rig_config(const std::string& state_dir) {
  auto c = config::load("");
  EXPECT_TRUE(c.ok()) << c.error().message();
  config::DaemonConfig cfg = c.value();
  cfg.driver = "null";
  cfg.state_dir = state_dir;
  cfg.setup.rt_priority = 0;
  cfg.setup.lock_memory = false;
  return cfg;
}

/// Engine + server + context, as main builds them (`tweak` may change the config first, e.g.
/// the sim driver for a position sensor).
struct Rig {
  explicit Rig(bool start = false, const std::function<void(config::DaemonConfig&)>& tweak = {})
      : cfg(rig_config(dir.path())), persistence(cfg.state_dir) {
    if (tweak) tweak(cfg);
    driver = make_driver(cfg.driver);
    auto info = driver->configure(cfg.driver_options, cfg.setup.sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    std::vector<std::string> warnings;
    const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
    auto e = engine::Engine::make(cfg.setup, *driver, info.value(), initial, cfg.hard_limits);
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
    if (start) {
      auto r = engine->start();
      EXPECT_TRUE(r.ok()) << r.error().message();
    }
    server = std::make_unique<rpc::Server>(io, cfg.api);
    ctx = std::make_unique<api::Context>(api::Context{*engine, cfg, persistence});
    api::register_methods(*server, *ctx);
  }
  ~Rig() {
    if (engine) engine->shutdown();
  }

  /// The whole reply object of one request.
  nlohmann::json reply(const std::string& method, const nlohmann::json& params) {
    nlohmann::json req = {{"jsonrpc", "2.0"}, {"id", ++id}, {"method", method}};
    if (!params.is_null()) req["params"] = params;
    rpc::CallContext call;
    return nlohmann::json::parse(server->handle_line(req.dump(), call));
  }
  /// The result of a request that must succeed.
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nullptr) {
    nlohmann::json r = reply(method, params);
    EXPECT_TRUE(r.contains("result")) << method << " " << params.dump() << " → " << r.dump();
    return r.value("result", nlohmann::json());
  }
  /// The error object of a request that must fail.
  nlohmann::json error(const std::string& method, const nlohmann::json& params = nullptr) {
    nlohmann::json r = reply(method, params);
    EXPECT_TRUE(r.contains("error")) << method << " " << params.dump() << " → " << r.dump();
    return r.value("error", nlohmann::json());
  }

  TempDir dir;
  config::DaemonConfig cfg;
  api::Persistence persistence;
  std::unique_ptr<Driver> driver;
  std::unique_ptr<engine::Engine> engine;
  boost::asio::io_context io;
  std::unique_ptr<rpc::Server> server;
  std::unique_ptr<api::Context> ctx;
  int id = 0;
};

}  // namespace spmscan::service_test
