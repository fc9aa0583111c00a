// test_modbus_engine.cpp: engine scans through the Modbus driver against a real pymodbus
// server — every set-point the server received equals the engine's output in counts; the
// server killed mid-scan latches the fault with every channel unreachable; the driver
// reconnects when it returns and the next engine start ramps from the registers read back.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/modbus_driver.hpp"
#include "engine/engine_fixture.hpp"
#include "test_modbus_fixture.hpp"

namespace spmscan {
namespace {

using engine::Fault;
using engine::State;
using engine::Status;
using modbus_test::Server;
using modbus_test::wait_for;
using nlohmann::json;

constexpr double kRate = 1000.0;  // the engine's lowest sample rate; pymodbus takes ~5 k/s
constexpr double kCounts = 65535.0;

std::int64_t counts(double v) {  // ±150 V ↔ 0 … 65535, worked independently of the driver
  return std::llround((std::clamp(v, -150.0, 150.0) + 150.0) * kCounts / 300.0);
}
double volts(std::int64_t c) {
  return -150.0 + static_cast<double>(c) * 300.0 / kCounts;
}

json options(int port) {
  const json ch = {{"min_V", -150}, {"max_V", 150}};
  json x = ch, y = ch, z = ch;
  x["address"] = 0;
  y["address"] = 1;
  z["address"] = 2;
  return {{"transport", {{"type", "tcp"}, {"host", "127.0.0.1"}, {"port", port}}},
          {"channels", {{"x", x}, {"y", y}, {"z", z}}},
          {"reconnect", {{"initial_s", 0.02}, {"max_s", 0.2}}}};
}

// Forwards to the Modbus driver and records the volts of every block it accepted (storage
// reserved up front: the RT thread does not allocate).
class Recording final : public Driver {
 public:
  explicit Recording(Driver& d) : d_(d) {
    for (auto& v : volts_)
      v.reserve(1 << 20);
  }
  Result<DriverInfo> configure(const nlohmann::json& o, double r) override {
    return d_.configure(o, r);
  }
  DriverCode activate() override { return d_.activate(); }
  bool read_back(std::array<double, kChannels>* v) override { return d_.read_back(v); }
  DriverCode write(const OutputBlock& b) noexcept override {
    const DriverCode c = d_.write(b);
    if (c == DriverCode::kOk && volts_[0].size() + b.volts[0].size() <= volts_[0].capacity())
      for (int k = 0; k < kChannels; ++k)
        volts_[k].insert(volts_[k].end(), b.volts[k].begin(), b.volts[k].end());
    return c;
  }
  std::uint32_t queued_samples() const noexcept override { return d_.queued_samples(); }
  bool poll_fault(DriverFault* f) noexcept override { return d_.poll_fault(f); }
  bool true_position(double*, double*) const noexcept override { return false; }
  DriverCode deactivate() override { return d_.deactivate(); }
  std::string last_error() const override { return d_.last_error(); }
  const std::array<std::vector<double>, kChannels>& volts() const { return volts_; }

 private:
  Driver& d_;
  std::array<std::vector<double>, kChannels> volts_;
};

struct Rig {
  Server server;
  ModbusDriver modbus;
  Recording driver{modbus};
  engine::EngineSetup setup = engine_test::quick_setup();
  std::unique_ptr<engine::Engine> engine;
  DriverInfo info;

  explicit Rig(std::vector<std::string> extra = {}) : server(std::move(extra)) {
    setup.sample_rate_hz = kRate;
    setup.rt_priority = 0;  // the outcome, not the timing, is under test
    setup.period_s = 0.01;  // this shared VM stalls threads at times: 300 samples ahead
    setup.lead_periods = 30;
    setup.underrun_fault_s = 1.0;
  }
  bool make(engine::Settings settings = engine_test::quick_settings()) {
    auto i = driver.configure(options(server.port()), kRate);
    EXPECT_TRUE(i) << i.error().message();
    if (!i) return false;
    info = i.value();
    auto e = engine::Engine::make(setup, driver, info, settings);
    EXPECT_TRUE(e) << e.error().message();
    if (!e) return false;
    engine = std::move(e.value());
    auto s = engine->start();
    EXPECT_TRUE(s) << s.error().message();
    return s.ok();
  }
  bool wait(const std::function<bool(const Status&)>& pred, double timeout_s = 20.0) {
    return wait_for([&] { return pred(engine->status()); }, timeout_s);
  }
};

TEST(ModbusEngine, EverySetPointTheServerGotIsTheEnginesOutput) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(rig.make());
  ASSERT_TRUE(rig.engine->scan_start().ok());
  const bool framed = rig.wait([](const Status& s) { return s.frame >= 1; });
  const Status st = rig.engine->status();
  ASSERT_TRUE(framed) << "state " << static_cast<int>(st.state) << " fault "
                      << static_cast<int>(st.fault) << " frame " << st.frame << " written "
                      << rig.modbus.link_status().written << " late "
                      << rig.modbus.link_status().late << " " << rig.engine->driver_error();
  ASSERT_TRUE(rig.engine->scan_stop().ok());
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.parked && s.state == State::kIdle; }));
  rig.engine->shutdown();
  const auto& v = rig.driver.volts();
  const json w = rig.server.dump()["writes"];
  ASSERT_GT(v[0].size(), 200u);
  ASSERT_EQ(w.size(), v[0].size());  // every sample written, none dropped or decimated
  double span = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const json want = {0, {counts(v[0][i]), counts(v[1][i]), counts(v[2][i])}};
    ASSERT_EQ(w[i], want) << "sample " << i;
    span = std::max(span, std::abs(v[0][i]));
  }
  EXPECT_GT(span, 1.0);                                               // the scan moved X
  EXPECT_EQ(w.back(), json({0, {counts(0), counts(0), counts(0)}}));  // parked
}

TEST(ModbusEngine, ServerKilledMidScanLatchesReconnectsAndTheNextStartRampsFromTheReadBack) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(rig.make());
  ASSERT_TRUE(rig.engine->scan_start().ok());
  ASSERT_TRUE(wait_for([&] { return rig.modbus.link_status().written > 300; }));
  rig.server.kill();
  ASSERT_TRUE(rig.wait([](const Status& s) { return s.state == State::kFault; }));
  Status s = rig.engine->status();
  EXPECT_EQ(s.fault, Fault::kDriverFault);
  EXPECT_EQ(s.driver_fault, DriverFaultKind::kLinkLost);
  EXPECT_EQ(s.unreachable_channels, kAllChannels);
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.output_V == std::array<double, 3>{}; }));
  s = rig.engine->status();
  EXPECT_FALSE(s.parked);  // commanded to park, but nothing is known to be there
  EXPECT_FALSE(rig.engine->fault_reset().ok());
  EXPECT_NE(rig.engine->driver_error().find("link lost"), std::string::npos)
      << rig.engine->driver_error();

  // The module returns (the same port) holding its watchdog's safe values — here 30, −45,
  // 6 V, not park.
  const std::array<double, 3> held = {30.0, -45.0, 6.0};
  rig.server.set_extra({"--preset", "0", std::to_string(counts(held[0])), "--preset", "1",
                        std::to_string(counts(held[1])), "--preset", "2",
                        std::to_string(counts(held[2]))});
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(wait_for([&] { return rig.modbus.link_status().reconnects == 1; }));
  EXPECT_NE(rig.engine->driver_error().find("reconnected"), std::string::npos);
  std::array<double, kChannels> rb{};
  ASSERT_TRUE(rig.modbus.read_back(&rb));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(rb[k], volts(counts(held[k])), 1e-9);
  EXPECT_TRUE(rig.server.dump()["writes"].empty());  // no jump: nothing written meanwhile
  rig.engine->shutdown();

  // The next start (a daemon restart) reads the registers back and ramps from them.
  rig.engine.reset();
  engine::Settings slow = engine_test::quick_settings();
  for (auto& c : slow.limits.channel)
    c.slew_V_per_s = 2e3;  // 2 V a sample: a visible ramp
  slow.correction.slew_v_per_s = 1e3;
  ASSERT_TRUE(rig.make(slow));
  ASSERT_TRUE(rig.engine->initial_outputs().has_value());
  ASSERT_TRUE(rig.wait([](const Status& st) { return st.parked && st.state == State::kIdle; }));
  rig.engine->shutdown();
  const json w = rig.server.dump()["writes"];
  ASSERT_GT(w.size(), 3u);
  ASSERT_GT(w.size(), 20u);  // 45 V at 2 V a sample
  const double step = slow.limits.channel[0].slew_V_per_s / kRate;
  std::array<double, 3> prev = rb;
  for (const json& x : w) {
    for (int k = 0; k < 3; ++k) {
      const double now = volts(x[1][k].get<std::int64_t>());
      ASSERT_LE(std::abs(now - prev[k]), step + 300.0 / kCounts) << x.dump();
      prev[k] = now;
    }
  }
  EXPECT_EQ(w.back(), json({0, {counts(0), counts(0), counts(0)}}));
}

}  // namespace
}  // namespace spmscan
