// test_hostile_input.cpp: lines and files that used to kill spmscand (issue 10: H1 number overflow,
// H2 deep nesting, NUL bytes, a shared state directory) are refused and the daemon keeps serving.
#include <fstream>
#include <string>

#include "daemon_fixture.hpp"

namespace spmscan::e2e {
namespace {

using HostileInputTest = DaemonTest;

// The reply line to a raw `line`, parsed (null when none arrives).
json raw_reply(RpcClient& client, const std::string& line) {
  if (!client.send_line(line)) return nullptr;
  const auto l = client.read_line(10s);
  return l ? json::parse(*l, nullptr, false) : json(nullptr);
}

TEST_F(HostileInputTest, OverflowAndDeepNestingGetParseErrorsAndTheDaemonLives) {
  ASSERT_TRUE(start());
  const std::string deep = std::string(58000, '[') + std::string(58000, ']');
  struct Case {
    std::string line, kind;
  };
  for (const Case& c : {
           Case{"1e400", "number_overflow"},
           Case{R"({"jsonrpc":"2.0","id":1,"method":"status.get","params":[-1e400]})",
                "number_overflow"},
           Case{R"({"jsonrpc":"2.0","id":2,"method":"status.get","params":)" + deep + "}",
                "too_deep"},
           Case{R"({"jsonrpc":"2.0","method":"scan.frame.set","params":)" + deep + "}", "too_deep"},
           Case{std::string(R"({"jsonrpc":"2.0","id":3,"method":"status.get"})") + '\0' +
                    R"({"jsonrpc":"2.0","id":4,"method":"scan.start"})",
                "nul_byte"},
       }) {
    const json r = raw_reply(client_, c.line);
    ASSERT_TRUE(r.is_object()) << c.line.substr(0, 80) << ": " << client_.error();
    EXPECT_EQ(r["error"].value("code", 0), -32700) << r.dump();
    EXPECT_EQ(r["error"]["data"].value("kind", ""), c.kind) << r.dump();
    EXPECT_TRUE(r["id"].is_null()) << r.dump();
    ASSERT_TRUE(daemon_.running()) << "spmscand died on " << c.line.substr(0, 80);
  }
  const json status = ok("status.get");
  ASSERT_TRUE(status.is_object());
  EXPECT_EQ(status.value("state", ""), "idle");  // the scan.start after the NUL never ran
}

TEST_F(HostileInputTest, CheckConfigRefusesAnOverflowingNumberWithExitTwo) {
  std::string text = config().dump(2);
  const std::string from = "\"period_s\": 0.01";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "\"period_s\": 1e400");
  std::ofstream(config_path()) << text;
  ASSERT_TRUE(spawn({"--config", config_path().string(), "--check-config"}));
  EXPECT_EQ(daemon_.wait(15s).value_or(-1), 2);
  EXPECT_NE(stderr_text().find("number overflow at byte"), std::string::npos) << stderr_text();
  EXPECT_NE(stderr_text().find("1e400 is beyond"), std::string::npos) << stderr_text();
}

TEST_F(HostileInputTest, OverflowingTunablesAreSetAsideAndTheDaemonStarts) {
  const fs::path tunables = state_dir() / "tunables.json";
  std::ofstream(tunables) << R"({"frame": {"size_x_nm": 1e400}})";
  ASSERT_TRUE(start());
  EXPECT_TRUE(ok("status.get").is_object());
  EXPECT_TRUE(fs::exists(tunables.string() + ".bad"));
  EXPECT_FALSE(fs::exists(tunables));
  EXPECT_NE(stderr_text().find("number overflow"), std::string::npos) << stderr_text();
}

TEST_F(HostileInputTest, SecondDaemonOnTheSameStateDirectoryExitsTwo) {
  ASSERT_TRUE(start());
  json second = config();
  second["api"]["socket_path"] = (runtime_dir() / "second.sock").string();
  second["driver"]["options"]["record_path"] = (dir_ / "second.rec").string();
  const fs::path second_config = dir_ / "second.json";
  std::ofstream(second_config) << second.dump(2);

  // --check-config takes no lock: it may run beside the daemon.
  DaemonProcess check;
  ASSERT_TRUE(check.spawn(SPMSCAND, {"--config", second_config.string(), "--check-config"},
                          service_env(), dir_ / "check.out", dir_ / "check.err"));
  EXPECT_EQ(check.wait(15s).value_or(-1), 0);

  DaemonProcess other;
  ASSERT_TRUE(other.spawn(SPMSCAND, {"--config", second_config.string()}, service_env(),
                          dir_ / "second.out", dir_ / "second.err"));
  EXPECT_EQ(other.wait(15s).value_or(-1), 2) << "the second daemon was not refused";
  std::ifstream in(dir_ / "second.err");
  const std::string err{std::istreambuf_iterator<char>(in), {}};
  EXPECT_NE(err.find((state_dir() / "spmscand.lock").string()), std::string::npos) << err;
  EXPECT_NE(err.find("pid " + std::to_string(daemon_.pid())), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(runtime_dir() / "second.sock"));

  // The first keeps running and answering.
  ASSERT_TRUE(daemon_.running());
  EXPECT_TRUE(ok("status.get").is_object());
}

}  // namespace
}  // namespace spmscan::e2e
