// socket_fixture.hpp: a real Server on a Unix socket on its own io thread, and a blocking line
// client, for the socket tests.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <nlohmann/json.hpp>

#include "rpc/server.hpp"

namespace spmscan::rpc::test {

using nlohmann::json;
using namespace std::chrono_literals;

/// A blocking line client on a Unix socket; reads give up after 10 s so a bug cannot hang the
/// suite (a guard, not a timing assertion).
class LineClient {
 public:
  explicit LineClient(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path.copy(addr.sun_path, sizeof addr.sun_path - 1);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    timeval tv{10, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~LineClient() { ::close(fd_); }
  LineClient(const LineClient&) = delete;
  LineClient& operator=(const LineClient&) = delete;

  bool connected() const { return connected_; }
  void send(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::send(fd_, text.data() + done, text.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return;
      done += static_cast<std::size_t>(n);
    }
  }
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }
  /// The next line without its newline; nullopt at end of stream (or the guard timeout).
  std::optional<std::string> read_line() {
    for (;;) {
      const std::size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      char chunk[65536];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  json call(const std::string& method, const json& params, int id) {
    json request{{"jsonrpc", "2.0"}, {"method", method}, {"id", id}};
    if (!params.is_null()) request["params"] = params;
    send(request.dump() + "\n");
    const auto line = read_line();
    return line ? json::parse(*line) : json(nullptr);
  }
  /// The value the server's "ping" method echoes back (null on failure).
  json ping(const json& value, int id) {
    const json r = call("ping", json::array({value}), id);
    return r.contains("result") ? r["result"][0] : json(nullptr);
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buffer_;
};

/// A temporary directory, removed with what is left in it.
struct TempDir {
  TempDir() {
    char name[] = "/tmp/spmscan-rpc-XXXXXX";
    path = ::mkdtemp(name);
  }
  ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
  std::string path;
};

/// A Server living on its own io_context thread; every access goes through on_io().
class SocketTest : public ::testing::Test {
 protected:
  /// Runs f on the io thread and returns its result.
  template <class F>
  auto on_io(F f) {
    std::packaged_task<decltype(f())()> task(std::move(f));
    auto result = task.get_future();
    boost::asio::post(io_, [&task] { task(); });
    return result.get();
  }
  /// Starts a server on `cfg` with "ping" (a work method echoing its params) and whatever
  /// `methods` registers.
  void start(ServerConfig cfg, const std::function<void(Server&)>& methods = {}) {
    cfg.socket_path = dir_.path + "/spmscand.sock";
    path_ = cfg.socket_path;
    thread_ = std::thread([this] { io_.run(); });
    listen_ = on_io([this, cfg, &methods] {
      server_ = std::make_unique<Server>(io_, cfg);
      server_->add_method("ping", [](const json& p, CallContext&) { return p; });
      if (methods) methods(*server_);
      server_->set_status_source([this] {
        std::lock_guard lock(status_mutex_);
        return status_;
      });
      server_->on_client_event([this](std::uint64_t, ClientEvent e, const std::string&) {
        std::lock_guard lock(events_mutex_);
        events_.push_back(e);
      });
      auto r = server_->listen();
      return r ? std::string() : r.error().message();
    });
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
  void set_status(json s) {
    std::lock_guard lock(status_mutex_);
    status_ = std::move(s);
  }
  int count_events(ClientEvent e) {
    std::lock_guard lock(events_mutex_);
    return static_cast<int>(std::count(events_.begin(), events_.end(), e));
  }
  /// Polls `done` on the io thread until it holds or a 20 s guard passes.
  template <class F>
  bool eventually(F done) {
    for (int i = 0; i < 2000; ++i) {
      if (on_io(done)) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  TempDir dir_;
  std::string path_;
  std::string listen_;
  boost::asio::io_context io_;
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_{
      boost::asio::make_work_guard(io_)};
  std::thread thread_;
  std::unique_ptr<Server> server_;
  std::mutex status_mutex_;
  json status_ = json::object();
  std::mutex events_mutex_;
  std::vector<ClientEvent> events_;
};

}  // namespace spmscan::rpc::test
