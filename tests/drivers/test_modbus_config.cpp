// test_modbus_config.cpp: the Modbus driver's options — every bad config named by its field,
// value and range, and the volts → counts → register words conversions worked by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "drivers/modbus_config.hpp"
#include "drivers/modbus_driver.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

json good() {
  return {{"transport", {{"type", "tcp"}, {"host", "127.0.0.1"}, {"port", 1502}}},
          {"slave", 1},
          {"channels",
           {{"x", {{"address", 0}, {"min_V", -10}, {"max_V", 10}}},
            {"y",
             {{"address", 1},
              {"words", 2},
              {"signed", true},
              {"min_V", -10},
              {"max_V", 10},
              {"min_count", -1000000},
              {"max_count", 1000000}}}}}};
}

// The error of configuring these options, "" when they are accepted.
std::string error_of(const json& options, double rate = 1000.0) {
  ModbusDriver d;
  auto r = d.configure(options, rate);
  return r ? std::string() : r.error().message();
}

TEST(ModbusConfig, AGoodConfigDeclaresItsChannelsRateAndReadBack) {
  ModbusDriver d;
  auto r = d.configure(good(), 1000.0);
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r.value().name, "modbus");
  EXPECT_EQ(r.value().max_update_rate_hz, modbus::kDefaultUpdateRateHz);
  EXPECT_TRUE(r.value().can_read_back);
  EXPECT_DOUBLE_EQ(r.value().channels[0].resolution_V, 20.0 / 65535.0);
  EXPECT_DOUBLE_EQ(r.value().channels[1].resolution_V, 20.0 / 2000000.0);
}

TEST(ModbusConfig, SlaveIdZeroOrAbove247IsRefused) {
  json o = good();
  o["slave"] = 0;
  EXPECT_NE(error_of(o).find("driver.options.slave = 0 is invalid: allowed an integer in [1, 247]"),
            std::string::npos)
      << error_of(o);
  o["slave"] = 248;
  EXPECT_NE(error_of(o).find("driver.options.slave = 248"), std::string::npos) << error_of(o);
}

TEST(ModbusConfig, OverlappingRegistersAreNamed) {
  json o = good();
  o["channels"]["y"]["address"] = 0;  // y's 0 … 1 overlaps x's 0
  const std::string e = error_of(o);
  EXPECT_NE(e.find("driver.options.channels.y.address = 0"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps channel x's registers 0 … 0"), std::string::npos) << e;
  o = good();
  o["channels"]["z"] = {{"address", 2}};  // inside y's 1 … 2
  EXPECT_NE(error_of(o).find("driver.options.channels.z.address = 2"), std::string::npos);
}

TEST(ModbusConfig, ARegisterRunPast65535IsRefused) {
  json o = good();
  o["channels"]["y"]["address"] = 65535;  // two words: 65535 … 65536
  const std::string e = error_of(o);
  EXPECT_NE(e.find("driver.options.channels.y.address = 65535"), std::string::npos) << e;
  EXPECT_NE(e.find("overflows"), std::string::npos) << e;
  o["channels"]["y"]["address"] = 70000;
  EXPECT_NE(error_of(o).find("allowed an integer in [0, 65535]"), std::string::npos);
}

TEST(ModbusConfig, AScalingOutsideTheRegisterRangeIsRefused) {
  json o = good();
  o["channels"]["x"]["max_count"] = 70000;  // a 16-bit unsigned register holds 0 … 65535
  std::string e = error_of(o);
  EXPECT_NE(e.find("driver.options.channels.x.max_count = 70000 is invalid: allowed an integer "
                   "in [0, 65535]"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("16-bit unsigned"), std::string::npos) << e;
  o = good();
  o["channels"]["x"]["min_count"] = -1;
  EXPECT_NE(error_of(o).find("driver.options.channels.x.min_count = -1"), std::string::npos);
  o = good();
  o["channels"]["y"]["max_count"] = 3000000000.0;  // beyond a signed 32-bit register
  EXPECT_NE(error_of(o).find("[-2147483648, 2147483647]"), std::string::npos) << error_of(o);
}

TEST(ModbusConfig, UnknownMembersAndBadTransportsAreNamed) {
  json o = good();
  o["slave_id"] = 3;
  EXPECT_NE(error_of(o).find("driver.options.slave_id"), std::string::npos);
  o = good();
  o["channels"]["x"]["adress"] = 3;
  EXPECT_NE(error_of(o).find("driver.options.channels.x.adress"), std::string::npos);
  o = good();
  o["transport"]["type"] = "udp";
  EXPECT_NE(error_of(o).find("driver.options.transport.type = \"udp\""), std::string::npos);
  o = good();
  o.erase("transport");
  EXPECT_NE(error_of(o).find("driver.options.transport"), std::string::npos);
  o = good();
  o["transport"] = {{"type", "rtu"}, {"baud", 115200}};
  EXPECT_NE(error_of(o).find("driver.options.transport.device"), std::string::npos);
  o = good();
  o["channels"] = json::object();
  EXPECT_NE(error_of(o).find("at least one of x, y, z"), std::string::npos);
}

TEST(ModbusConfig, ASampleRateAboveTheUpdateRateIsRefusedWithTheNumbers) {
  json o = good();
  o["update_rate_hz"] = 500;
  const std::string e = error_of(o, 1000.0);
  EXPECT_NE(e.find("driver.options.update_rate_hz = 500"), std::string::npos) << e;
  EXPECT_NE(e.find("1000 Hz"), std::string::npos) << e;
}

TEST(ModbusConfig, AStatusBitOnASetPointRegisterIsRefused) {
  json o = good();
  o["status"] = {{"over_temperature", {{"table", "holding"}, {"address", 2}, {"bit", 3}}}};
  EXPECT_NE(error_of(o).find("driver.options.status.over_temperature.address = 2"),
            std::string::npos)
      << error_of(o);
  o["status"]["over_temperature"]["bit"] = 16;
  o["status"]["over_temperature"]["address"] = 10;
  EXPECT_NE(error_of(o).find("driver.options.status.over_temperature.bit = 16"), std::string::npos);
}

TEST(ModbusConfig, CountsAndWordsByHand) {
  modbus::ChannelMap m;
  m.mapped = true;
  m.min_V = -10;
  m.max_V = 10;
  m.min_count = 0;
  m.max_count = 65535;
  EXPECT_EQ(modbus::to_counts(m, -10.0), 0);
  EXPECT_EQ(modbus::to_counts(m, 10.0), 65535);
  EXPECT_EQ(modbus::to_counts(m, 2.5), 40959);   // 12.5/20·65535 = 40959.375
  EXPECT_EQ(modbus::to_counts(m, 99.0), 65535);  // clamped into the scaling's range
  m.words = 2;
  m.is_signed = true;
  m.min_count = -1000000;
  m.max_count = 1000000;
  std::uint16_t w[2];
  modbus::to_words(m, -1, w);
  EXPECT_EQ(w[0], 0xFFFF);
  EXPECT_EQ(w[1], 0xFFFF);
  modbus::to_words(m, 0x12345, w);  // big: high word first
  EXPECT_EQ(w[0], 0x0001);
  EXPECT_EQ(w[1], 0x2345);
  EXPECT_EQ(modbus::from_words(m, w), 0x12345);
  m.order = modbus::WordOrder::kLittle;
  modbus::to_words(m, -2, w);  // 0xFFFFFFFE, low word first
  EXPECT_EQ(w[0], 0xFFFE);
  EXPECT_EQ(w[1], 0xFFFF);
  EXPECT_EQ(modbus::from_words(m, w), -2);
}

}  // namespace
}  // namespace spmscan
