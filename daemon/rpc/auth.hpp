// auth.hpp: TCP access control — the token file, its constant-time check, the loopback rule.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "model/result.hpp"
#include "rpc/dispatch.hpp"

namespace spmscan::rpc {

/// The method a TCP connection must call first: auth.login {"token": "…"}.
inline constexpr const char* kLoginMethod = "auth.login";
/// A token file holds one token of kMinTokenBytes … kMaxTokenBytes printable ASCII characters
/// without spaces (e.g. `openssl rand -hex 32`); one trailing newline is allowed.
inline constexpr std::size_t kMinTokenBytes = 16;
inline constexpr std::size_t kMaxTokenBytes = 1024;
/// After this many wrong tokens on one connection the daemon closes it.
inline constexpr int kMaxLoginFailures = 3;

/// The token in `path`, refused (field /api/tcp/token_file, naming the path) unless the file is
/// a regular file (not a symlink) owned by the daemon's effective user, of mode 0600 or
/// stricter (no group or other bits), holding one token as described above.
Result<std::string> read_token_file(const std::string& path);

/// True when `presented` equals `expected`, in a time that depends only on the length of
/// `presented` (never on where the two differ, nor on the secret's length or content).
bool token_equal(std::string_view presented, std::string_view expected);

/// Whether `address` may be bound (field /api/tcp/address): a literal IPv4 or IPv6 address,
/// a loopback one (127.0.0.0/8, ::1) unless `allow_remote`.
Result<bool> check_tcp_address(const std::string& address, bool allow_remote);
/// True when `address` is a literal loopback address.
bool is_loopback_address(const std::string& address);

/// Registers auth.login on `d`: with `token` (empty when TCP is off) it authenticates the
/// calling connection; on a connection that needs no login (Unix socket) it succeeds at once.
void add_auth_methods(Dispatcher& d, std::string token);

}  // namespace spmscan::rpc
