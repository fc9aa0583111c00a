// test_play_status.cpp: a play (Engine::play_start, the calibration run's drive) in status.get —
// state "calibrating" and the play's progress {played, total, captured, outcome}; null before.
#include <chrono>
#include <thread>

#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

// The service rig's engine and methods, on the sim driver (it has a position sensor).
struct SimServiceRig {
  SimServiceRig() : cfg(rig_config(dir.path())), persistence(cfg.state_dir) {
    cfg.driver = "sim";
    driver = make_driver(cfg.driver);
    auto info =
        driver->configure(json{{"piezo", {{"mechanics", false}}}}, cfg.setup.sample_rate_hz);
    EXPECT_TRUE(info.ok()) << info.error().message();
    std::vector<std::string> warnings;
    const engine::Settings initial = api::initial_settings(cfg, persistence, &warnings);
    auto e = engine::Engine::make(cfg.setup, *driver, info.value(), initial, cfg.hard_limits);
    EXPECT_TRUE(e.ok()) << e.error().message();
    engine = std::move(e.value());
    EXPECT_TRUE(engine->start().ok());
    server = std::make_unique<rpc::Server>(io, cfg.api);
    ctx = std::make_unique<api::Context>(api::Context{*engine, cfg, persistence});
    api::register_methods(*server, *ctx);
  }
  ~SimServiceRig() { engine->shutdown(); }
  json status() {
    json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "status.get"}};
    rpc::CallContext call;
    return json::parse(server->handle_line(req.dump(), call)).value("result", json());
  }

  TempDir dir;
  config::DaemonConfig cfg;
  api::Persistence persistence;
  std::unique_ptr<Driver> driver;
  std::unique_ptr<engine::Engine> engine;
  boost::asio::io_context io;
  std::unique_ptr<rpc::Server> server;
  std::unique_ptr<api::Context> ctx;
};

TEST(PlayStatus, StateAndProgressInStatusGet) {
  SimServiceRig rig;
  EXPECT_TRUE(rig.status()["play"].is_null()) << rig.status().dump();
  auto p = std::make_shared<engine::PlayBuffer>();
  const std::size_t n = static_cast<std::size_t>(0.3 * rig.cfg.setup.sample_rate_hz);
  for (std::size_t k = 0; k < n; ++k) {  // a slow triangle to 5 V and back
    const double f = static_cast<double>(k) / static_cast<double>(n);
    p->x_V.push_back(10.0 * (f < 0.5 ? f : 1.0 - f));
    p->y_V.push_back(-p->x_V.back());
  }
  ASSERT_TRUE(rig.engine->play_start(p).ok());
  json seen;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < end) {
    const json s = rig.status();
    if (s["state"] == "calibrating" && s["play"].is_object() && s["play"]["played"] > 0) seen = s;
    if (!seen.is_null() && s["state"] == "idle") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(seen.is_null()) << "never saw state calibrating with progress";
  EXPECT_EQ(seen["play"]["total"], n) << seen["play"].dump();
  EXPECT_EQ(seen["play"]["outcome"], "running");
  const json done = rig.status();
  EXPECT_EQ(done["state"], "idle") << done.dump();
  EXPECT_EQ(done["play"]["outcome"], "done") << done["play"].dump();
  EXPECT_EQ(done["play"]["played"], n);
  EXPECT_EQ(done["play"]["captured"], n);
  EXPECT_EQ(p->outcome.load(), engine::PlayOutcome::kDone);
}

}  // namespace
}  // namespace spmscan::service_test
