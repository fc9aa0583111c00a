// test_control_path.cpp: control methods never wait behind work — the request worker, batches
// split across it, its bounded queue, and status.subscribe's lowest rate.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rpc/server.hpp"
#include "socket_fixture.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using test::LineClient;
using test::SocketTest;

/// A gate the "block" work method waits at; opens when the test says so, or at the latest when
/// it goes out of scope (so that a failing test cannot leave the worker stuck).
class Latch {
 public:
  ~Latch() { open(); }
  void open() {
    std::lock_guard lock(mu_);
    open_ = true;
    cv_.notify_all();
  }
  /// Blocks until open(); counts the waiters that entered.
  void wait() {
    entered_.fetch_add(1);
    std::unique_lock lock(mu_);
    cv_.wait(lock, [this] { return open_; });
  }
  int entered() const { return entered_.load(); }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
  std::atomic<int> entered_{0};
};

std::string request(const std::string& method, int id, const json& params = nullptr) {
  json r{{"jsonrpc", "2.0"}, {"method", method}, {"id", id}};
  if (!params.is_null()) r["params"] = params;
  return r.dump();
}

class ControlPath : public SocketTest {
 protected:
  /// A server with "block" (work: waits at the latch, then returns "unblocked"), "stop"
  /// (control: counts its calls) and "ping" (work).
  void start_with(ServerConfig cfg = {}) {
    start(cfg, [this](Server& s) {
      s.add_method("block", [this](const json&, CallContext&) {
        latch_.wait();
        return json("unblocked");
      });
      s.add_method(
          "stop",
          [this](const json&, CallContext&) {
            ++stops_;
            return json(true);
          },
          MethodClass::kControl);
    });
    ASSERT_EQ(listen_, "");
  }
  /// Opens the latch first: on a server that ran work on its io thread (the defect these tests
  /// catch) the teardown would otherwise wait for it forever.
  void TearDown() override {
    latch_.open();
    SocketTest::TearDown();
  }
  /// Polls `done` (on this thread) until it holds, for at most 10 s.
  template <class F>
  static bool soon(F done) {
    for (int i = 0; i < 1000 && !done(); ++i)
      std::this_thread::sleep_for(10ms);
    return done();
  }
  static json parse(const std::optional<std::string>& line) {
    return line ? json::parse(*line) : json(nullptr);
  }

  Latch latch_;
  std::atomic<int> stops_{0};
};

TEST_F(ControlPath, ControlIsAnsweredWhileAnotherClientsWorkIsPending) {
  start_with();
  LineClient a(path_), b(path_);
  a.send(request("block", 1) + "\n");
  ASSERT_TRUE(soon([this] { return latch_.entered() == 1; })) << "the work never started";
  // The work method is blocked on the worker; the control method still answers, and so do
  // the server's own control methods.
  EXPECT_EQ(b.call("stop", nullptr, 2)["result"], true);
  EXPECT_EQ(b.call("status.unsubscribe", nullptr, 3)["result"]["subscribed"], false);
  EXPECT_EQ(stops_.load(), 1);
  latch_.open();
  const json reply = parse(a.read_line());
  EXPECT_EQ(reply["id"], 1);
  EXPECT_EQ(reply["result"], "unblocked");
}

TEST_F(ControlPath, ControlRepliesOvertakeWorkAndWorkRepliesKeepTheirOrder) {
  start_with();
  LineClient a(path_);
  a.send(request("block", 1) + "\n" + request("ping", 2, json::array({2})) + "\n" +
         request("stop", 3) + "\n");
  const json first = parse(a.read_line());
  EXPECT_EQ(first["id"], 3) << "the control reply comes first: " << first;
  ASSERT_TRUE(soon([this] { return latch_.entered() == 1; }));
  latch_.open();
  EXPECT_EQ(parse(a.read_line())["id"], 1);
  EXPECT_EQ(parse(a.read_line())["id"], 2);
}

TEST_F(ControlPath, BatchRunsItsControlElementsAtOnceAndRepliesOnceWhenAllAreDone) {
  start_with();
  LineClient a(path_);
  a.send("[" + request("block", 1) + "," + request("stop", 2) + "]\n");
  // The control element ran while the work element is still blocked.
  ASSERT_TRUE(soon([this] { return stops_.load() == 1; }))
      << "the batch's control element waited for its work element";
  ASSERT_TRUE(soon([this] { return latch_.entered() == 1; }));
  latch_.open();
  const json replies = parse(a.read_line());
  ASSERT_TRUE(replies.is_array()) << replies;
  ASSERT_EQ(replies.size(), 2u) << "one combined reply";
  EXPECT_EQ(replies[0]["id"], 1);
  EXPECT_EQ(replies[0]["result"], "unblocked");
  EXPECT_EQ(replies[1]["id"], 2);
  EXPECT_EQ(replies[1]["result"], true);
}

TEST_F(ControlPath, FullQueueIsRefusedAtOnceWithTheBusyCode) {
  ServerConfig cfg;
  cfg.work_queue_per_client = 2;
  cfg.work_queue_total = 3;
  start_with(cfg);
  LineClient a(path_), b(path_);
  a.send(request("block", 1) + "\n" + request("ping", 2, json::array({2})) + "\n" +
         request("ping", 3, json::array({3})) + "\n");
  // The third line is over the client's cap: refused at once, while the first still blocks.
  const json refused = parse(a.read_line());
  EXPECT_EQ(refused["id"], 3) << refused;
  EXPECT_EQ(refused["error"]["code"], code::kQueueFull) << refused;
  EXPECT_NE(refused["error"]["message"].get<std::string>().find("request queue full"),
            std::string::npos);
  EXPECT_EQ(refused["error"]["data"]["work_queue_per_client"], 2);
  // Another client has a line left of the total cap, then it is refused too.
  b.send(request("ping", 4, json::array({4})) + "\n" + request("ping", 5, json::array({5})) + "\n");
  const json total = parse(b.read_line());
  EXPECT_EQ(total["id"], 5) << total;
  EXPECT_EQ(total["error"]["code"], code::kQueueFull);
  // Control methods are not queued: they still answer.
  EXPECT_EQ(b.call("stop", nullptr, 6)["result"], true);
  latch_.open();
  EXPECT_EQ(parse(a.read_line())["id"], 1);
  EXPECT_EQ(parse(a.read_line())["id"], 2);
  EXPECT_EQ(parse(b.read_line())["id"], 4);
  // Once done, the queue takes work again.
  EXPECT_EQ(a.ping(7, 7), 7);
}

TEST_F(ControlPath, ReplyForAClosedClientIsDroppedAndTheServerGoesOn) {
  start_with();
  {
    LineClient a(path_);
    a.send(request("block", 1) + "\n");
    ASSERT_TRUE(soon([this] { return latch_.entered() == 1; }));
  }  // a closes while its work is pending: the session waits for it (as for a half-close)
  LineClient b(path_);
  EXPECT_EQ(b.call("stop", nullptr, 2)["result"], true);
  latch_.open();
  // The reply has nowhere to go: dropped, and the session ends.
  EXPECT_TRUE(eventually([this] { return server_->clients() == 1; }));
  EXPECT_EQ(b.ping("after", 3), "after");
}

TEST_F(ControlPath, LineOverTheInlineParseSizeIsServedWholeOnTheWorker) {
  start_with();
  LineClient a(path_);
  const std::string big(kInlineParseBytes, 'x');
  a.send("[" + request("ping", 1, json::array({big})) + "," + request("status.unsubscribe", 2) +
         "," + request("stop", 3) + "]\n");
  const json replies = parse(a.read_line());
  ASSERT_TRUE(replies.is_array()) << replies.dump().substr(0, 200);
  ASSERT_EQ(replies.size(), 3u);
  EXPECT_EQ(replies[0]["result"][0], big);
  EXPECT_EQ(replies[1]["result"]["subscribed"], false);
  EXPECT_EQ(replies[2]["result"], true);
  EXPECT_EQ(stops_.load(), 1);
}

TEST_F(ControlPath, SubscribeRateBelowTheMinimumIsRefusedWithTheRange) {
  start_with();
  LineClient c(path_);
  for (const double rate : {1e-300, 0.001, 0.0, -1.0}) {
    const json r = c.call("status.subscribe", {{"rate_hz", rate}}, 1);
    EXPECT_EQ(r["error"]["code"], code::kInvalidParams) << r;
    EXPECT_EQ(r["error"]["data"]["field"], "/rate_hz") << r;
    EXPECT_NE(r["error"]["message"].get<std::string>().find("0.01 <= rate_hz"), std::string::npos)
        << r;
  }
  const json slow = c.call("status.subscribe", {{"rate_hz", kMinStatusRateHz}}, 2);
  EXPECT_EQ(slow["result"]["rate_hz"], kMinStatusRateHz) << slow;
}

}  // namespace
}  // namespace spmscan::rpc
