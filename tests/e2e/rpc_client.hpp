// rpc_client.hpp: a small blocking JSON-RPC 2.0 line client (Unix socket or TCP), for the e2e
// tests.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace spmscan::e2e {

/// One connection to spmscand: writes request lines, reads reply lines. Notifications the
/// daemon pushes (no "id") are skipped while waiting for a reply.
class RpcClient {
 public:
  RpcClient() = default;
  RpcClient(const RpcClient&) = delete;
  RpcClient& operator=(const RpcClient&) = delete;
  RpcClient(RpcClient&& o) noexcept : fd_(o.fd_), buf_(std::move(o.buf_)), next_id_(o.next_id_) {
    o.fd_ = -1;
  }
  ~RpcClient() { close(); }

  /// Connects to the socket at `path`; false (errno kept in error()) when it cannot.
  bool connect(const std::string& path) {
    close();
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return fail_errno("socket");
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path.size() >= sizeof addr.sun_path) return fail("socket path too long: " + path);
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      fail_errno("connect " + path);
      close();
      return false;
    }
    return true;
  }
  /// Connects to 127.0.0.1:`port` over TCP; false (errno kept in error()) when it cannot.
  bool connect_tcp(unsigned short port) {
    close();
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return fail_errno("socket");
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      fail_errno("connect 127.0.0.1:" + std::to_string(port));
      close();
      return false;
    }
    return true;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    buf_.clear();
  }
  bool connected() const { return fd_ >= 0; }          ///< a socket is open
  const std::string& error() const { return error_; }  ///< what the last failure was

  /// Sends one raw line (a newline is appended); false on a write error.
  bool send_line(const std::string& line) {
    const std::string out = line + "\n";
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::send(fd_, out.data() + done, out.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return fail_errno("send");
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  /// The next line the daemon sends, or nullopt after `timeout` or at end of stream.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const std::size_t nl = buf_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        fail("timeout waiting for a reply");
        return std::nullopt;
      }
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, static_cast<int>(left.count()));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) continue;
      char chunk[65536];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        fail("connection closed");
        return std::nullopt;
      }
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// Sends a raw line and returns the parsed reply whose "id" is `id` (skipping notifications);
  /// a null json when none arrives in time or the reply is not JSON.
  nlohmann::json exchange(const std::string& line, const nlohmann::json& id,
                          std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    if (!send_line(line)) return nullptr;
    for (;;) {
      const auto l = read_line(timeout);
      if (!l) return nullptr;
      const nlohmann::json j = nlohmann::json::parse(*l, nullptr, false);
      if (j.is_discarded()) {
        fail("reply is not JSON: " + *l);
        return nullptr;
      }
      if (!j.is_object() || !j.contains("id")) continue;  // a notification
      if (j["id"] == id) return j;
    }
  }

  /// Calls `method` with `params` and returns the whole reply object ({"result"} or {"error"}).
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nullptr,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const int id = next_id_++;
    nlohmann::json req{{"jsonrpc", "2.0"}, {"id", id}, {"method", method}};
    if (!params.is_null()) req["params"] = params;
    return exchange(req.dump(), id, timeout);
  }

 private:
  bool fail(const std::string& what) {
    error_ = what;
    return false;
  }
  bool fail_errno(const std::string& what) { return fail(what + ": " + std::strerror(errno)); }

  int fd_ = -1;
  std::string buf_;
  int next_id_ = 1;
  std::string error_;
};

}  // namespace spmscan::e2e
