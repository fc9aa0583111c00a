// test_socket.cpp: a real Server on a Unix socket — file mode, pushes, drops, caps, stale sockets.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <nlohmann/json.hpp>

#include "rpc/server.hpp"
#include "socket_fixture.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using test::LineClient;
using test::SocketTest;
using test::TempDir;

TEST_F(SocketTest, SocketFileHasTheConfiguredModeAndGroup) {
  ServerConfig cfg;
  cfg.socket_mode = 0660;
  cfg.socket_group = ::getgrgid(::getgid())->gr_name;
  start(cfg);
  ASSERT_EQ(listen_, "");
  struct stat st {};
  ASSERT_EQ(::stat(path_.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 07777, 0660u);
  EXPECT_EQ(st.st_gid, ::getgid());
  LineClient c(path_);
  ASSERT_TRUE(c.connected());
  EXPECT_EQ(c.ping({{"x", 1}}, 1), json({{"x", 1}}));
  on_io([this] {
    server_->close();
    return 0;
  });
  EXPECT_NE(::access(path_.c_str(), F_OK), 0) << "close() removes the socket file";
}

TEST_F(SocketTest, UnknownGroupIsRefusedNamingItAndLeavesNoSocket) {
  ServerConfig cfg;
  cfg.socket_group = "no-such-group-spmscan";
  start(cfg);
  EXPECT_NE(listen_.find("/api/socket_group"), std::string::npos) << listen_;
  EXPECT_NE(listen_.find("no-such-group-spmscan"), std::string::npos) << listen_;
  EXPECT_NE(::access(path_.c_str(), F_OK), 0);
}

TEST_F(SocketTest, StaleSocketIsReplacedButAFileIsNot) {
  {  // a socket file nobody listens on, as a crashed daemon leaves it
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    (dir_.path + "/spmscand.sock").copy(addr.sun_path, sizeof addr.sun_path - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::close(fd);
  }
  start(ServerConfig{});
  EXPECT_EQ(listen_, "");
  LineClient c(path_);
  EXPECT_EQ(c.ping(1, 1), json(1));
  // A second server on the same path refuses: someone listens there.
  const std::string second = on_io([this] {
    ServerConfig cfg;
    cfg.socket_path = path_;
    Server other(io_, cfg);
    auto r = other.listen();
    return r ? std::string() : r.error().message();
  });
  EXPECT_NE(second.find("another server is listening"), std::string::npos) << second;
  EXPECT_EQ(c.ping(2, 2), json(2)) << "the first server still serves";
}

TEST(SocketFile, RegularFileOrMissingDirectoryIsAnErrorNamingThePath) {
  TempDir dir;
  boost::asio::io_context io;
  ServerConfig cfg;
  cfg.socket_path = dir.path + "/not-a-socket";
  std::system(("touch '" + cfg.socket_path + "'").c_str());
  Server server(io, cfg);
  auto r = server.listen();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find(cfg.socket_path), std::string::npos);
  EXPECT_EQ(::access(cfg.socket_path.c_str(), F_OK), 0) << "a regular file is never removed";

  cfg.socket_path = dir.path + "/missing/spmscand.sock";
  Server elsewhere(io, cfg);
  r = elsewhere.listen();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find(cfg.socket_path), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().message().find("does not exist"), std::string::npos);
}

TEST_F(SocketTest, NonReaderIsDroppedWhileTheOtherClientIsServed) {
  ServerConfig cfg;
  cfg.send_queue_messages = 4;
  start(cfg);
  ASSERT_EQ(listen_, "");
  std::atomic<int> n{0};
  on_io([this, &n] {
    // Every push differs and is large, so the never-reading client's socket buffer fills.
    server_->set_status_source([&n] {
      return json{{"n", ++n}, {"payload", std::string(64 * 1024, 'a' + n % 26)}};
    });
    return 0;
  });
  LineClient reader(path_);
  LineClient sleeper(path_);
  sleeper.send(R"({"jsonrpc":"2.0","method":"status.subscribe","params":{"rate_hz":50},"id":1})"
               "\n");
  int id = 0;
  bool dropped = false;
  for (int i = 0; i < 2000 && !dropped; ++i) {
    ASSERT_EQ(reader.ping(id, id), json(id)) << "the reading client is served throughout";
    ++id;
    dropped = on_io([this] { return server_->dropped_clients() == 1; });
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(dropped) << "the non-reading client was never dropped";
  EXPECT_EQ(count_events(ClientEvent::kDropped), 1);
  EXPECT_EQ(reader.ping("after", 99), "after");
  EXPECT_EQ(on_io([this] { return server_->clients(); }), 1u);
  // The dropped client finds its stream ended after what the kernel had buffered.
  int lines = 0;
  while (sleeper.read_line())
    ++lines;
  EXPECT_GE(lines, 1);
}

TEST_F(SocketTest, SubscriptionPushesOnlyChangedMembers) {
  start(ServerConfig{});
  ASSERT_EQ(listen_, "");
  set_status({{"state", "idle"}, {"frame", 0}, {"drift", {{"x_nm", 0}, {"y_nm", 0}}}});
  LineClient c(path_);
  const json sub = c.call("status.subscribe", {{"rate_hz", 50}}, 1);
  EXPECT_EQ(sub["result"], json({{"subscribed", true}, {"rate_hz", 50}}));
  auto push = [&c] {
    const auto line = c.read_line();
    return line ? json::parse(*line) : json(nullptr);
  };
  json first = push();
  EXPECT_EQ(first["method"], "status.update");
  EXPECT_FALSE(first.contains("id"));
  EXPECT_EQ(first["params"],
            json({{"state", "idle"}, {"frame", 0}, {"drift", {{"x_nm", 0}, {"y_nm", 0}}}}));
  set_status({{"state", "scanning"}, {"frame", 0}, {"drift", {{"x_nm", 0}, {"y_nm", 0}}}});
  EXPECT_EQ(push()["params"], json({{"state", "scanning"}}));
  set_status({{"state", "scanning"}, {"frame", 0}, {"drift", {{"x_nm", 0}, {"y_nm", 2}}}});
  EXPECT_EQ(push()["params"], json({{"drift", {{"x_nm", 0}, {"y_nm", 2}}}}));
  // Unsubscribe: the reply is the next line, and pushes stop.
  const json unsub = c.call("status.unsubscribe", nullptr, 2);
  EXPECT_EQ(unsub["result"]["subscribed"], false);
  set_status({{"state", "idle"}});
  EXPECT_EQ(c.ping(3, 3), 3) << "no push came between";
}

TEST_F(SocketTest, OverlongLineIsRefusedAndTheClientClosed) {
  ServerConfig cfg;
  cfg.max_line_bytes = 1024;
  start(cfg);
  ASSERT_EQ(listen_, "");
  LineClient ok(path_);
  // A request of exactly max_line_bytes is served.
  std::string request = R"({"jsonrpc":"2.0","method":"ping","params":[""],"id":1})";
  const std::string fill(1024 - request.size(), 'x');
  request.insert(request.find("\"\"") + 1, fill);
  ASSERT_EQ(request.size(), 1024u);
  ok.send(request + "\n");
  const auto served = ok.read_line();
  ASSERT_TRUE(served);
  EXPECT_EQ(json::parse(*served)["result"][0], fill);

  LineClient big(path_);
  big.send(std::string(4096, ' ') + "\n");
  const auto refused = big.read_line();
  ASSERT_TRUE(refused);
  const json r = json::parse(*refused);
  EXPECT_EQ(r["error"]["code"], code::kParseError);
  EXPECT_NE(r["error"]["message"].get<std::string>().find("max_line_bytes = 1024"),
            std::string::npos);
  EXPECT_FALSE(big.read_line()) << "then the server closes that client";
  EXPECT_TRUE(eventually([this] { return server_->clients() == 1; }));
  EXPECT_EQ(count_events(ClientEvent::kLineTooLong), 1);
  EXPECT_EQ(ok.ping(5, 5), 5);
}

TEST_F(SocketTest, ExtraClientsBeyondMaxClientsGetOneErrorLineThenTheClose) {
  ServerConfig cfg;
  cfg.max_clients = 2;
  start(cfg);
  ASSERT_EQ(listen_, "");
  LineClient a(path_), b(path_);
  EXPECT_EQ(a.ping(1, 1), 1);
  EXPECT_EQ(b.ping(2, 2), 2);
  LineClient c(path_);
  const auto why = c.read_line();
  ASSERT_TRUE(why) << "the third client got a bare end of stream";
  const json e = json::parse(*why);
  EXPECT_EQ(e["jsonrpc"], "2.0");
  EXPECT_EQ(e["id"], nullptr);
  EXPECT_EQ(e["error"]["code"], code::kServerFull);
  EXPECT_NE(e["error"]["message"].get<std::string>().find("server full: max_clients = 2"),
            std::string::npos)
      << e;
  EXPECT_EQ(e["error"]["data"]["max_clients"], 2);
  EXPECT_FALSE(c.read_line()) << "then the third client is closed";
  EXPECT_TRUE(eventually([this] { return count_events(ClientEvent::kRefused) == 1; }));
  EXPECT_EQ(a.ping(3, 3), 3);
}

TEST_F(SocketTest, HalfClosedClientGetsItsRepliesThenTheEnd) {
  start(ServerConfig{});
  ASSERT_EQ(listen_, "");
  LineClient c(path_);
  // Two requests, the last one without its newline, then end of stream (like `nc -N`).
  c.send(
      "{\"jsonrpc\":\"2.0\",\"method\":\"ping\",\"params\":[1],\"id\":1}\n\r\n"
      "{\"jsonrpc\":\"2.0\",\"method\":\"ping\",\"params\":[2],\"id\":2}");
  c.shutdown_write();
  const auto one = c.read_line(), two = c.read_line();
  ASSERT_TRUE(one && two);
  EXPECT_EQ(json::parse(*one)["id"], 1);
  EXPECT_EQ(json::parse(*two)["id"], 2);
  EXPECT_FALSE(c.read_line());
}

}  // namespace
}  // namespace spmscan::rpc
