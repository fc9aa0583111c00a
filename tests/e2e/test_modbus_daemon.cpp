// test_modbus_daemon.cpp: spmscand runs from config/modbus-tcp.json (its transport pointed at a
// pymodbus server on loopback): a scan's set-points reach the server's registers, parked at
// the end; the server killed mid-scan shows as a latched link_lost with every channel
// unreachable in status.get.
#include <filesystem>
#include <set>

#define SPMSCAN_SOURCE_DIR \
  (std::filesystem::path(SPMSCAND_CONFIG).parent_path().parent_path().string())
#include "../drivers/test_modbus_fixture.hpp"
#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

using modbus_test::Server;

class ModbusDaemon : public DaemonTest {
 protected:
  json modbus_config(int port) const {
    const auto path = std::filesystem::path(SPMSCAND_CONFIG).parent_path() / "modbus-tcp.json";
    std::ifstream in(path);
    json c = json::parse(in, nullptr, false);
    EXPECT_FALSE(c.is_discarded()) << path << " is not JSON";
    c["driver"]["options"]["transport"]["host"] = "127.0.0.1";
    c["driver"]["options"]["transport"]["port"] = port;
    c["driver"]["options"].erase("status");  // pymodbus' input registers are all 0
    c["engine"]["period_s"] = 0.01;          // this shared VM stalls threads at times
    c["engine"]["lead_periods"] = 30;
    c["engine"]["underrun_fault_s"] = 1.0;
    c["engine"]["rt_priority"] = 0;
    c["engine"]["lock_memory"] = false;
    c["defaults"]["frame"]["lines"] = 8;  // a frame in a few seconds
    c["defaults"]["frame"]["line_rate_hz"] = 4;
    c["api"]["socket_path"] = socket_path().string();
    return c;
  }
};

TEST_F(ModbusDaemon, ScansFromTheExampleConfigAndLatchesALostLink) {
  SPMSCAN_REQUIRE_PYMODBUS();
  Server server;
  ASSERT_TRUE(server.start()) << server.log();
  ASSERT_TRUE(start(modbus_config(server.port())));
  ASSERT_FALSE(scan_frames(1, 60s).is_null());
  ASSERT_FALSE(ok("scan.stop").is_null());
  ASSERT_FALSE(
      wait_status([](const json& s) { return s["outputs"].value("parked", false); }, 30s, "parked")
          .is_null());
  // Parked as rendered; the samples in flight (the lead) reach the module just after.
  const json park = {0, {32768, 32768, 32768}};  // 0 V in ±300 V and ±10 V over 0 … 65535
  json d;
  EXPECT_TRUE(modbus_test::wait_for([&] {
    d = server.dump();
    return !d["writes"].empty() && d["writes"].back() == park;
  })) << d["writes"].back();
  ASSERT_GT(d["writes"].size(), 1000u);  // a frame's worth of samples at 1 kHz
  std::set<int> xs;
  for (const json& w : d["writes"])
    xs.insert(w[1][0].get<int>());
  EXPECT_GT(xs.size(), 50u);  // X moved through many counts

  ASSERT_FALSE(ok("scan.start").is_null());
  ASSERT_FALSE(wait_state("scanning", 30s).is_null());
  server.kill();
  const json s =
      wait_status([](const json& st) { return st.value("state", "") == "fault"; }, 30s, "fault");
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["driver"]["fault"]["kind"], "link_lost") << s.dump();
  EXPECT_EQ(s["driver"]["unreachable_channels"], json({"x", "y", "z"})) << s.dump();
  EXPECT_FALSE(s["outputs"].value("parked", true));
}

}  // namespace
}  // namespace spmscan::e2e
