// test_client_wait.cpp: the client's subscriptions against a fake spmscand — `scan start --wait`,
// `status --watch`, Ctrl-C — and the Python example client.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_client_fixture.hpp"

namespace spmscan {
namespace {

using nlohmann::json;
using testing_cli::FakeDaemon;
using testing_cli::Outcome;
using Client = testing_cli::ClientFixture;

// status.subscribe answered by its reply and then `updates`, one status.update each.
void subscribe_with(FakeDaemon& d, std::vector<json> updates) {
  d.script("status.subscribe", [updates](const json& req) {
    std::vector<json> out = {FakeDaemon::reply(req, nullptr)};
    for (const json& u : updates)
      out.push_back(FakeDaemon::notification("status.update", u));
    return out;
  });
}

// A status.update's params as docs/api.md has them: the scan's place under "scan".
json scan_update(json scan, const std::string& state = "") {
  json u = {{"scan", std::move(scan)}};
  if (!state.empty()) u["state"] = state;
  return u;
}

TEST_F(Client, StartWaitFollowsOneFrameAndSummarizes) {
  subscribe_with(*daemon_,
                 {
                     // The first push may still hold the previous scan's count.
                     scan_update({{"frame", 7}, {"line", 0}, {"progress", 0.9}}, "correcting"),
                     scan_update({{"frame", 0}, {"progress", 0.05}}, "scanning"),
                     scan_update({{"progress", 0.25}, {"line", 64}}),
                     scan_update({{"progress", 0.61}, {"line", 156}}),
                     scan_update({{"frame", 1}, {"progress", 0.01}, {"line", 2}}),
                     scan_update({{"frame", 2}}),  // not read: the wait ends at the first frame
                 });
  const Outcome r = client({"scan", "start", "--wait", "--json", "--rate-hz", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(methods(), (std::vector<std::string>{"scan.start", "status.subscribe"}));
  EXPECT_EQ(daemon_->requests()[1]["params"], (json{{"rate_hz", 20}}));
  // stderr is a file here: a line per 10 % instead of a bar.
  EXPECT_EQ(r.err, "frame 1: 20 %  (line 64)\nframe 1: 60 %  (line 156)\nframe 1: 100 %\n");
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["outcome"], "complete");
  EXPECT_EQ(summary["frames_completed"], 1);
  EXPECT_EQ(summary["state"], "scanning");
  EXPECT_EQ(summary["line"], 2);
}

TEST_F(Client, StartWaitForSeveralFrames) {
  subscribe_with(*daemon_, {
                               scan_update({{"frame", 0}, {"progress", 0.0}}, "scanning"),
                               scan_update({{"frame", 1}, {"progress", 0.5}}),
                               scan_update({{"frame", 2}, {"progress", 0.0}}),
                           });
  const Outcome r = client({"scan", "start", "--wait", "--frames", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outcome           complete\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames_completed  2\n"), std::string::npos) << r.out;
}

TEST_F(Client, StartWaitEndsWithTheScanOnAFault) {
  subscribe_with(*daemon_, {
                               scan_update({{"frame", 0}, {"progress", 0.3}}, "scanning"),
                               {{"state", "fault"},
                                {"fault", {{"latched", true}, {"text", "emergency stop"}}}},
                           });
  const Outcome r = client({"scan", "start", "--wait", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["outcome"], "fault");
  EXPECT_EQ(summary["frames_completed"], 0);
  EXPECT_NE(r.err.find("fault emergency stop"), std::string::npos) << r.err;
}

TEST_F(Client, StartWaitEndsWhenTheScanIsStopped) {
  subscribe_with(*daemon_, {
                               {{"state", "idle"}},  // before scan.start took effect
                               scan_update({{"frame", 0}, {"progress", 0.3}}, "scanning"),
                               {{"state", "parking"}},
                           });
  const Outcome r = client({"scan", "start", "--wait", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(json::parse(r.out)["outcome"], "stopped");
}

TEST_F(Client, StartWaitInterruptedPrintsTheSummary) {
  subscribe_with(*daemon_, {scan_update({{"frame", 0}, {"progress", 0.4}}, "scanning")});
  const pid_t pid =
      spawn({SPMSCAN_CLI, "scan", "start", "--wait", "--json", "--socket", socket_.string()});
  // The client catches SIGINT before it subscribes.
  daemon_->wait_for("status.subscribe");
  ASSERT_EQ(kill(pid, SIGINT), 0);
  const Outcome r = finish(pid);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["outcome"], "interrupted");
  EXPECT_EQ(summary["frames_completed"], 0);
}

TEST_F(Client, StatusWatchPrintsEachUpdate) {
  subscribe_with(*daemon_, {{{"state", "idle"}, {"heartbeat", 10}},
                            {{"heartbeat", 11}},
                            {{"heartbeat", 12}, {"state", "moving"}}});
  const Outcome r = client({"status", "--watch", "--json", "--count", "3", "--rate-hz", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(daemon_->requests()[0]["params"], (json{{"rate_hz", 5}}));
  EXPECT_EQ(r.out,
            "{\"heartbeat\":10,\"state\":\"idle\"}\n{\"heartbeat\":11}\n"
            "{\"heartbeat\":12,\"state\":\"moving\"}\n");
  // Without --json and not on a terminal: the changed fields of each update, aligned.
  const Outcome h = client({"status", "--watch", "--count", "2"});
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_EQ(h.out, "heartbeat  10\nstate      idle\n\nheartbeat  11\n\n");
}

// The example client of docs/clients, run by the system's Python against the same fake.
class PythonClient : public Client {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kPython)) GTEST_SKIP() << kPython << " is not installed";
    Client::SetUp();
  }
  Outcome python(std::vector<std::string> args) const {
    args.insert(args.begin(), {kPython, script().string(), "--socket", socket_.string()});
    return finish(spawn(args));
  }
  static std::filesystem::path script() {
    return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "docs" /
           "clients" / "spmscan_client.py";
  }
  static constexpr const char* kPython = "/usr/bin/python3";
};

TEST_F(PythonClient, CallsAMethodAndPrintsItsResult) {
  daemon_->script("status.get", [](const json& req) {
    return std::vector<json>{FakeDaemon::notification("status.update", {{"frame", 1}}),
                             FakeDaemon::reply(req, {{"state", "idle"}, {"frame", 0}})};
  });
  const Outcome r = python({"status.get"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), (json{{"state", "idle"}, {"frame", 0}}));
  EXPECT_FALSE(daemon_->requests()[0].contains("params"));

  const Outcome p = python({"scan.frame.set", R"({"size_x_nm": 500})"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(daemon_->requests()[1]["method"], "scan.frame.set");
  EXPECT_EQ(daemon_->requests()[1]["params"], (json{{"size_x_nm", 500}}));
}

TEST_F(PythonClient, ReportsAnErrorReply) {
  daemon_->error("scan.frame.set", -32602, "/size_x_nm = -5: allowed a number > 0 nm");
  const Outcome r = python({"scan.frame.set", R"({"size_x_nm": -5})"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "error -32602: /size_x_nm = -5: allowed a number > 0 nm\n");
}

TEST_F(PythonClient, SubscribesAndPrintsUpdates) {
  subscribe_with(*daemon_, {{{"state", "scanning"}, {"frame", 0}}, {{"frame", 1}}});
  const Outcome r = python({"--watch", "4", "--count", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(daemon_->requests()[0]["method"], "status.subscribe");
  EXPECT_EQ(daemon_->requests()[0]["params"], (json{{"rate_hz", 4}}));
  EXPECT_EQ(r.out, "{\"frame\": 0, \"state\": \"scanning\"}\n{\"frame\": 1}\n");
}

TEST_F(PythonClient, MissingSocketNamesThePath) {
  daemon_.reset();
  std::filesystem::remove(socket_);
  const Outcome r = python({"server.info"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot connect to " + socket_.string()), std::string::npos) << r.err;
}

}  // namespace
}  // namespace spmscan
