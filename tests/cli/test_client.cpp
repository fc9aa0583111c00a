// test_client.cpp: the spmscan client subcommands against a fake spmscand — the method and
// params each sends, its output, error replies and connection failures.
#include <gtest/gtest.h>

#include <cstdlib>

#include "test_client_fixture.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
using testing_cli::FakeDaemon;
using testing_cli::Outcome;
using Client = testing_cli::ClientFixture;

// One subcommand and the one request it must send; params null: none sent.
struct Mapping {
  std::vector<std::string> args;
  std::string method;
  json params;
};

// Runs `m.args` and checks the daemon saw exactly one request, the expected one.
void expect_request(const Client& t, const testing_cli::FakeDaemon& d, const Mapping& m,
                    std::size_t before) {
  const std::vector<json> reqs = d.requests();
  std::string cmd;
  for (const auto& a : m.args)
    cmd += a + " ";
  ASSERT_EQ(reqs.size(), before + 1) << cmd;
  const json& r = reqs.back();
  EXPECT_EQ(r["jsonrpc"], "2.0") << cmd;
  EXPECT_TRUE(r["id"].is_number_integer()) << cmd;
  EXPECT_EQ(r["method"], m.method) << cmd;
  if (m.params.is_null()) {
    EXPECT_FALSE(r.contains("params")) << cmd << r.dump();
  } else {
    EXPECT_EQ(r["params"], m.params) << cmd;
  }
  (void)t;
}

TEST_F(Client, FrameSetSendsOnlyTheMembersGiven) {
  const Outcome r = client({"scan", "frame", "set", "--size-x-nm", "500", "--angle-deg", "30"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  expect_request(*this, *daemon_,
                 {{}, "scan.frame.set", json{{"size_x_nm", 500}, {"angle_deg", 30}}}, 0);
  EXPECT_EQ(r.out, "ok\n");  // a null result
}

TEST_F(Client, EverySubcommandSendsItsMethodAndParams) {
  write("loop.json", R"({"a": 32.6, "bx": 300, "by": 955, "m": 3, "n": 1})");
  write("points.csv", "# sweep\ndisplacement_nm,drive_V\n-950,-300\n0.5,0\n951,300\n");
  write("drift.csv", "t_s x_nm y_nm\n0 0 0\n10 1.5 -2\n");
  const std::vector<Mapping> table = {
      {{"info"}, "server.info", nullptr},
      {{"status"}, "status.get", nullptr},
      {{"scan", "start"}, "scan.start", nullptr},
      {{"scan", "stop"}, "scan.stop", nullptr},
      {{"scan", "pause"}, "scan.pause", nullptr},
      {{"scan", "resume"}, "scan.resume", nullptr},
      {{"scan", "frame"}, "scan.frame.get", nullptr},
      {{"scan", "frame", "get"}, "scan.frame.get", nullptr},
      {{"scan", "frame", "set", "--lines", "128", "--tip-speed-nm-s", "2000", "--overscan", "0.05"},
       "scan.frame.set",
       {{"lines", 128}, {"tip_speed_nm_s", 2000}, {"overscan", 0.05}}},
      {{"scan", "mode"}, "scan.mode.get", nullptr},
      {{"scan", "mode", "raster"}, "scan.mode.set", {{"mode", "raster"}}},
      {{"scan", "mode", "spiral", "--spiral-turns", "16", "--spiral-linear-speed", "off"},
       "scan.mode.set",
       {{"mode", "spiral"}, {"spiral_turns", 16}, {"spiral_constant_linear_speed", false}}},
      {{"scan", "mode", "cycloid", "--cycloid-radius", "0.2"},
       "scan.mode.set",
       {{"mode", "cycloid"}, {"cycloid_radius", 0.2}}},
      {{"move", "100", "-50.5", "--speed", "200", "--settle-s", "0.1"},
       "move.to",
       {{"x_nm", 100}, {"y_nm", -50.5}, {"speed_nm_s", 200}, {"settle_s", 0.1}}},
      {{"move", "0", "0", "--approach-deg", "90", "--approach-nm", "20"},
       "move.to",
       {{"x_nm", 0}, {"y_nm", 0}, {"approach_deg", 90}, {"approach_nm", 20}}},
      {{"model", "get"}, "model.get", nullptr},
      {{"model", "set", "--hce", "off", "--minor-split-exponent", "2"},
       "model.set",
       {{"hce_enabled", false}, {"minor_split_exponent", 2}}},
      {{"model", "set", "--x-file", file("loop.json").string()},
       "model.set",
       {{"x", {{"a", 32.6}, {"bx", 300}, {"by", 955}, {"m", 3}, {"n", 1}}}}},
      {{"model", "profiles", "list"}, "model.profiles", {{"action", "list"}}},
      {{"model", "profiles", "select", "fast"},
       "model.profiles",
       {{"action", "select"}, {"name", "fast"}}},
      {{"model", "profiles", "save", "mine", "--description", "after the bake-out"},
       "model.profiles",
       {{"action", "save"}, {"name", "mine"}, {"description", "after the bake-out"}}},
      {{"model", "profiles", "delete", "old"},
       "model.profiles",
       {{"action", "delete"}, {"name", "old"}}},
      {{"model", "fit", "--axis", "y", "--csv", file("points.csv").string(), "--apply"},
       "model.fit",
       {{"axis", "y"},
        {"drive_V", {-300, 0, 300}},
        {"displacement_nm", {-950, 0.5, 951}},
        {"apply", true}}},
      {{"model", "fit", "--axis", "x", "--csv", file("points.csv").string(), "--model", "1995",
        "--m", "3"},
       "model.fit",
       {{"axis", "x"},
        {"drive_V", {-300, 0, 300}},
        {"displacement_nm", {-950, 0.5, 951}},
        {"apply", false},
        {"model", "1995"},
        {"m", 3}}},
      {{"drift", "get"}, "drift.get", nullptr},
      {{"drift", "set", "--velocity-x-nm-s", "0.5", "--offset-y-nm", "-3"},
       "drift.set",
       {{"velocity_nm_s", {{"x", 0.5}}}, {"offset_nm", {{"y", -3}}}}},
      {{"drift", "set", "--table-csv", file("drift.csv").string()},
       "drift.set",
       {{"table",
         {{{"t_s", 0}, {"x_nm", 0}, {"y_nm", 0}}, {{"t_s", 10}, {"x_nm", 1.5}, {"y_nm", -2}}}}}},
      {{"limits", "get"}, "limits.get", nullptr},
      {{"limits", "set", "--x-max-V", "100", "--z-park-V", "-1", "--rotation-slew-deg-s", "10"},
       "limits.set",
       {{"x", {{"max_V", 100}}}, {"z", {{"park_V", -1}}}, {"rotation_slew_deg_s", 10}}},
      {{"state", "reset"}, "state.reset", nullptr},
      {{"fault", "reset"}, "fault.reset", nullptr},
      {{"estop"}, "emergency_stop", nullptr},
      {{"call", "scan.mode.set", R"({"mode": "circle"})"}, "scan.mode.set", {{"mode", "circle"}}},
      {{"call", "status.get"}, "status.get", nullptr},
  };
  for (const Mapping& m : table) {
    const std::size_t before = daemon_->requests().size();
    const Outcome r = client(m.args);
    EXPECT_EQ(r.exit_code, 0) << m.args[0] << ": " << r.err;
    expect_request(*this, *daemon_, m, before);
  }
}

TEST_F(Client, InvalidInputIsRefusedBeforeConnecting) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"scan", "frame", "set"},
           {"model", "set"},
           {"drift", "set"},
           {"limits", "set"},
           {"model", "profiles", "select"},
           {"model", "set", "--x-file", file("absent.json").string()},
           {"call", "status.get", "{not json"},
           {"call", "status.get", "5"},
           {"scan", "mode", "zigzag"},
           {"scan", "mode", "--spiral-turns", "3"},
           {"model", "profiles", "select", "a", "--description", "b"},
           {"drift", "set", "--offset-x-nm", "1", "--table-csv", "t.csv"},
       }) {
    const Outcome r = client(args);
    expect_usage_error(r, {});
  }
  EXPECT_TRUE(daemon_->requests().empty());
  expect_usage_error(client({"scan", "frame", "set"}), {"--size-x-nm", "--line-rate-hz"});
  expect_usage_error(client({"model", "set", "--x-file", file("absent.json").string()}),
                     {"--x-file", "absent.json", "No such file"});
}

TEST_F(Client, JsonOutputIsTheRawResult) {
  const json status = {{"state", "scanning"},
                       {"frame", 3},
                       {"frame_progress", 0.25},
                       {"output_V", {1.5, -2, 0}},
                       {"drift", {{"applied", {{"x_nm", 0.5}, {"y_nm", -1}}}}},
                       {"fault", "none"}};
  daemon_->result("status.get", status);
  const Outcome r = client({"status", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), status);

  // The human form: one aligned line per leaf, nested keys joined by dots.
  const Outcome h = client({"status"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(h.out.find("drift.applied.x_nm  0.5\n"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("output_V            [1.5, -2, 0]\n"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("state               scanning\n"), std::string::npos) << h.out;
}

TEST_F(Client, InvalidParamsErrorExitsTwoWithTheMessage) {
  daemon_->error("scan.frame.set", -32602, "/size_x_nm = -5: allowed a number > 0 nm");
  const Outcome r = client({"scan", "frame", "set", "--size-x-nm", "-5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error -32602: /size_x_nm = -5: allowed a number > 0 nm\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(Client, OtherErrorsExitOne) {
  daemon_->error("scan.start", -32002, "a fault is latched (emergency stop): fault.reset first");
  const Outcome r = client({"scan", "start", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "error -32002: a fault is latched (emergency stop): fault.reset first\n");
  daemon_->error("no.such", -32601, "method not found: no.such");
  EXPECT_EQ(client({"call", "no.such"}).exit_code, 1);
}

TEST_F(Client, MissingSocketExitsOneNamingThePath) {
  const std::string path = file("nowhere.sock").string();
  const Outcome r = run({"info", "--socket", path});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "spmscan: cannot connect to " + path +
                       ": No such file or directory (is spmscand running?)\n");
}

TEST_F(Client, SocketFromEnvironmentAndRuntimeDirectory) {
  daemon_->result("server.info", {{"version", "0.1.0"}});
  ASSERT_EQ(setenv("SPMSCAN_SOCKET", socket_.c_str(), 1), 0);
  const Outcome env = run({"info"});
  unsetenv("SPMSCAN_SOCKET");
  EXPECT_EQ(env.exit_code, 0) << env.err;
  EXPECT_EQ(env.out, "version  0.1.0\n");

  // spmscand.sock in $RUNTIME_DIRECTORY (its first entry), as systemd sets it.
  ASSERT_EQ(setenv("RUNTIME_DIRECTORY", (dir_.string() + ":/elsewhere").c_str(), 1), 0);
  const Outcome rd = run({"info"});
  unsetenv("RUNTIME_DIRECTORY");
  EXPECT_EQ(rd.exit_code, 0) << rd.err;
  EXPECT_EQ(methods(), (std::vector<std::string>{"server.info", "server.info"}));
}

TEST_F(Client, NotificationsAndStaleRepliesBeforeTheReplyAreSkipped) {
  daemon_->script("server.info", [](const json& req) {
    return std::vector<json>{
        FakeDaemon::notification("status.update", {{"frame", 1}}),
        {{"jsonrpc", "2.0"}, {"id", 999}, {"result", "a reply to someone else"}},
        FakeDaemon::notification("status.update", {{"frame", 2}}),
        FakeDaemon::reply(req, {{"version", "0.1.0"}, {"driver", "sim"}}),
    };
  });
  const Outcome r = client({"info", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), (json{{"version", "0.1.0"}, {"driver", "sim"}}));
}

TEST_F(Client, NoReplyTimesOut) {
  daemon_->script("status.get", [](const json&) { return std::vector<json>{}; });
  const Outcome r = client({"status", "--timeout", "0.2"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no reply to status.get"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(socket_.string()), std::string::npos) << r.err;
}

TEST_F(Client, GarbledReplyNamesTheSocket) {
  daemon_->script("status.get", [](const json&) { return std::vector<json>{"not json {"}; });
  // A JSON string is valid JSON: a reply must be an object holding result or error.
  const Outcome r = client({"status"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(socket_.string()), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spmscan
