// test_methods.cpp: the JSON-RPC methods through rpc::Server::handle_line on a real engine.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "codec/settings_json.hpp"
#include "model/loop.hpp"
#include "rpc/server.hpp"
#include "service_rig.hpp"

namespace spmscan::service_test {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Every tunable section of the engine's settings, to compare before and after a request.
json settings_snapshot(const engine::Engine& e) {
  const engine::Settings& s = e.settings();
  return {{"frame", api::frame_json(s)},          {"mode", api::mode_json(s.trajectory)},
          {"model", api::model_json(s)},          {"drift", api::drift_json(s.drift)},
          {"limits", api::limits_json(s.limits)}, {"window", api::window_json(s)}};
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct BadCase {
  std::string method;
  json params;
  std::string field;  // JSON path the message must start with
};

TEST(Methods, InvalidParamsNameTheFieldAndChangeNothing) {
  Rig rig;
  // One accepted change first, so that the persisted file exists and must stay as it is.
  rig.call("scan.frame.set", {{"size_y_nm", 800}});
  const std::string saved = file_text(rig.persistence.path());
  ASSERT_FALSE(saved.empty());
  const json before = settings_snapshot(*rig.engine);
  const json points = json::array({1, 2, 3});
  const std::vector<BadCase> cases = {
      {"scan.frame.set",
       {{"pixels_per_line", 0}},
       "/pixels_per_line = 0 is invalid: allowed an integer 1 … 65536"},
      {"scan.frame.set", {{"size_x_nm", "big"}}, "/size_x_nm"},
      {"scan.frame.set", {{"size_y_nm", 500}, {"zoom", 2}}, "/zoom"},
      {"scan.frame.set", {{"line_rate_hz", 2}, {"tip_speed_nm_s", 100}}, "/tip_speed_nm_s"},
      {"scan.frame.set", {{"angle_deg", 720}}, "/angle_deg"},
      {"scan.mode.set", {{"mode", "zigzag"}}, "/mode"},
      {"scan.mode.set", {{"mode", "cycloid"}, {"cycloid_radius", 0}}, "/cycloid_radius"},
      {"move.to", {{"y_nm", 0}}, "/x_nm"},
      {"move.to", {{"x_nm", 0}, {"y_nm", 0}, {"speed_nm_s", -1}}, "/speed_nm_s"},
      {"model.set", {{"x", {{"bx", -1}}}}, "/x/bx"},
      {"model.set",
       {{"hce_enabled", false}, {"minor_split_exponent", 10}},
       "/minor_split_exponent"},
      {"model.profiles", {{"action", "rename"}}, "/action"},
      {"model.profiles", {{"action", "select"}, {"name", "nope"}}, "/name"},
      {"model.profiles", {{"action", "save"}, {"name", "default"}}, "/name"},
      {"model.profiles", {{"action", "save"}, {"name", "a/b"}}, "/name"},
      {"model.fit", {{"axis", "z"}, {"drive_V", points}, {"displacement_nm", points}}, "/axis"},
      {"model.fit",
       {{"axis", "x"}, {"drive_V", json::array({1, 2, "a"})}, {"displacement_nm", points}},
       "/drive_V/2"},
      {"model.fit",
       {{"axis", "x"}, {"drive_V", points}, {"displacement_nm", {1}}},
       "/displacement_nm"},
      {"model.fit",
       {{"axis", "x"}, {"drive_V", points}, {"displacement_nm", points}},
       "/drive_V"},  // too few points for fit_loop
      {"drift.set", {{"velocity_nm_s", {{"x", 1e6}}}}, "/velocity_nm_s/x"},
      {"drift.set", {{"table", {{{"t_s", 1}}, {{"t_s", 0.5}}}}}, "/table/1/t_s"},
      {"drift.set", {{"offset_nm", {{"x", 1}}}, {"table", json::array()}}, "/offset_nm"},
      {"drift.set", {{"sensor", {{"max_step_nm", -1}}}}, "/sensor/max_step_nm"},
      {"drift.set", {{"sensor", {{"enabled", 1}}}}, "/sensor/enabled"},
      {"limits.set", {{"x", {{"max_V", 400}}}}, "/x/max_V"},
      {"limits.set", {{"rotation_slew_deg_s", 100}}, "/rotation_slew_deg_s"},
      {"limits.set", {{"y", {{"min_V", 100}, {"max_V", 50}}}}, "/y/max_V"},
      {"status.get", json::array({1}), "/"},
      {"server.info", {{"verbose", true}}, "/verbose"},
      {"state.reset", {{"all", true}}, "/all"},
  };
  for (const BadCase& c : cases) {
    const json e = rig.error(c.method, c.params);
    EXPECT_EQ(e.value("code", 0), rpc::code::kInvalidParams) << c.method << " " << e.dump();
    const std::string message = e.value("message", "");
    EXPECT_EQ(message.rfind(c.field, 0), 0u) << c.method << ": " << message;
    EXPECT_NE(message.find("allowed"), std::string::npos) << message;
    EXPECT_EQ(settings_snapshot(*rig.engine), before) << c.method << " " << c.params.dump();
    EXPECT_EQ(file_text(rig.persistence.path()), saved) << c.method;
  }
}

TEST(Methods, HardLimitIsNamedInTheError) {
  Rig rig;
  const json e = rig.error("limits.set", {{"x", {{"max_V", 400}}}});
  EXPECT_EQ(e.value("message", ""),
            "/x/max_V = 400 is invalid: allowed ≤ 300 V (the hard limit) "
            "(the limits may only narrow the configured hard limits)");
  EXPECT_EQ(e["data"]["field"], "/x/max_V");
}

TEST(Methods, FrameBeyondTheCompensableRangeIsKRange) {
  Rig rig;
  const json before = settings_snapshot(*rig.engine);
  // ±1100 nm of targets (overscan included) against the loop's ±953.9 nm.
  const json e = rig.error("scan.frame.set", {{"size_x_nm", 2000}});
  EXPECT_EQ(e.value("code", 0), rpc::code::kRange) << e.dump();
  EXPECT_EQ(settings_snapshot(*rig.engine), before);
  EXPECT_FALSE(fs::exists(rig.persistence.path()));
}

TEST(Methods, FrameSetIsAPartialUpdate) {
  Rig rig;
  const json before = rig.call("scan.frame.get");
  const json r = rig.call("scan.frame.set", {{"size_x_nm", 500}, {"angle_deg", 30}});
  EXPECT_GT(r.value("settings_version", 0), 1);
  json expected = before;
  expected["size_x_nm"] = 500;
  expected["angle_deg"] = 30;
  const json after = rig.call("scan.frame.get");
  for (const auto& [key, v] : expected.items()) {
    EXPECT_NEAR(after[key].get<double>(), v.get<double>(), 1e-9) << key;
  }
  EXPECT_EQ(r["frame"], after);
  // Tip speed replaces the line rate; both are reported, the unused one as 0.
  rig.call("scan.frame.set", {{"tip_speed_nm_s", 2000}});
  const json speed = rig.call("scan.frame.get");
  EXPECT_EQ(speed["line_rate_hz"], 0.0);
  EXPECT_EQ(speed["tip_speed_nm_s"], 2000.0);
  EXPECT_EQ(speed["pixels_per_line"], before["pixels_per_line"]);
  // Persisted: a new start picks it up.
  const json file = json::parse(file_text(rig.persistence.path()));
  EXPECT_EQ(file["frame"]["size_x_nm"], 500.0);
  EXPECT_EQ(file["frame"]["tip_speed_nm_s"], 2000.0);
}

TEST(Methods, LimitsSetNarrowsButCannotWiden) {
  Rig rig;
  // The compulsory correction drives to the saturation point bx = 299.9 V: room is tight.
  rig.call("limits.set", {{"x", {{"max_V", 299.95}, {"min_V", -299.95}}}});
  json l = rig.call("limits.get");
  EXPECT_EQ(l["limits"]["x"]["max_V"], 299.95);
  EXPECT_EQ(l["hard"]["x"]["max_V"], 300.0);
  EXPECT_EQ(l["limits"]["y"]["max_V"], 300.0);
  // Back up to the hard limit is allowed, beyond it not.
  rig.call("limits.set", {{"x", {{"max_V", 300}}}});
  const json e = rig.error("limits.set", {{"x", {{"max_V", 300.5}}}});
  EXPECT_EQ(e.value("code", 0), rpc::code::kInvalidParams);
  l = rig.call("limits.get");
  EXPECT_EQ(l["limits"]["x"]["max_V"], 300.0);
  EXPECT_EQ(l["limits"]["x"]["min_V"], -299.95);
  // Narrowing below what the frame needs is the engine's range refusal.
  const json r = rig.error("limits.set", {{"x", {{"max_V", 5}, {"min_V", -5}}}});
  EXPECT_EQ(r.value("code", 0), rpc::code::kRange) << r.dump();
}

TEST(Methods, StateResetDropsTheFileAndReturnsToTheDefaults) {
  Rig rig;
  rig.call("scan.frame.set", {{"size_x_nm", 600}});
  rig.call("model.set", {{"hce_enabled", false}});
  ASSERT_TRUE(fs::exists(rig.persistence.path()));
  rig.call("state.reset");
  EXPECT_FALSE(fs::exists(rig.persistence.path()));
  EXPECT_EQ(rig.call("scan.frame.get")["size_x_nm"], 1000.0);
  EXPECT_EQ(rig.call("model.get")["hce_enabled"], true);
}

TEST(Methods, ModelProfilesSaveSelectDelete) {
  Rig rig;
  json x = api::model_json(rig.engine->settings())["x"];
  x["a"] = 32.0;  // smaller a moves the saturation drive (2020:23) past the ±300 V limits
  rig.call("model.set", {{"x", x}});
  EXPECT_EQ(rig.call("model.get")["profile_modified"], true);
  rig.call("model.profiles", {{"action", "save"}, {"name", "warm"}, {"description", "330 K"}});
  json list = rig.call("model.profiles", {{"action", "list"}});
  EXPECT_EQ(list["selected"], "warm");
  ASSERT_EQ(list["profiles"].size(), 2u);
  EXPECT_EQ(list["profiles"][1]["name"], "warm");
  EXPECT_EQ(list["profiles"][1]["source"], "saved");
  EXPECT_EQ(rig.call("model.get")["profile_modified"], false);
  // The selected one cannot go; after selecting another it can.
  EXPECT_EQ(rig.error("model.profiles", {{"action", "delete"}, {"name", "warm"}})["code"],
            rpc::code::kBusy);
  rig.call("model.profiles", {{"action", "select"}, {"name", "default"}});
  EXPECT_EQ(rig.call("model.get")["x"]["a"], 31.26);
  rig.call("model.profiles", {{"action", "select"}, {"name", "warm"}});
  EXPECT_EQ(rig.call("model.get")["x"]["a"], 32.0);
  rig.call("model.profiles", {{"action", "select"}, {"name", "default"}});
  rig.call("model.profiles", {{"action", "delete"}, {"name", "warm"}});
  EXPECT_EQ(rig.call("model.profiles", {{"action", "list"}})["profiles"].size(), 1u);
  EXPECT_EQ(rig.error("model.profiles", {{"action", "delete"}, {"name", "default"}})["code"],
            rpc::code::kInvalidParams);
}

TEST(Methods, TunablesSurviveARestart) {
  TempDir keep;
  std::string saved;
  {
    Rig rig;
    rig.call("scan.frame.set", {{"size_x_nm", 700}, {"lines", 64}});
    rig.call("scan.mode.set", {{"mode", "raster_idle"}});
    rig.call("drift.set", {{"velocity_nm_s", {{"x", 0.5}, {"y", -0.25}}}});
    rig.call("drift.set", {{"sensor", {{"enabled", false}, {"max_step_nm", 2}}}});
    rig.call("limits.set", {{"z", {{"max_V", 5}}}});
    saved = file_text(rig.persistence.path());
  }
  std::ofstream(keep.path() + "/tunables.json") << saved;
  config::DaemonConfig cfg = rig_config(keep.path());
  api::Persistence p(keep.path());
  std::vector<std::string> warnings;
  const engine::Settings s = api::initial_settings(cfg, p, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_DOUBLE_EQ(s.window.size_x_nm, 700);
  EXPECT_EQ(s.trajectory.frame.lines, 64);
  EXPECT_EQ(s.trajectory.mode, ScanMode::kRasterIdle);
  EXPECT_DOUBLE_EQ(s.drift.velocity_nm_s.y, -0.25);
  EXPECT_FALSE(s.drift_sensor.enabled);
  EXPECT_DOUBLE_EQ(s.drift_sensor.max_step_nm, 2);
  EXPECT_DOUBLE_EQ(s.limits.channel[2].max_V, 5);
}

TEST(Methods, DriftShowsSettingsAndComponents) {
  Rig rig;
  rig.call("drift.set", {{"offset_nm", {{"x", 3}, {"y", 4}}}});
  const json d = rig.call("drift.get");
  ASSERT_EQ(d["table"].size(), 1u);
  EXPECT_EQ(d["table"][0], json({{"t_s", 0.0}, {"x_nm", 3.0}, {"y_nm", 4.0}}));
  for (const char* key : {"components", "requested", "applied", "saturated"}) {
    EXPECT_TRUE(d.contains(key)) << key;
  }
  EXPECT_TRUE(d["components"].contains("thermal"));
  EXPECT_TRUE(d["components"].contains("sensor"));
  EXPECT_EQ(d["sensor"],
            json({{"enabled", true}, {"max_step_nm", 5.0}, {"max_velocity_nm_s", 1.0}}));
  EXPECT_EQ(d["sensor_estimate"]["on"], false);  // the rig's driver has no sensor
}

TEST(Methods, ModelFitIdentifiesTheLoopAndApplies) {
  Rig rig;
  LoopParams truth = rig.cfg.profiles.at("default").loops[0];
  truth.a = 40.0;
  truth.dalpha1_rad = truth.dalpha2_rad = 0.0;  // the 1995 model has no phase shifts
  const auto loop = Loop::make(truth);
  ASSERT_TRUE(loop.ok());
  json drive = json::array(), displacement = json::array();
  for (int i = 0; i < 1200; ++i) {  // two turns of the limit cycle, in time order
    const auto p = loop->at(2.0 * M_PI * i / 600.0);
    drive.push_back(p.x);
    displacement.push_back(p.y);
  }
  const json r = rig.call("model.fit", {{"axis", "y"},
                                        {"drive_V", drive},
                                        {"displacement_nm", displacement},
                                        {"model", "1995"},
                                        {"m", 1},
                                        {"n", 5},
                                        {"apply", true}});
  EXPECT_NEAR(r["loop"]["a"].get<double>(), 40.0, 0.4) << r.dump();
  EXPECT_NEAR(r["loop"]["by"].get<double>(), 953.9, 1.0);
  EXPECT_EQ(r["applied"], true);
  const json m = rig.call("model.get");
  EXPECT_NEAR(m["y"]["a"].get<double>(), 40.0, 0.4);
  EXPECT_EQ(m["x"]["a"], 31.26);
  const json cap = rig.error("model.fit", {{"axis", "x"},
                                           {"drive_V", std::vector<double>(200001, 0.0)},
                                           {"displacement_nm", std::vector<double>(3, 0.0)}});
  EXPECT_NE(cap.value("message", "").find("200000"), std::string::npos) << cap.dump();
}

TEST(Methods, InfoAndStatus) {
  Rig rig;
  const json info = rig.call("server.info");
  EXPECT_EQ(info["name"], "spmscand");
  EXPECT_EQ(info["driver"]["name"], "null");
  EXPECT_EQ(info["voltage_reference"], "amplifier_output");
  EXPECT_EQ(info["sample_rate_hz"], 1e5);
  EXPECT_TRUE(info["rt"].contains("memory_reason"));
  const json s = rig.call("status.get");
  EXPECT_EQ(s["state"], "idle");
  EXPECT_EQ(s["fault"]["latched"], false);
  EXPECT_EQ(s["wake_latency"]["bin_us"], 1);
  EXPECT_EQ(s["wake_latency"]["range_us"], spmscan::rt::kLatencyRangeUs);
  // Only the non-zero bins, as [late_us, count]; their counts and the overflow sum to count.
  std::uint64_t sum = s["wake_latency"]["overflow"].get<std::uint64_t>();
  for (const json& b : s["wake_latency"]["bins"]) {
    ASSERT_EQ(b.size(), 2u) << b;
    EXPECT_GT(b[1].get<std::uint64_t>(), 0u) << b;
    sum += b[1].get<std::uint64_t>();
  }
  EXPECT_EQ(sum, s["wake_latency"]["count"].get<std::uint64_t>());
  EXPECT_TRUE(s["wake_latency"].contains("p999_us"));
  EXPECT_EQ(s["outputs"]["amplifier_enable"], false);
  EXPECT_TRUE(s["true_position"].is_null());  // the null driver has none
}

TEST(Methods, StateConflictsAndFaults) {
  Rig rig(true);
  EXPECT_EQ(rig.error("scan.resume")["code"], rpc::code::kBusy);
  EXPECT_EQ(rig.error("fault.reset")["code"], rpc::code::kBusy);
  EXPECT_EQ(rig.call("emergency_stop"), true);
  bool fault = false;
  for (int i = 0; i < 5000 && !fault; ++i) {
    fault = rig.call("status.get")["state"] == "fault";
    if (!fault) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(fault);
  EXPECT_EQ(rig.error("scan.start")["code"], rpc::code::kFault);
  EXPECT_EQ(rig.error("move.to", {{"x_nm", 0}, {"y_nm", 0}})["code"], rpc::code::kFault);
}

}  // namespace
}  // namespace spmscan::service_test

namespace spmscan::service_test {
namespace {

TEST(Reload, NewHardLimitsNarrowAndDefaultsApplyWhereNotOverridden) {
  Rig rig;
  rig.call("limits.set", {{"z", {{"max_V", 5}}}});
  rig.call("scan.frame.set", {{"lines", 64}});
  config::DaemonConfig fresh = rig_config(rig.dir.path());
  fresh.hard_limits.channel[0].max_V = 299.95;
  fresh.hard_limits.channel[2].max_V = 4;
  fresh.defaults.window.size_x_nm = 800;  // frame is overridden: stays
  fresh.defaults.hce_enabled = false;     // not overridden: taken
  std::vector<std::string> notes;
  const auto r = api::reload(*rig.ctx, fresh, &notes);
  ASSERT_TRUE(r.ok()) << r.error().message();
  const engine::Settings& s = rig.engine->settings();
  EXPECT_DOUBLE_EQ(s.limits.channel[0].max_V, 299.95);
  EXPECT_DOUBLE_EQ(s.limits.channel[2].max_V, 4);  // the persisted 5 V clamped
  EXPECT_DOUBLE_EQ(s.window.size_x_nm, 1000);
  EXPECT_EQ(s.trajectory.frame.lines, 64);
  EXPECT_FALSE(s.hce_enabled);
  EXPECT_DOUBLE_EQ(rig.cfg.hard_limits.channel[0].max_V, 299.95);
  EXPECT_EQ(rig.error("limits.set", {{"x", {{"max_V", 300}}}})["code"], rpc::code::kInvalidParams);
}

TEST(Reload, RefusedReloadChangesNothing) {
  Rig rig;
  const json before = settings_snapshot(*rig.engine);
  config::DaemonConfig fresh = rig_config(rig.dir.path());
  fresh.hard_limits.channel[0] = {-100, 100, 2e5, 0};  // the frame needs ±299.9 V
  fresh.defaults.hce_enabled = false;
  const auto r = api::reload(*rig.ctx, fresh);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "frame");
  EXPECT_EQ(settings_snapshot(*rig.engine), before);
  EXPECT_DOUBLE_EQ(rig.cfg.hard_limits.channel[0].max_V, 300);
}

}  // namespace
}  // namespace spmscan::service_test
