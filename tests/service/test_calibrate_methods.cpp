// test_calibrate_methods.cpp: calibrate.run, calibrate.status and calibrate.cancel through the
// server — refusals that change nothing, one run at a time, cancel, and the saved profile.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "api/calibrate_job.hpp"
#include "calib_sim_player.hpp"
#include "rpc/server.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr double kRate = 10000.0;

// The sim driver (a position sensor) at kRate, the engine running, and the job on a SimPlayer.
struct SensorRig {
  explicit SensorRig(double pace = 0.0)
      : rig(true, [](config::DaemonConfig& c) {
          c.driver = "sim";
          c.setup.sample_rate_hz = kRate;
        }) {
    player = std::make_shared<SimPlayer>(kRate, pace);
    rig.ctx->calib = std::make_shared<api::CalibJob>(player);
  }
  json wait_over(std::chrono::seconds timeout = 180s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (rig.ctx->calib->busy() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
    EXPECT_FALSE(rig.ctx->calib->busy());
    return rig.call("calibrate.status");
  }
  Rig rig;
  std::shared_ptr<SimPlayer> player;
};

const json kShort = {
    {"settle_cycles", 1}, {"recorded_cycles", 1}, {"minor_turns", 4}, {"hold_s", 0.5}};

bool has_saved_profiles(const Rig& rig) {
  return rig.persistence.tunables().contains("profiles");
}

TEST(CalibrateMethods, RefusedWithoutASensorPointingToCalibrationFromImages) {
  Rig rig;  // the null driver: no position sensor
  const json e = rig.error("calibrate.run", {{"profile", "cal"}});
  EXPECT_EQ(e["code"], rpc::code::kInvalidParams);
  const std::string m = e["message"];
  EXPECT_NE(m.find("displacement sensor"), std::string::npos) << m;
  EXPECT_NE(m.find("images"), std::string::npos) << m;
  EXPECT_EQ(e["data"]["field"], "/driver");
  EXPECT_EQ(rig.call("calibrate.status")["state"], "idle");
  EXPECT_EQ(rig.call("status.get")["calibration"]["state"], "idle");
  EXPECT_FALSE(has_saved_profiles(rig));
}

TEST(CalibrateMethods, BadParamsNameTheFieldValueAndRangeAndChangeNothing) {
  Rig rig;
  struct Case {
    json params;
    std::string field;
  };
  const std::vector<Case> cases = {
      {json::object(), "/profile"},
      {{{"profile", "default"}}, "/profile"},  // a configured profile
      {{{"profile", "a/b"}}, "/profile"},
      {{{"profile", "c"}, {"axes", {"z"}}}, "/axes/0"},
      {{{"profile", "c"}, {"axes", {"x", "x"}}}, "/axes/1"},
      {{{"profile", "c"}, {"axes", json::array()}}, "/axes"},
      {{{"profile", "c"}, {"options", {{"hold_s", -1}}}}, "/options/hold_s"},
      {{{"profile", "c"}, {"options", {{"minor_turns", 1}}}}, "/options/minor_turns"},
      {{{"profile", "c"}, {"options", {{"settle_cycles", 1000}}}}, "/options/settle_cycles"},
      {{{"profile", "c"}, {"options", {{"major_hz", 0}}}}, "/options/major_hz"},
      {{{"profile", "c"}, {"options", {{"reversal_points", {0.5, 1.5}}}}},
       "/options/reversal_points/1"},
      {{{"profile", "c"}, {"options", {{"saturation_V", 400}}}}, "/options/saturation_V"},
      {{{"profile", "c"}, {"options", {{"slew_V_per_s", 1e9}}}}, "/options/slew_V_per_s"},
      {{{"profile", "c"}, {"options", {{"hold_s", 5000}}}}, "/options"},  // too many samples
      {{{"profile", "c"}, {"options", {{"bogus", 1}}}}, "/options/bogus"},
      {{{"profile", "c"}, {"extra", 1}}, "/extra"},
  };
  for (const Case& c : cases) {
    const json e = rig.error("calibrate.run", c.params);
    EXPECT_EQ(e["code"], rpc::code::kInvalidParams) << c.params.dump();
    EXPECT_EQ(e["data"]["field"], c.field) << c.params.dump() << " → " << e.dump();
    EXPECT_TRUE(e["data"].contains("value") && e["data"].contains("allowed")) << e.dump();
  }
  EXPECT_EQ(rig.call("calibrate.status")["state"], "idle");
  EXPECT_FALSE(has_saved_profiles(rig));
}

TEST(CalibrateMethods, OneAtATimeAndCancelStopsThePlayAndSavesNothing) {
  SensorRig r(2.0);  // slow plays: cancelled long before they end
  const json started = r.rig.call("calibrate.run", {{"profile", "cal"}, {"options", kShort}});
  EXPECT_EQ(started["started"], true);
  EXPECT_GT(started["duration_s"].get<double>(), 1.0);
  EXPECT_GT(started["samples"].get<double>(), kRate);
  const json again = r.rig.error("calibrate.run", {{"profile", "other"}});
  EXPECT_EQ(again["code"], rpc::code::kBusy) << again.dump();
  const json st = r.rig.call("status.get");
  EXPECT_EQ(st["calibration"]["state"], "running") << st["calibration"].dump();
  EXPECT_EQ(r.rig.call("calibrate.cancel")["cancelled"], true);
  const json s = r.wait_over(10s);
  EXPECT_EQ(s["state"], "cancelled") << s.dump();
  EXPECT_GE(r.player->stops.load(), 1);
  EXPECT_FALSE(has_saved_profiles(r.rig));
  EXPECT_EQ(r.rig.call("calibrate.cancel")["cancelled"], false);
}

TEST(CalibrateMethods, ARunSavesAProfileReadyToSelect) {
  SensorRig r;
  const json started =
      r.rig.call("calibrate.run", {{"profile", "cal"}, {"axes", {"x"}}, {"options", kShort}});
  ASSERT_EQ(started["started"], true);
  const json s = r.wait_over();
  ASSERT_EQ(s["state"], "done") << s.dump(2);
  EXPECT_EQ(s["result"]["profile"], "cal");
  EXPECT_TRUE(s["result"]["x"].is_object());
  EXPECT_FALSE(s["result"].contains("y"));
  EXPECT_EQ(r.rig.call("status.get")["calibration"]["progress"], 1.0);
  // Saved like model.profiles save, listed, and selectable; Y kept the model in use.
  const json list = r.rig.call("model.profiles", {{"action", "list"}});
  bool listed = false;
  for (const json& p : list["profiles"])
    listed = listed || (p["name"] == "cal" && p["source"] == "saved");
  EXPECT_TRUE(listed) << list.dump();
  const json before = r.rig.call("model.get");
  r.rig.call("model.profiles", {{"action", "select"}, {"name", "cal"}});
  const json m = r.rig.call("model.get");
  EXPECT_EQ(m["profile"], "cal");
  EXPECT_EQ(m["profile_modified"], false);
  EXPECT_TRUE(m["creep"]["x"].is_object());
  EXPECT_EQ(m["y"], before["y"]);
  EXPECT_NE(m["x"], before["x"]);
}

}  // namespace
}  // namespace spmscan::service_test
