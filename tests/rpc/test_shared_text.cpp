// test_shared_text.cpp: a shared-text method (status.get's fast path) answers byte for byte as
// its handler does, and only the calls it may answer.
#include <atomic>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rpc/dispatch.hpp"
#include "rpc/server.hpp"
#include "socket_fixture.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;
using test::LineClient;
using test::SocketTest;

// The result both paths give: nested, with strings to escape and numbers to print.
json result_tree(int n) {
  return {{"state", "scanning"},
          {"n", n},
          {"text", "a \"quoted\" µ\tline"},
          {"outputs", {{"x_V", 0.1}, {"y_V", -1e-300}, {"parked", false}}},
          {"counts", {1, 2, 3}},
          {"none", nullptr}};
}

class SharedTextTest : public SocketTest {
 protected:
  void SetUp() override {
    start(ServerConfig{}, [this](Server& s) {
      s.add_method(
          "info",
          [this](const json& params, CallContext&) {
            if (!params.is_null() && !(params.is_object() && params.empty())) {
              throw RpcError{code::kInvalidParams, "info takes no params"};
            }
            return result_tree(n_.load());
          },
          MethodClass::kControl);
      s.add_shared_text("info", [this] {
        ++texts_;
        return std::make_shared<const std::string>(to_line(result_tree(n_.load())));
      });
    });
    ASSERT_EQ(listen_, "");
  }
  // The reply the dispatcher (the handler) gives to `line`.
  std::string handler_reply(const std::string& line) {
    return on_io([this, line] {
      CallContext ctx;
      return server_->handle_line(line, ctx);
    });
  }

  std::atomic<int> n_{0};
  std::atomic<int> texts_{0};
};

TEST_F(SharedTextTest, AnswersAsTheHandlerDoesByteForByte) {
  LineClient c(path_);
  ASSERT_TRUE(c.connected());
  for (const std::string line : {R"({"jsonrpc":"2.0","method":"info","id":7})",
                                 R"({"jsonrpc":"2.0","method":"info","id":"a\"b","params":{}})",
                                 R"({"id":null,"method":"info","jsonrpc":"2.0"})",
                                 R"({"jsonrpc":"2.0","method":"info","id":-2.5})"}) {
    const int before = texts_.load();
    c.send(line + "\n");
    const auto got = c.read_line();
    ASSERT_TRUE(got) << line;
    EXPECT_EQ(*got, handler_reply(line)) << line;
    EXPECT_EQ(texts_.load(), before + 1) << "the shared text answered " << line;
  }
}

TEST_F(SharedTextTest, EachCallGetsTheTextOfItsTime) {
  LineClient c(path_);
  ASSERT_TRUE(c.connected());
  n_ = 1;
  EXPECT_EQ(c.call("info", nullptr, 1)["result"]["n"], 1);
  n_ = 2;
  EXPECT_EQ(c.call("info", nullptr, 2)["result"]["n"], 2);
}

TEST_F(SharedTextTest, OtherParamsAndBatchesGoToTheHandler) {
  LineClient c(path_);
  ASSERT_TRUE(c.connected());
  const int before = texts_.load();
  const json bad = c.call("info", json{{"x", 1}}, 3);
  EXPECT_EQ(bad["error"]["code"], code::kInvalidParams) << bad.dump();
  const json positional = c.call("info", json::array(), 4);
  EXPECT_EQ(positional["error"]["code"], code::kInvalidParams) << positional.dump();
  const std::string batch = R"([{"jsonrpc":"2.0","method":"info","id":5}])";
  c.send(batch + "\n");
  const auto got = c.read_line();
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, handler_reply(batch));
  EXPECT_EQ(json::parse(*got)[0]["result"], result_tree(0));
  EXPECT_EQ(texts_.load(), before) << "only a lone call without params takes the shared text";
}

TEST_F(SharedTextTest, NotificationIsNotAnsweredAndTheNextCallIs) {
  LineClient c(path_);
  ASSERT_TRUE(c.connected());
  c.send(R"({"jsonrpc":"2.0","method":"info"})"
         "\n");
  EXPECT_EQ(c.ping(42, 9), 42) << "the next reply is the ping's, not one to the notification";
}

}  // namespace
}  // namespace spmscan::rpc
