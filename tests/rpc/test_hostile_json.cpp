// test_hostile_json.cpp: lines that used to abort or overflow the stack of spmscand (issue 10,
// H1/H2 and the NUL, UTF-8 and duplicate-key items) get a JSON-RPC error and run no method.
#include <cstdint>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rpc/dispatch.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;

class HostileJson : public ::testing::Test {
 protected:
  HostileJson() : dispatcher_(4) {
    dispatcher_.add("echo", [this](const json& params, CallContext&) {
      ++calls_;
      return params;
    });
  }

  /// The reply line to `line` (no newline; "" when none is due).
  std::string reply_line(const std::string& line) {
    CallContext ctx{0};
    return dispatcher_.handle_line(line, ctx);
  }
  json reply(const std::string& line) {
    const std::string r = reply_line(line);
    return r.empty() ? json(nullptr) : json::parse(r);
  }
  /// A parse error (−32700, id null) of `kind` at `offset` whose message holds `part`.
  void expect_parse_error(const std::string& line, const std::string& kind, std::size_t offset,
                          const std::string& part) {
    const json r = reply(line);
    ASSERT_TRUE(r.is_object()) << r;
    EXPECT_EQ(r["error"]["code"], code::kParseError) << r;
    EXPECT_TRUE(r["id"].is_null()) << r;
    EXPECT_EQ(r["error"]["data"]["kind"], kind) << r;
    EXPECT_EQ(r["error"]["data"]["offset"], offset) << r;
    const std::string message = r["error"]["message"];
    EXPECT_NE(message.find(part), std::string::npos) << message;
  }
  static std::string deep(std::size_t depth) {
    return std::string(depth, '[') + std::string(depth, ']');
  }

  Dispatcher dispatcher_;
  int calls_ = 0;
};

TEST_F(HostileJson, OverflowingNumbersAreParseErrors) {
  expect_parse_error("1e400", "number_overflow", 0, "1e400 is beyond ±1.8e308");
  expect_parse_error("[1e400]", "number_overflow", 1, "number overflow at byte 1");
  expect_parse_error(R"({"jsonrpc":"2.0","id":1e400,"method":"echo"})", "number_overflow", 22,
                     "1e400");
  expect_parse_error(R"({"jsonrpc":"2.0","id":1,"method":"echo","params":[-1e400]})",
                     "number_overflow", 50, "-1e400");
  expect_parse_error(R"([{"jsonrpc":"2.0","id":1,"method":"echo","params":{"a":2e308}}])",
                     "number_overflow", 55, "2e308");
  expect_parse_error(R"({"jsonrpc":"2.0","id":)" + std::string(309, '7') + R"(,"method":"echo"})",
                     "number_overflow", 22, "(309 characters)");
  EXPECT_EQ(calls_, 0);
}

TEST_F(HostileJson, DeepNestingIsAParseErrorForCallsAndNotifications) {
  const std::string params = deep(100000);
  expect_parse_error(R"({"jsonrpc":"2.0","id":1,"method":"echo","params":)" + params + "}",
                     "too_deep", 49 + 63, "nesting deeper than 64 levels");
  expect_parse_error(R"({"jsonrpc":"2.0","method":"echo","params":)" + params + "}", "too_deep",
                     42 + 63, "nesting deeper than 64 levels");
  expect_parse_error(deep(58000), "too_deep", 64, "at byte 64");
  EXPECT_EQ(calls_, 0);
  // Within the limit nesting is served.
  const std::string ok = R"({"jsonrpc":"2.0","id":2,"method":"echo","params":)" + deep(60) + "}";
  EXPECT_TRUE(reply(ok).contains("result"));
}

TEST_F(HostileJson, NulByteDoesNotEndTheLineSilently) {
  const std::string a = R"({"jsonrpc":"2.0","id":1,"method":"echo"})";
  const std::string b = R"({"jsonrpc":"2.0","id":2,"method":"echo"})";
  expect_parse_error(a + std::string(1, '\0') + b, "nul_byte", a.size(), "NUL byte");
  EXPECT_EQ(calls_, 0);  // not the first request either
}

TEST_F(HostileJson, InvalidUtf8AndDuplicateKeysAreParseErrors) {
  expect_parse_error(
      "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"echo\",\"params\":[\"a\xc3\x28\"]}",
      "invalid_utf8", 52, "invalid UTF-8 at byte 52");
  expect_parse_error(R"({"jsonrpc":"2.0","id":1,"method":"echo","method":"count"})",
                     "duplicate_key", 40, "\"method\" appears twice");
  expect_parse_error(R"({"jsonrpc":"2.0","id":1,"method":"echo","params":{"a":1,"a":2}})",
                     "duplicate_key", 56, "duplicate key");
  EXPECT_EQ(calls_, 0);
}

TEST_F(HostileJson, IntegerAndStringIdsAreEchoedExactly) {
  const auto id_of = [&](const std::string& id) {
    const std::string line = R"({"jsonrpc":"2.0","method":"echo","id":)" + id + "}";
    const std::string r = reply_line(line);
    const std::size_t at = r.find("\"id\":");
    return at == std::string::npos ? r : r.substr(at + 5, r.find(",\"jsonrpc\"") - at - 5);
  };
  EXPECT_EQ(id_of("-9223372036854775808"), "-9223372036854775808");
  EXPECT_EQ(id_of("18446744073709551615"), "18446744073709551615");
  EXPECT_EQ(id_of("0"), "0");
  EXPECT_EQ(id_of(R"("x")"), R"("x")");
  EXPECT_EQ(id_of(R"("\u00e9 \"q\"")"), "\"é \\\"q\\\"\"");
  EXPECT_EQ(json::parse(id_of("1E2")), 100.0);  // an equal number
  EXPECT_EQ(calls_, 6);
}

}  // namespace
}  // namespace spmscan::rpc
