// auth.cpp: TCP access control — the token file, its constant-time check, the loopback rule.
#include "rpc/auth.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/asio/ip/address.hpp>

namespace spmscan::rpc {

using nlohmann::json;

namespace {

constexpr const char* kTokenField = "/api/tcp/token_file";

std::string octal(unsigned mode) {
  char text[16];
  std::snprintf(text, sizeof text, "0%o", mode);
  return text;
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

ParamError token_error(const std::string& path, const std::string& reason) {
  return ParamError{kTokenField, quoted(path),
                    "a regular file of mode 0600 or stricter owned by the daemon's user (uid " +
                        std::to_string(::geteuid()) + "), holding one token of " +
                        std::to_string(kMinTokenBytes) + " … " + std::to_string(kMaxTokenBytes) +
                        " printable characters",
                    reason};
}

/// The file's bytes (at most `limit` + 1 are read, so a longer file shows as too long).
Result<std::string> read_limited(int fd, const std::string& path, std::size_t limit) {
  std::string text;
  std::array<char, 4096> chunk{};
  while (text.size() <= limit) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return token_error(path, "read: " + std::string(std::strerror(errno)));
    if (n == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  return text;
}

/// Checks the open file's type, owner and mode.
std::optional<ParamError> check_file(int fd, const std::string& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    return token_error(path, "fstat: " + std::string(std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) return token_error(path, path + " is not a regular file");
  if (st.st_uid != ::geteuid()) {
    return token_error(path, path + " is owned by uid " + std::to_string(st.st_uid) +
                                 ", not the daemon's uid " + std::to_string(::geteuid()));
  }
  const unsigned mode = st.st_mode & 07777;
  if ((mode & 077) != 0) {
    return token_error(path, path + " has mode " + octal(mode) +
                                 ": group or others may read it (chmod 600 " + path + ")");
  }
  return std::nullopt;
}

}  // namespace

Result<std::string> read_token_file(const std::string& path) {
  if (path.empty()) return token_error(path, "TCP is enabled, so a token file is required");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    return token_error(path, err == ELOOP ? path + " is a symbolic link"
                                          : "open: " + std::string(std::strerror(err)));
  }
  std::optional<ParamError> bad = check_file(fd, path);
  Result<std::string> text =
      bad ? Result<std::string>(*bad) : read_limited(fd, path, kMaxTokenBytes + 2);
  ::close(fd);
  if (!text) return text;
  std::string token = text.value();
  if (!token.empty() && token.back() == '\n') token.pop_back();
  if (!token.empty() && token.back() == '\r') token.pop_back();
  if (token.size() < kMinTokenBytes || token.size() > kMaxTokenBytes) {
    return token_error(path, path + " holds " + std::to_string(token.size()) + " bytes" +
                                 (token.empty() ? " (empty)" : ""));
  }
  for (const char c : token) {
    if (c < '!' || c > '~') {
      return token_error(path, path + " holds a space, a control character or a non-ASCII byte");
    }
  }
  return token;
}

bool token_equal(std::string_view presented, std::string_view expected) {
  // Every byte of `presented` is compared against the secret (cycled; a secret is never
  // empty), and the lengths are folded in: no early exit, no branch on the secret.
  unsigned diff = presented.size() == expected.size() ? 0u : 1u;
  const std::size_t n = expected.size();
  if (n == 0) return false;
  for (std::size_t i = 0; i < presented.size(); ++i) {
    diff |= static_cast<unsigned char>(presented[i]) ^ static_cast<unsigned char>(expected[i % n]);
  }
  return diff == 0;
}

bool is_loopback_address(const std::string& address) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(address, ec);
  return !ec && a.is_loopback();
}

Result<bool> check_tcp_address(const std::string& address, bool allow_remote) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(address, ec);
  if (ec) {
    return ParamError{"/api/tcp/address", quoted(address),
                      "a literal IPv4 or IPv6 address (loopback: 127.0.0.1 or ::1)",
                      "not an address: " + ec.message() + "; host names are not resolved"};
  }
  if (!a.is_loopback() && !allow_remote) {
    return ParamError{"/api/tcp/address", quoted(address),
                      "a loopback address (127.0.0.0/8, ::1) unless /api/tcp/allow_remote is true",
                      "a non-loopback bind exposes the controller to the network"};
  }
  return true;
}

void add_auth_methods(Dispatcher& d, std::string token) {
  d.add(
      kLoginMethod,
      [token = std::move(token)](const json& params, CallContext& ctx) -> json {
        if (ctx.transport != Transport::kTcp) {
          return json{{"authenticated", true}, {"required", false}};
        }
        const json* presented = nullptr;
        if (params.is_object() && params.size() == 1 && params.contains("token") &&
            params["token"].is_string()) {
          presented = &params["token"];
        }
        const bool ok = presented != nullptr && !token.empty() &&
                        token_equal(presented->get_ref<const std::string&>(), token);
        if (ok) {
          ctx.authenticated = true;
          return json{{"authenticated", true}, {"required", true}};
        }
        ctx.authenticated = false;
        ++ctx.failed_logins;
        const int left = kMaxLoginFailures - ctx.failed_logins;
        if (left <= 0) ctx.close_after_reply = true;
        const std::string what = presented == nullptr
                                     ? "params must be {\"token\": \"…\"} (a string)"
                                     : "the token is wrong";
        throw RpcError{
            code::kAuthFailed,
            "auth.login refused: " + what +
                (left > 0 ? "; " + std::to_string(left) + " attempts left on this connection"
                          : "; closing the connection"),
            json{{"attempts_left", std::max(left, 0)}}};
      },
      MethodClass::kControl);  // it changes the session's own login state, on the API thread
}

}  // namespace spmscan::rpc
