// test_client_fixture.hpp: a stand-in spmscand for the client tests — canned JSON-RPC replies on
// a Unix socket, every request recorded — and a fixture that runs spmscan or Python against it.
#pragma once

#include <signal.h>

#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace spmscan::testing_cli {

/// A JSON-RPC server on a Unix socket, run by its own thread. Each request is recorded; a
/// script per method gives the messages sent back (replies and notifications, in order);
/// a method without a script is answered with a null result.
class FakeDaemon {
 public:
  using json = nlohmann::json;
  /// The messages to send for a request, in order.
  using Script = std::function<std::vector<json>(const json& request)>;

  /// Listens on `socket_path` at once.
  explicit FakeDaemon(const std::filesystem::path& socket_path)
      : acceptor_(io_, boost::asio::local::stream_protocol::endpoint(socket_path.string())) {
    accept();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~FakeDaemon() {
    boost::asio::post(io_, [this] { io_.stop(); });
    thread_.join();
  }

  /// Answers `method` with the messages `script` makes.
  void script(const std::string& method, Script s) {
    std::lock_guard lock(mutex_);
    scripts_[method] = std::move(s);
  }
  /// Answers `method` with `result`.
  void result(const std::string& method, json r) {
    script(method, [r](const json& req) { return std::vector<json>{reply(req, r)}; });
  }
  /// Answers `method` with an error object.
  void error(const std::string& method, int code, const std::string& message) {
    script(method, [=](const json& req) {
      return std::vector<json>{{{"jsonrpc", "2.0"},
                                {"id", req["id"]},
                                {"error", {{"code", code}, {"message", message}}}}};
    });
  }

  /// Every request received so far.
  std::vector<json> requests() const {
    std::lock_guard lock(mutex_);
    return requests_;
  }
  /// Blocks until a request for `method` has arrived.
  void wait_for(const std::string& method) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] {
      for (const json& r : requests_)
        if (r.value("method", "") == method) return true;
      return false;
    });
  }

  /// The reply to `req` with `result`.
  static json reply(const json& req, json result) {
    return {{"jsonrpc", "2.0"}, {"id", req["id"]}, {"result", std::move(result)}};
  }
  /// A notification, e.g. status.update.
  static json notification(const std::string& method, json params) {
    return {{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}};
  }

 private:
  using socket = boost::asio::local::stream_protocol::socket;

  struct Session : std::enable_shared_from_this<Session> {
    Session(socket s, FakeDaemon& d) : sock(std::move(s)), daemon(d) {}
    socket sock;
    FakeDaemon& daemon;
    std::string in, out;

    void read() {
      boost::asio::async_read_until(
          sock, boost::asio::dynamic_buffer(in), '\n',
          [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
            if (ec) return;
            const std::string line = self->in.substr(0, n - 1);
            self->in.erase(0, n);
            self->out.clear();
            for (const json& m : self->daemon.answer(json::parse(line)))
              self->out += m.dump() + "\n";
            boost::asio::async_write(self->sock, boost::asio::buffer(self->out),
                                     [self](const boost::system::error_code& e, std::size_t) {
                                       if (!e) self->read();
                                     });
          });
    }
  };

  void accept() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, socket s) {
      if (ec) return;
      std::make_shared<Session>(std::move(s), *this)->read();
      accept();
    });
  }

  std::vector<json> answer(const json& request) {
    Script s;
    {
      std::lock_guard lock(mutex_);
      requests_.push_back(request);
      const auto it = scripts_.find(request.value("method", ""));
      if (it != scripts_.end()) s = it->second;
    }
    cv_.notify_all();
    if (!request.contains("id")) return {};
    return s ? s(request) : std::vector<json>{reply(request, nullptr)};
  }

  boost::asio::io_context io_;
  boost::asio::local::stream_protocol::acceptor acceptor_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Script> scripts_;
  std::vector<json> requests_;
  std::thread thread_;
};

/// A fresh directory with a FakeDaemon listening in it, and ways to run clients against it.
class ClientFixture : public CliFixture {
 protected:
  void SetUp() override {
    CliFixture::SetUp();
    socket_ = file("spmscand.sock");
    daemon_ = std::make_unique<FakeDaemon>(socket_);
  }
  void TearDown() override {
    daemon_.reset();
    CliFixture::TearDown();
  }

  /// spmscan `args` followed by --socket and the fake daemon's socket.
  Outcome client(std::vector<std::string> args, const std::string& input = "") const {
    args.push_back("--socket");
    args.push_back(socket_.string());
    return run(args, input);
  }

  /// Starts `argv` (argv[0] the program's path) with stdout and stderr to files; see finish().
  pid_t spawn(const std::vector<std::string>& argv) const {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, file("spawn.out").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, file("spawn.err").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> copy = argv;
    std::vector<char*> args;
    for (auto& a : copy)
      args.push_back(a.data());
    args.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, copy[0].c_str(), &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    EXPECT_EQ(rc, 0) << "posix_spawn " << argv[0];
    return pid;
  }
  /// Waits for a spawned program and collects what it printed.
  Outcome finish(pid_t pid) const {
    Outcome r;
    int status = 0;
    waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read(file("spawn.out"));
    r.err = read(file("spawn.err"));
    return r;
  }

  /// The requests the daemon received, the method of each.
  std::vector<std::string> methods() const {
    std::vector<std::string> m;
    for (const auto& r : daemon_->requests())
      m.push_back(r.value("method", ""));
    return m;
  }

  fs::path socket_;
  std::unique_ptr<FakeDaemon> daemon_;
};

}  // namespace spmscan::testing_cli
