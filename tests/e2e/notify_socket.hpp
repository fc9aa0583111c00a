// notify_socket.hpp: the service manager's side of sd_notify — a datagram socket the test owns.
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace spmscan::e2e {

/// An AF_UNIX SOCK_DGRAM socket bound at a path, as systemd's NOTIFY_SOCKET is; each datagram
/// is one sd_notify message of newline-separated "NAME=value" assignments.
class NotifySocket {
 public:
  /// Binds at `path`; check ok().
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (fd_ < 0 || path.size() >= sizeof addr.sun_path) return;
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    if (bound_) ::unlink(path_.c_str());
  }

  bool ok() const { return bound_; }  ///< bound and listening

  /// The assignments of the next datagram, or nullopt after `timeout`.
  std::optional<std::vector<std::string>> receive(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return std::nullopt;
    std::vector<std::string> lines;
    std::istringstream in(std::string(buf, static_cast<std::size_t>(n)));
    for (std::string l; std::getline(in, l);)
      if (!l.empty()) lines.push_back(l);
    return lines;
  }

  /// Reads datagrams until one holds `assignment` ("READY=1"), for at most `timeout`; every
  /// assignment seen on the way is appended to `seen` (when given).
  bool await(const std::string& assignment, std::chrono::milliseconds timeout,
             std::vector<std::string>* seen = nullptr) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      const auto msg = receive(left);
      if (!msg) return false;
      bool hit = false;
      for (const auto& a : *msg) {
        if (seen) seen->push_back(a);
        hit = hit || a == assignment;
      }
      if (hit) return true;
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

}  // namespace spmscan::e2e
