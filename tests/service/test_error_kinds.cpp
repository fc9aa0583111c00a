// test_error_kinds.cpp: each kind of engine refusal reaches the wire with its documented code.
#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "rpc/server.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;

// Waits (≤ 5 s) until status.get reports `state`.
bool wait_state(Rig& rig, const std::string& state) {
  for (int i = 0; i < 5000; ++i) {
    if (rig.call("status.get")["state"] == state) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// kInvalid made by the engine (not by the JSON reader): the correction's ramp is faster than
// the slew limit a narrowed limits.set leaves.
TEST(ErrorKinds, EngineInvalidIsInvalidParams) {
  Rig rig;
  const json e = rig.error("limits.set", {{"x", {{"slew_V_per_s", 500}}}});
  EXPECT_EQ(e.value("code", 0), rpc::code::kInvalidParams) << e.dump();
  EXPECT_EQ(e["data"]["field"], "correction.slew_v_per_s") << e.dump();
}

// kRange from the three places that make it: the voltage limits (frame_range), the
// compensable range of the loops (the snapshot's drift limiter), and move.to's path.
TEST(ErrorKinds, RangeFromEachSiteIsKRange) {
  Rig rig;
  const json volts = rig.error("limits.set", {{"x", {{"max_V", 5}, {"min_V", -5}}}});
  EXPECT_EQ(volts.value("code", 0), rpc::code::kRange) << volts.dump();
  EXPECT_EQ(volts["data"]["field"], "frame");
  const json loops = rig.error("scan.frame.set", {{"size_x_nm", 2000}});
  EXPECT_EQ(loops.value("code", 0), rpc::code::kRange) << loops.dump();
  EXPECT_EQ(loops["data"]["field"], "frame");
  EXPECT_NE(loops.value("message", "").find("model.loops[0]"), std::string::npos) << loops.dump();
  const json tall = rig.error("scan.frame.set", {{"size_y_nm", 2000}});
  EXPECT_NE(tall.value("message", "").find("model.loops[1]"), std::string::npos) << tall.dump();
  const json move = rig.error("move.to", {{"x_nm", 5000}, {"y_nm", 0}});
  EXPECT_EQ(move.value("code", 0), rpc::code::kRange) << move.dump();
  EXPECT_EQ(move["data"]["field"], "/x_nm");
}

// kBusy: the model and the trajectory cannot change while a scan runs.
TEST(ErrorKinds, ChangeWhileScanningIsKBusy) {
  Rig rig(true);
  rig.call("scan.start");
  const json model = rig.error("model.set", {{"minor_split_exponent", 2.0}});
  EXPECT_EQ(model.value("code", 0), rpc::code::kBusy) << model.dump();
  EXPECT_EQ(model["data"]["value"], "changed");
  const json frame = rig.error("scan.frame.set", {{"pixels_per_line", 64}});
  EXPECT_EQ(frame.value("code", 0), rpc::code::kBusy) << frame.dump();
  // A state refusal that is not a fault is kBusy too.
  EXPECT_EQ(rig.error("scan.resume")["code"], rpc::code::kBusy);
  rig.call("scan.stop");
}

// kFault: every state refusal while a fault is latched, scan.stop included; fault.reset is the
// one way out, and a fault.reset without a fault is kBusy.
TEST(ErrorKinds, StateRefusalInFaultIsKFault) {
  Rig rig(true);
  EXPECT_EQ(rig.error("fault.reset")["code"], rpc::code::kBusy);
  rig.call("emergency_stop");
  ASSERT_TRUE(wait_state(rig, "fault"));
  EXPECT_EQ(rig.error("scan.stop")["code"], rpc::code::kFault);
  EXPECT_EQ(rig.error("scan.pause")["code"], rpc::code::kFault);
}

}  // namespace
}  // namespace spmscan::service_test
