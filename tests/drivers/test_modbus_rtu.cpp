// test_modbus_rtu.cpp: the Modbus driver over RTU — a socat pseudo-terminal pair with
// pymodbus' serial server (python3-serial) on one end: set-points written, read back.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks.hpp"
#include "drivers/modbus_driver.hpp"
#include "test_modbus_fixture.hpp"

namespace spmscan {
namespace {

using modbus_test::PtyPair;
using modbus_test::Server;
using modbus_test::wait_for;
using nlohmann::json;

TEST(ModbusRtu, SetPointsAreWrittenAndReadBackOverASerialLine) {
  SPMSCAN_REQUIRE_PYMODBUS();
  PtyPair pty;
  ASSERT_TRUE(pty.ok()) << "socat made no pty pair";
  Server server({"--slave", "17", "--baud", "115200"}, pty.a());
  ASSERT_TRUE(server.start()) << server.log();
  json o = {{"transport",
             {{"type", "rtu"},
              {"device", pty.b()},
              {"baud", 115200},
              {"parity", "N"},
              {"data_bits", 8},
              {"stop_bits", 1}}},
            {"slave", 17},
            {"channels",
             {{"x", {{"address", 4}, {"min_V", -10}, {"max_V", 10}}},
              {"y",
               {{"address", 5},
                {"words", 2},
                {"signed", true},
                {"word_order", "little"},
                {"min_V", -10},
                {"max_V", 10},
                {"min_count", -1000000},
                {"max_count", 1000000}}}}},
            {"response_timeout_s", 0.5}};
  ModbusDriver d;
  ASSERT_TRUE(d.configure(o, 1000.0));
  ASSERT_EQ(d.activate(), DriverCode::kOk) << d.last_error();
  test::BlockData b(0, 20, 1000.0, 9.0);
  ASSERT_EQ(d.write(b.block), DriverCode::kOk);
  ASSERT_TRUE(wait_for([&] { return d.queued_samples() == 0; }));
  EXPECT_EQ(d.link_status().written, 20u) << d.last_error();
  const json dump = server.dump();
  const json w = dump["writes"];
  ASSERT_EQ(w.size(), 20u) << dump["writes"].dump() << server.log();
  for (std::size_t i = 0; i < 20; ++i) {
    const auto x = std::llround((b.volts[0][i] + 10) * 65535 / 20);
    const auto y = static_cast<std::uint32_t>(std::llround(b.volts[1][i] * 1e5));
    const json want = {4, {x, y & 0xFFFF, y >> 16}};
    ASSERT_EQ(w[i], want) << "sample " << i;
  }
  // Read back through the same line after a re-activate: the last sample, to the LSB.
  ASSERT_EQ(d.deactivate(), DriverCode::kOk);
  ASSERT_EQ(d.activate(), DriverCode::kOk) << d.last_error();
  std::array<double, kChannels> v{};
  ASSERT_TRUE(d.read_back(&v));
  EXPECT_NEAR(v[0], b.volts[0][19], 20.0 / 65535);
  EXPECT_NEAR(v[1], b.volts[1][19], 1e-5);
  EXPECT_EQ(d.deactivate(), DriverCode::kOk);
}

}  // namespace
}  // namespace spmscan
