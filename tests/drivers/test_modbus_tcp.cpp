// test_modbus_tcp.cpp: the Modbus driver against a real pymodbus TCP server — the set-points
// it writes (read back from the server's own datastore and write log), read-back, exception
// replies with code and meaning, link loss and reconnection, status bits.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks.hpp"
#include "drivers/modbus_driver.hpp"
#include "test_modbus_fixture.hpp"

namespace spmscan {
namespace {

using modbus_test::Server;
using modbus_test::wait_for;
using nlohmann::json;

// The counts of volts under a linear scaling, worked independently of the driver.
std::int64_t counts(double v, double min_V, double max_V, double min_c, double max_c) {
  v = std::min(std::max(v, min_V), max_V);
  return std::llround(min_c + (v - min_V) * (max_c - min_c) / (max_V - min_V));
}

json tcp(int port) {
  return {{"type", "tcp"}, {"host", "127.0.0.1"}, {"port", port}};
}

// X: 16-bit unsigned at 0; Y: 32-bit signed, high word first, at 1 … 2; Z: 32-bit signed, low
// word first, at 3 … 4 — one contiguous run of five registers.
json mixed(int port) {
  return {{"transport", tcp(port)},
          {"channels",
           {{"x", {{"address", 0}, {"min_V", -10}, {"max_V", 10}}},
            {"y",
             {{"address", 1},
              {"words", 2},
              {"signed", true},
              {"min_V", -10},
              {"max_V", 10},
              {"min_count", -1000000},
              {"max_count", 1000000}}},
            {"z",
             {{"address", 3},
              {"words", 2},
              {"signed", true},
              {"word_order", "little"},
              {"min_V", -10},
              {"max_V", 10},
              {"min_count", -2000000000},
              {"max_count", 2000000000}}}}},
          {"reconnect", {{"initial_s", 0.02}, {"max_s", 0.1}}}};
}

std::uint16_t hi(std::int64_t c) {
  return static_cast<std::uint16_t>(static_cast<std::uint32_t>(c) >> 16);
}
std::uint16_t lo(std::int64_t c) {
  return static_cast<std::uint16_t>(static_cast<std::uint32_t>(c));
}

struct Rig {
  Server server;
  ModbusDriver driver;
  explicit Rig(std::vector<std::string> extra = {}) : server(std::move(extra)) {}
  bool drained() {
    return wait_for([&] { return driver.queued_samples() == 0; });
  }
};

TEST(ModbusTcp, EachSampleIsOneWriteOfTheContiguousRunInCountsAndWordOrder) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start()) << rig.server.log();
  ASSERT_TRUE(rig.driver.configure(mixed(rig.server.port()), 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  test::BlockData b(0, 60, 1000.0, 9.0);
  ASSERT_EQ(rig.driver.write(b.block), DriverCode::kOk);
  ASSERT_TRUE(rig.drained());
  const json d = rig.server.dump();
  ASSERT_EQ(d["writes"].size(), 60u) << d["writes"].dump();
  for (std::size_t i = 0; i < 60; ++i) {
    const std::int64_t x = counts(b.volts[0][i], -10, 10, 0, 65535);
    const std::int64_t y = counts(b.volts[1][i], -10, 10, -1e6, 1e6);
    const std::int64_t z = counts(b.volts[2][i], -10, 10, -2e9, 2e9);
    const json want = {0, {x, hi(y), lo(y), lo(z), hi(z)}};
    ASSERT_EQ(d["writes"][i], want) << "sample " << i;
  }
  EXPECT_EQ(rig.driver.link_status().written, 60u);
  EXPECT_EQ(rig.driver.deactivate(), DriverCode::kOk);
}

TEST(ModbusTcp, RegistersApartAreWrittenPerChannel) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start());
  json o = {{"transport", tcp(rig.server.port())},
            {"channels", {{"x", {{"address", 10}}}, {"y", {{"address", 20}, {"words", 2}}}}}};
  ASSERT_TRUE(rig.driver.configure(o, 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  test::BlockData b(0, 5, 1000.0, 9.0);
  ASSERT_EQ(rig.driver.write(b.block), DriverCode::kOk);
  ASSERT_TRUE(rig.drained());
  const json w = rig.server.dump()["writes"];
  ASSERT_EQ(w.size(), 10u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(w[2 * i][0], 10);
    EXPECT_EQ(w[2 * i][1][0], counts(b.volts[0][i], -10, 10, 0, 65535));
    EXPECT_EQ(w[2 * i + 1][0], 20);
    const std::int64_t y = counts(b.volts[1][i], -10, 10, 0, 4294967295.0);
    EXPECT_EQ(w[2 * i + 1][1], json({hi(y), lo(y)}));
  }
}

TEST(ModbusTcp, ActivateReadsTheSetPointsBack) {
  SPMSCAN_REQUIRE_PYMODBUS();
  // x = 49151 counts (5 V), y = 0xFFFE7960 = −100000 counts (−1 V), z = 0 (0 V).
  Rig rig({"--preset", "0", "49151", "--preset", "1", "65534", "--preset", "2", "31072"});
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(rig.driver.configure(mixed(rig.server.port()), 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  std::array<double, kChannels> v{};
  ASSERT_TRUE(rig.driver.read_back(&v));
  EXPECT_NEAR(v[0], 5.0, 20.0 / 65535);
  EXPECT_NEAR(v[1], -1.0, 1e-9);
  EXPECT_NEAR(v[2], 0.0, 1e-9);
}

TEST(ModbusTcp, AnExceptionReplyAtActivateGivesItsCodeAndMeaning) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig({"--registers", "256"});
  ASSERT_TRUE(rig.server.start());
  json o = mixed(rig.server.port());
  o["channels"]["x"]["address"] = 300;  // the server's datablock ends at 255
  ASSERT_TRUE(rig.driver.configure(o, 1000.0));
  EXPECT_EQ(rig.driver.activate(), DriverCode::kDeviceError);
  const std::string e = rig.driver.last_error();
  EXPECT_NE(e.find("read of holding registers 300 … 300"), std::string::npos) << e;
  EXPECT_NE(e.find("Modbus exception illegal data address (2)"), std::string::npos) << e;
}

TEST(ModbusTcp, AnExceptionReplyToAWriteLatchesADeviceFault) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig({"--registers", "256"});
  ASSERT_TRUE(rig.server.start());
  json o = mixed(rig.server.port());
  o["channels"]["x"]["address"] = 255;  // x fits, y's 256 … 257 do not
  o["channels"]["y"]["address"] = 256;
  o["channels"]["z"]["address"] = 258;
  o["read_back"] = false;
  ASSERT_TRUE(rig.driver.configure(o, 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  test::BlockData b(0, 10, 1000.0, 9.0);
  ASSERT_EQ(rig.driver.write(b.block), DriverCode::kOk);
  DriverFault f;
  ASSERT_TRUE(wait_for([&] { return rig.driver.poll_fault(&f); }));
  EXPECT_EQ(f.kind, DriverFaultKind::kDeviceFault);
  EXPECT_EQ(f.reachable, 0);
  EXPECT_EQ(f.sample, 0u);
  EXPECT_FALSE(rig.driver.poll_fault(&f));  // once
  const std::string e = rig.driver.last_error();
  EXPECT_NE(e.find("write of holding registers 255 … 259"), std::string::npos) << e;
  EXPECT_NE(e.find("illegal data address (2)"), std::string::npos) << e;
  EXPECT_TRUE(rig.driver.link_status().latched);
  EXPECT_EQ(rig.driver.link_status().written, 0u);
}

TEST(ModbusTcp, LinkLossLatchesThenReconnectsAndReadsBack) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(rig.driver.configure(mixed(rig.server.port()), 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  test::BlockData b(0, 20, 1000.0, 9.0);
  ASSERT_EQ(rig.driver.write(b.block), DriverCode::kOk);
  ASSERT_TRUE(rig.drained());
  rig.server.kill();
  test::BlockData b2(20, 20, 1000.0, 9.0);
  ASSERT_EQ(rig.driver.write(b2.block), DriverCode::kOk);
  DriverFault f;
  ASSERT_TRUE(wait_for([&] { return rig.driver.poll_fault(&f); }));
  EXPECT_EQ(f.kind, DriverFaultKind::kLinkLost);
  EXPECT_EQ(f.reachable, 0);  // one link: every channel on it is unreachable
  EXPECT_EQ(f.sample, 20u);
  ModbusLinkStatus s = rig.driver.link_status();
  EXPECT_TRUE(s.latched);
  EXPECT_FALSE(s.connected);
  EXPECT_EQ(s.losses, 1u);
  EXPECT_NE(s.last_error.find("comms watchdog holds its safe value"), std::string::npos)
      << s.last_error;
  EXPECT_TRUE(rig.drained());  // the rest is dropped, not written later
  // The module comes back (a fresh server: every register 0).
  ASSERT_TRUE(wait_for([&] { return rig.driver.link_status().attempts >= 2; }));
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(wait_for([&] { return rig.driver.link_status().reconnects == 1; }));
  s = rig.driver.link_status();
  EXPECT_TRUE(s.connected);
  EXPECT_NE(s.last_error.find("reconnected"), std::string::npos) << s.last_error;
  EXPECT_LE(s.backoff_s, 0.1 + 1e-12);  // bounded
  std::array<double, kChannels> v{};
  ASSERT_TRUE(rig.driver.read_back(&v));
  EXPECT_NEAR(v[0], -10.0, 1e-9);  // the fresh server's register 0 = 0 counts = −10 V
  EXPECT_TRUE(rig.server.dump()["writes"].empty());  // nothing written after the loss
  // The next activate resumes.
  EXPECT_EQ(rig.driver.deactivate(), DriverCode::kOk);
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  ASSERT_EQ(rig.driver.write(b.block), DriverCode::kOk);
  ASSERT_TRUE(rig.drained());
  EXPECT_EQ(rig.server.dump()["writes"].size(), 20u);
}

TEST(ModbusTcp, NoServerMeansActivateFailsNamingTheAddress) {
  ModbusDriver d;
  ASSERT_TRUE(d.configure(mixed(modbus_test::free_port()), 1000.0));
  EXPECT_EQ(d.activate(), DriverCode::kDeviceError);
  EXPECT_NE(d.last_error().find("cannot connect to 127.0.0.1:"), std::string::npos)
      << d.last_error();
}

TEST(ModbusTcp, AStatusBitRaisesItsFaultEvent) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig({"--input", "10", "8"});  // input register 10, bit 3 set: over temperature
  ASSERT_TRUE(rig.server.start());
  json o = mixed(rig.server.port());
  o["status"] = {{"over_temperature", {{"address", 10}, {"bit", 3}}},
                 {"amplifier_enable", {{"address", 10}, {"bit", 0}, {"fault_when", 1}}},
                 {"poll_hz", 100}};
  ASSERT_TRUE(rig.driver.configure(o, 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk) << rig.driver.last_error();
  DriverFault f;
  ASSERT_TRUE(wait_for([&] { return rig.driver.poll_fault(&f); }));
  EXPECT_EQ(f.kind, DriverFaultKind::kOverTemperature);
  EXPECT_EQ(f.reachable, kAllChannels);  // still driven: the engine parks it
  EXPECT_FALSE(rig.driver.poll_fault(&f));
  EXPECT_EQ(rig.driver.link_status().status_bits[1], 1);
  EXPECT_EQ(rig.driver.link_status().status_bits[0], 0);
}

TEST(ModbusTcp, ABlockFasterThanTheUpdateRateIsRefused) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Rig rig;
  ASSERT_TRUE(rig.server.start());
  ASSERT_TRUE(rig.driver.configure(mixed(rig.server.port()), 1000.0));
  ASSERT_EQ(rig.driver.activate(), DriverCode::kOk);
  test::BlockData b(0, 5, 5000.0, 9.0);
  EXPECT_EQ(rig.driver.write(b.block), DriverCode::kRateTooHigh);
}

}  // namespace
}  // namespace spmscan
