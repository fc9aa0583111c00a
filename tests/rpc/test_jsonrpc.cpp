// test_jsonrpc.cpp: the JSON-RPC 2.0 rules through Server::handle_line (the sockets' code path).
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "rpc/server.hpp"
#include "rpc/status_diff.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;

class JsonRpc : public ::testing::Test {
 protected:
  JsonRpc() : server_(io_, config()) {
    server_.add_method("echo", [](const json& params, CallContext&) { return params; });
    server_.add_method("count", [this](const json&, CallContext&) { return ++calls_; });
    server_.add_method("refuse", [](const json&, CallContext&) -> json {
      throw RpcError{code::kRange, "/frame/size_nm = 900 is invalid: allowed 0 … 500",
                     json{{"field", "/frame/size_nm"}}};
    });
    server_.add_method("crash", [](const json&, CallContext&) -> json {
      throw std::runtime_error("driver went away");
    });
  }
  static ServerConfig config() {
    ServerConfig c;
    c.max_batch = 4;
    return c;
  }
  /// The reply to `line`, parsed; null when the reply is empty.
  json call(const std::string& line) {
    CallContext ctx{0};
    const std::string reply = server_.handle_line(line, ctx);
    EXPECT_EQ(reply.find('\n'), std::string::npos);
    return reply.empty() ? json(nullptr) : json::parse(reply);
  }
  static void expect_error(const json& reply, int code, const std::string& message_part,
                           const json& id = nullptr) {
    ASSERT_TRUE(reply.is_object()) << reply;
    EXPECT_EQ(reply["jsonrpc"], "2.0");
    EXPECT_FALSE(reply.contains("result"));
    EXPECT_EQ(reply["error"]["code"], code) << reply;
    EXPECT_NE(reply["error"]["message"].get<std::string>().find(message_part), std::string::npos)
        << reply;
    EXPECT_EQ(reply["id"], id);
  }

  boost::asio::io_context io_;
  Server server_;
  int calls_ = 0;
};

TEST_F(JsonRpc, CallReturnsResultWithItsId) {
  EXPECT_EQ(call(R"({"jsonrpc":"2.0","method":"echo","params":{"a":[1,2]},"id":7})"),
            json::parse(R"({"jsonrpc":"2.0","result":{"a":[1,2]},"id":7})"));
  EXPECT_EQ(call(R"({"jsonrpc":"2.0","method":"echo","params":[1],"id":"x-1"})")["id"], "x-1");
  // A null id is a call (answered with id null), not a notification.
  const json r = call(R"({"jsonrpc":"2.0","method":"echo","id":null})");
  EXPECT_TRUE(r.contains("result"));
  EXPECT_TRUE(r["result"].is_null());
  EXPECT_TRUE(r["id"].is_null());
}

TEST_F(JsonRpc, MalformedJsonIsParseError) {
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo",)"), code::kParseError, "parse error");
  expect_error(call("not json"), code::kParseError, "parse error");
  expect_error(call("{\"jsonrpc\":\"2.0\",\"method\":\"\xff\",\"id\":1}"), code::kParseError,
               "parse error");  // not UTF-8
  EXPECT_EQ(calls_, 0);
}

TEST_F(JsonRpc, InvalidRequestsNameTheMember) {
  expect_error(call(R"({"jsonrpc":"2.0","method":1,"params":"bar"})"), code::kInvalidRequest,
               "/method must be a string");
  expect_error(call(R"({"jsonrpc":"2.0","id":3})"), code::kInvalidRequest,
               "/method must be a string", 3);
  expect_error(call(R"({"jsonrpc":"1.0","method":"echo","id":3})"), code::kInvalidRequest,
               "/jsonrpc must be \"2.0\"", 3);
  expect_error(call(R"({"method":"echo","id":3})"), code::kInvalidRequest, "/jsonrpc", 3);
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo","params":5,"id":3})"),
               code::kInvalidRequest, "params must be an object or array", 3);
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo","params":"s"})"), code::kInvalidRequest,
               "params must be an object or array");
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo","id":{"a":1}})"), code::kInvalidRequest,
               "/id must be a string, number or null");
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo","id":[1]})"), code::kInvalidRequest,
               "/id must be");
  expect_error(call(R"({"jsonrpc":"2.0","method":"echo","param":{},"id":4})"),
               code::kInvalidRequest, "/param is not a member", 4);
  expect_error(call("42"), code::kInvalidRequest, "request must be an object");
  expect_error(call(R"("echo")"), code::kInvalidRequest, "request must be an object");
  EXPECT_EQ(calls_, 0);
}

TEST_F(JsonRpc, UnknownMethodIsMethodNotFound) {
  const json r = call(R"({"jsonrpc":"2.0","method":"scan.flyaway","id":9})");
  expect_error(r, code::kMethodNotFound, "/method \"scan.flyaway\" is not a method", 9);
  EXPECT_EQ(r["error"]["data"]["method"], "scan.flyaway");
}

TEST_F(JsonRpc, NotificationsGetNoReply) {
  EXPECT_TRUE(call(R"({"jsonrpc":"2.0","method":"count"})").is_null());
  EXPECT_EQ(calls_, 1);  // but they run
  EXPECT_TRUE(call(R"({"jsonrpc":"2.0","method":"no.such"})").is_null());
  EXPECT_TRUE(call(R"({"jsonrpc":"2.0","method":"refuse"})").is_null());
  EXPECT_TRUE(call(R"({"jsonrpc":"2.0","method":"crash","params":[]})").is_null());
}

TEST_F(JsonRpc, HandlerRpcErrorBecomesTheErrorObject) {
  const json r = call(R"({"jsonrpc":"2.0","method":"refuse","params":{},"id":"r"})");
  expect_error(r, code::kRange, "/frame/size_nm = 900", "r");
  EXPECT_EQ(r["error"]["data"]["field"], "/frame/size_nm");
}

TEST_F(JsonRpc, OtherExceptionsAreInternalErrorsWithTheirText) {
  expect_error(call(R"({"jsonrpc":"2.0","method":"crash","id":1})"), code::kInternal,
               "driver went away", 1);
}

TEST_F(JsonRpc, BatchMixesCallsAndNotifications) {
  const json r = call(R"([
    {"jsonrpc":"2.0","method":"count","id":1},
    {"jsonrpc":"2.0","method":"count"},
    {"jsonrpc":"2.0","method":"nope","id":"2"},
    1
  ])");
  ASSERT_TRUE(r.is_array()) << r;
  ASSERT_EQ(r.size(), 3u);  // the notification is not answered
  EXPECT_EQ(r[0], json::parse(R"({"jsonrpc":"2.0","result":1,"id":1})"));
  expect_error(r[1], code::kMethodNotFound, "nope", "2");
  expect_error(r[2], code::kInvalidRequest, "request must be an object");
  EXPECT_EQ(calls_, 2);
}

TEST_F(JsonRpc, BatchOfOnlyNotificationsGetsNoReply) {
  EXPECT_TRUE(
      call(R"([{"jsonrpc":"2.0","method":"count"},{"jsonrpc":"2.0","method":"count"}])").is_null());
  EXPECT_EQ(calls_, 2);
}

TEST_F(JsonRpc, EmptyBatchIsOneInvalidRequest) {
  expect_error(call("[]"), code::kInvalidRequest, "batch must not be empty");
}

TEST_F(JsonRpc, BatchOverTheCapIsOneErrorAndRunsNothing) {
  const json r = call(R"([{"jsonrpc":"2.0","method":"count","id":1},
    {"jsonrpc":"2.0","method":"count","id":2},{"jsonrpc":"2.0","method":"count","id":3},
    {"jsonrpc":"2.0","method":"count","id":4},{"jsonrpc":"2.0","method":"count","id":5}])");
  expect_error(r, code::kBatchTooLarge, "batch of 5 requests");
  EXPECT_EQ(r["error"]["data"]["max_batch"], 4);
  EXPECT_EQ(calls_, 0);
  // At the cap it runs.
  const json ok = call(R"([{"jsonrpc":"2.0","method":"count","id":1},
    {"jsonrpc":"2.0","method":"count","id":2},{"jsonrpc":"2.0","method":"count","id":3},
    {"jsonrpc":"2.0","method":"count","id":4}])");
  EXPECT_EQ(ok.size(), 4u);
}

TEST_F(JsonRpc, SubscribeValidatesRateAndNeedsAConnection) {
  server_.set_status_source([] { return json::object(); });
  expect_error(call(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate_hz":0},
                "id":1})"),
               code::kInvalidParams, "/rate_hz = 0 is invalid: allowed 0.01 <= rate_hz <= ", 1);
  expect_error(call(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate_hz":51},
                "id":1})"),
               code::kInvalidParams, "max_status_rate_hz = 50", 1);
  expect_error(call(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate_hz":"fast"},
                "id":1})"),
               code::kInvalidParams, "/rate_hz", 1);
  expect_error(call(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate":5},"id":1})"),
               code::kInvalidParams, "/rate is not a parameter", 1);
  // Valid params, but handle_line has no socket client to push to.
  expect_error(call(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate_hz":5},
                "id":1})"),
               code::kInvalidRequest, "needs a socket connection", 1);
}

TEST_F(JsonRpc, AddingAMethodTwiceIsRefused) {
  EXPECT_THROW(server_.add_method("echo", [](const json&, CallContext&) { return json(); }),
               std::invalid_argument);
  EXPECT_THROW(
      server_.add_method("status.subscribe", [](const json&, CallContext&) { return json(); }),
      std::invalid_argument);
}

TEST(StatusDiff, FirstPushHoldsAllThenOnlyChangedTopLevelMembers) {
  const json a = json::parse(R"({"state":"idle","frame":0,"drift":{"x":1,"y":2},"old":1})");
  EXPECT_EQ(status_diff(nullptr, a), a);
  EXPECT_EQ(status_diff(a, a), json::object());
  const json b = json::parse(R"({"state":"scanning","frame":0,"drift":{"x":1,"y":3}})");
  // Nested objects are compared and sent whole; a member that went away is null (RFC 7386).
  EXPECT_EQ(status_diff(a, b),
            json::parse(R"({"state":"scanning","drift":{"x":1,"y":3},"old":null})"));
  const json c = json::parse(R"({"state":"scanning","frame":0,"drift":{"x":1,"y":3},"new":[]})");
  EXPECT_EQ(status_diff(b, c), json::parse(R"({"new":[]})"));
}

}  // namespace
}  // namespace spmscan::rpc
