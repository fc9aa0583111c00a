// test_auth.cpp: TCP access control — token file rules, constant-time compare, auth.login first.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <future>
#include <optional>
#include <string>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <nlohmann/json.hpp>

#include "rpc/auth.hpp"
#include "rpc/dispatch.hpp"
#include "rpc/server.hpp"

namespace spmscan::rpc {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr const char* kToken = "0123456789abcdef0123456789abcdef";

struct TempDir {
  TempDir() {
    char name[] = "/tmp/spmscan-auth-XXXXXX";
    path = ::mkdtemp(name);
  }
  ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
  /// Writes `text` to `name` with `mode`; the path.
  std::string file(const std::string& name, const std::string& text, mode_t mode) const {
    const std::string p = path + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    ::chmod(p.c_str(), mode);
    return p;
  }
  std::string path;
};

// ---- token file --------------------------------------------------------------------------

TEST(TokenFile, A0600FileOfTheDaemonsUserIsRead) {
  TempDir d;
  auto t = read_token_file(d.file("token", std::string(kToken) + "\n", 0600));
  ASSERT_TRUE(t) << t.error().message();
  EXPECT_EQ(t.value(), kToken);
  auto r = read_token_file(d.file("token4", kToken, 0400));
  ASSERT_TRUE(r) << r.error().message();
}

TEST(TokenFile, AGroupOrWorldReadableFileIsRefusedNamingItAndItsMode) {
  TempDir d;
  for (mode_t mode : {0644, 0640, 0604, 0660}) {
    const std::string p = d.file("token", kToken, mode);
    auto t = read_token_file(p);
    ASSERT_FALSE(t) << std::oct << mode;
    const std::string m = t.error().message();
    EXPECT_NE(m.find("/api/tcp/token_file"), std::string::npos) << m;
    EXPECT_NE(m.find(p), std::string::npos) << m;
    char octal[8];
    std::snprintf(octal, sizeof octal, "0%o", static_cast<unsigned>(mode));
    EXPECT_NE(m.find(std::string("mode ") + octal), std::string::npos) << m;
  }
}

TEST(TokenFile, EmptyShortLongSpacedMissingSymlinkDirectoryAndForeignAreRefused) {
  TempDir d;
  EXPECT_FALSE(read_token_file(d.file("empty", "", 0600)));
  EXPECT_FALSE(read_token_file(d.file("nl", "\n", 0600)));
  EXPECT_FALSE(read_token_file(d.file("short", "abc", 0600)));
  EXPECT_FALSE(read_token_file(d.file("long", std::string(kMaxTokenBytes + 1, 'a'), 0600)));
  EXPECT_TRUE(read_token_file(d.file("max", std::string(kMaxTokenBytes, 'a'), 0600)));
  EXPECT_FALSE(read_token_file(d.file("space", "0123456789 abcdef0123", 0600)));
  EXPECT_FALSE(read_token_file(d.path + "/missing"));
  EXPECT_FALSE(read_token_file(""));
  EXPECT_FALSE(read_token_file(d.path)) << "a directory";
  const std::string target = d.file("target", kToken, 0600);
  ASSERT_EQ(::symlink(target.c_str(), (d.path + "/link").c_str()), 0);
  auto l = read_token_file(d.path + "/link");
  ASSERT_FALSE(l);
  EXPECT_NE(l.error().message().find("symbolic link"), std::string::npos) << l.error().message();
  const std::string foreign = d.file("foreign", kToken, 0600);
  ASSERT_EQ(::chown(foreign.c_str(), ::geteuid() + 1, static_cast<gid_t>(-1)), 0);
  auto f = read_token_file(foreign);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message().find("owned by uid"), std::string::npos) << f.error().message();
}

TEST(TokenCompare, EqualOnlyWhenEveryByteAndTheLengthMatch) {
  EXPECT_TRUE(token_equal(kToken, kToken));
  EXPECT_FALSE(token_equal("", kToken));
  EXPECT_FALSE(token_equal("0123456789abcdef", kToken)) << "a prefix";
  EXPECT_FALSE(token_equal(std::string(kToken) + "0", kToken)) << "longer";
  EXPECT_FALSE(token_equal(std::string(kToken) + kToken, kToken)) << "the secret twice";
  std::string last = kToken;
  last.back() = 'x';
  EXPECT_FALSE(token_equal(last, kToken));
  EXPECT_FALSE(token_equal("", ""));
}

TEST(TcpAddress, LoopbackUnlessRemoteIsAllowedAndOnlyLiteralAddresses) {
  EXPECT_TRUE(check_tcp_address("127.0.0.1", false));
  EXPECT_TRUE(check_tcp_address("127.0.0.2", false));
  EXPECT_TRUE(check_tcp_address("::1", false));
  for (const char* a : {"0.0.0.0", "::", "192.168.1.10"}) {
    auto r = check_tcp_address(a, false);
    ASSERT_FALSE(r) << a;
    EXPECT_NE(r.error().message().find("allow_remote"), std::string::npos) << r.error().message();
    EXPECT_TRUE(check_tcp_address(a, true)) << a;
  }
  EXPECT_FALSE(check_tcp_address("localhost", false));
  EXPECT_FALSE(check_tcp_address("localhost", true));
}

// ---- dispatcher --------------------------------------------------------------------------

TEST(AuthDispatch, AnythingBeforeLoginIsRefusedWithItsOwnCodeAndNotRun) {
  Dispatcher d(8);
  int runs = 0;
  d.add("poke", [&runs](const json&, CallContext&) { return ++runs; });
  add_auth_methods(d, kToken);
  CallContext ctx{7, Transport::kTcp, false};
  auto call = [&](const std::string& line) { return d.handle(line, ctx); };
  json r = call(R"({"jsonrpc":"2.0","id":1,"method":"poke"})");
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(r["id"], 1);
  r = call(R"({"jsonrpc":"2.0","id":2,"method":"no.such"})");
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << "even an unknown method: " << r;
  EXPECT_TRUE(call(R"({"jsonrpc":"2.0","method":"poke"})").is_null()) << "notification: no reply";
  r = call(R"([{"jsonrpc":"2.0","id":3,"method":"poke"}])");
  EXPECT_EQ(r[0]["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(runs, 0);

  r = call(
      R"({"jsonrpc":"2.0","id":4,"method":"auth.login","params":{"token":"wrong-token-wrong-token"}})");
  EXPECT_EQ(r["error"]["code"], code::kAuthFailed) << r;
  r = call(R"({"jsonrpc":"2.0","id":5,"method":"auth.login","params":[1]})");
  EXPECT_EQ(r["error"]["code"], code::kAuthFailed) << r;
  EXPECT_FALSE(ctx.authenticated);
  EXPECT_FALSE(ctx.close_after_reply);
  r = call(R"({"jsonrpc":"2.0","id":6,"method":"poke"})");
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(runs, 0);

  // A batch may log in and then call.
  r = call(std::string(R"([{"jsonrpc":"2.0","id":7,"method":"auth.login","params":{"token":")") +
           kToken + R"("}},{"jsonrpc":"2.0","id":8,"method":"poke"}])");
  EXPECT_EQ(r[0]["result"]["authenticated"], true) << r;
  EXPECT_EQ(r[1]["result"], 1) << r;
  EXPECT_TRUE(ctx.authenticated);
}

TEST(AuthDispatch, TheThirdWrongTokenAsksToClose) {
  Dispatcher d(8);
  add_auth_methods(d, kToken);
  CallContext ctx{7, Transport::kTcp, false};
  const std::string bad =
      R"({"jsonrpc":"2.0","id":1,"method":"auth.login","params":{"token":"x"}})";
  for (int i = 1; i <= kMaxLoginFailures; ++i) {
    const json r = d.handle(bad, ctx);
    EXPECT_EQ(r["error"]["code"], code::kAuthFailed);
    EXPECT_EQ(ctx.close_after_reply, i == kMaxLoginFailures) << i;
  }
}

TEST(AuthDispatch, UnixAndInProcessCallersNeedNoLogin) {
  Dispatcher d(8);
  d.add("poke", [](const json&, CallContext&) { return 1; });
  add_auth_methods(d, "");
  CallContext unix_ctx{1, Transport::kUnix, true};
  EXPECT_EQ(d.handle(R"({"jsonrpc":"2.0","id":1,"method":"poke"})", unix_ctx)["result"], 1);
  const json r = d.handle(R"({"jsonrpc":"2.0","id":2,"method":"auth.login"})", unix_ctx);
  EXPECT_EQ(r["result"]["required"], false) << r;
  CallContext local;
  EXPECT_EQ(d.handle(R"({"jsonrpc":"2.0","id":1,"method":"poke"})", local)["result"], 1);
}

// ---- a real server on TCP ----------------------------------------------------------------

/// A free loopback port (bound and released; a tiny race with other processes is tolerable).
unsigned short free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// A blocking TCP line client; reads give up after 10 s (a guard, not a timing assertion).
class TcpClient {
 public:
  explicit TcpClient(unsigned short port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval tv{10, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~TcpClient() { ::close(fd_); }
  bool connected() const { return connected_; }
  std::optional<std::string> read_line() {
    for (;;) {
      const std::size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      char chunk[4096];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  json call(const std::string& method, const json& params, int id) {
    json request{{"jsonrpc", "2.0"}, {"method", method}, {"id", id}};
    if (!params.is_null()) request["params"] = params;
    const std::string text = request.dump() + "\n";
    ::send(fd_, text.data(), text.size(), MSG_NOSIGNAL);
    const auto line = read_line();
    return line ? json::parse(*line) : json(nullptr);
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buffer_;
};

class TcpAuthTest : public ::testing::Test {
 protected:
  template <class F>
  auto on_io(F f) {
    std::packaged_task<decltype(f())()> task(std::move(f));
    auto result = task.get_future();
    boost::asio::post(io_, [&task] { task(); });
    return result.get();
  }
  std::string start(ServerConfig cfg) {
    cfg.socket_path = dir_.path + "/spmscand.sock";
    thread_ = std::thread([this] { io_.run(); });
    return on_io([this, cfg] {
      server_ = std::make_unique<Server>(io_, cfg);
      server_->add_method("stop", [this](const json&, CallContext&) { return ++stops_; });
      server_->set_status_source([] { return json{{"state", "idle"}}; });
      auto r = server_->listen();
      return r ? std::string() : r.error().message();
    });
  }
  ServerConfig tcp_config() {
    ServerConfig cfg;
    cfg.tcp_enabled = true;
    cfg.tcp_port = port_;
    cfg.tcp_token = kToken;
    return cfg;
  }
  void TearDown() override {
    if (thread_.joinable()) {
      on_io([this] {
        server_.reset();
        return 0;
      });
      work_.reset();
      thread_.join();
    }
  }

  TempDir dir_;
  unsigned short port_ = free_port();
  std::atomic<int> stops_{0};
  boost::asio::io_context io_;
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_{
      boost::asio::make_work_guard(io_)};
  std::thread thread_;
  std::unique_ptr<Server> server_;
};

TEST_F(TcpAuthTest, ATcpClientMustLogInFirstAndAUnixClientNeedNot) {
  ASSERT_EQ(start(tcp_config()), "");
  TcpClient c(port_);
  ASSERT_TRUE(c.connected());
  json r = c.call("stop", nullptr, 1);
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  r = c.call("status.subscribe", json::object(), 2);
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(stops_, 0) << "refused before auth.login, and not run";
  r = c.call("auth.login", {{"token", "not-the-token-0123456789"}}, 3);
  EXPECT_EQ(r["error"]["code"], code::kAuthFailed) << r;
  r = c.call("stop", nullptr, 4);
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(stops_, 0);
  r = c.call("auth.login", {{"token", kToken}}, 5);
  EXPECT_EQ(r["result"]["authenticated"], true) << r;
  r = c.call("stop", nullptr, 6);
  EXPECT_EQ(r["result"], 1) << r;
  EXPECT_EQ(stops_, 1);

  // A second TCP connection starts unauthenticated again.
  TcpClient other(port_);
  r = other.call("stop", nullptr, 1);
  EXPECT_EQ(r["error"]["code"], code::kAuthRequired) << r;
  EXPECT_EQ(stops_, 1);
}

TEST_F(TcpAuthTest, ThreeWrongTokensCloseTheConnection) {
  ASSERT_EQ(start(tcp_config()), "");
  TcpClient c(port_);
  ASSERT_TRUE(c.connected());
  for (int i = 1; i <= kMaxLoginFailures; ++i) {
    const json r = c.call("auth.login", {{"token", "wrong"}}, i);
    EXPECT_EQ(r["error"]["code"], code::kAuthFailed) << r;
  }
  EXPECT_EQ(c.read_line(), std::nullopt) << "closed after the last refusal";
}

TEST_F(TcpAuthTest, TcpWithoutATokenOrOnANonLoopbackAddressDoesNotListen) {
  ServerConfig cfg = tcp_config();
  cfg.tcp_token.clear();
  const std::string why = start(cfg);
  EXPECT_NE(why.find("/api/tcp/token_file"), std::string::npos) << why;
}

TEST_F(TcpAuthTest, ANonLoopbackAddressNeedsAllowRemote) {
  ServerConfig cfg = tcp_config();
  cfg.tcp_address = "0.0.0.0";
  const std::string why = start(cfg);
  EXPECT_NE(why.find("allow_remote"), std::string::npos) << why;
}

// ---- the Unix socket's file ---------------------------------------------------------------

TEST_F(TcpAuthTest, AWorldWritableSocketDirectoryWithoutStickyBitIsRefused) {
  ::chmod(dir_.path.c_str(), 0777);
  const std::string why = start(ServerConfig{});
  EXPECT_NE(why.find(dir_.path), std::string::npos) << why;
  EXPECT_NE(why.find("mode 0777"), std::string::npos) << why;
  EXPECT_NE(::access((dir_.path + "/spmscand.sock").c_str(), F_OK), 0) << "no socket left";
}

TEST_F(TcpAuthTest, AStickyWorldWritableDirectoryLikeTmpIsAccepted) {
  ::chmod(dir_.path.c_str(), 01777);
  EXPECT_EQ(start(ServerConfig{}), "");
}

TEST_F(TcpAuthTest, ASocketModeWritableByOthersIsRefused) {
  ServerConfig cfg;
  cfg.socket_mode = 0666;
  const std::string why = start(cfg);
  EXPECT_NE(why.find("/api/socket_mode"), std::string::npos) << why;
  EXPECT_NE(why.find("0666"), std::string::npos) << why;
  EXPECT_NE(::access((dir_.path + "/spmscand.sock").c_str(), F_OK), 0) << "no socket left";
}

}  // namespace
}  // namespace spmscan::rpc
