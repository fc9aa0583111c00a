// client_connection.hpp: one synchronous JSON-RPC 2.0 connection to spmscand (Unix socket or TCP).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace spmscan::cli {

/// The daemon answered a request with a JSON-RPC error object.
class RpcCallError : public std::runtime_error {
 public:
  /// `code` and `message` as the error object gave them; `data` its optional detail.
  RpcCallError(int code, const std::string& message, nlohmann::json data);
  int code() const { return code_; }                       ///< the JSON-RPC error code
  const nlohmann::json& data() const { return data_; }     ///< the error's "data", or null
  const std::string& message() const { return message_; }  ///< the error's "message"

 private:
  int code_;
  std::string message_;
  nlohmann::json data_;
};

/// The socket spmscand listens on when neither --socket nor SPMSCAN_SOCKET says otherwise:
/// $RUNTIME_DIRECTORY/spmscand.sock (its first entry), else /run/spmscand/spmscand.sock.
std::string default_socket_path();

/// A connection: requests carry increasing ids; a reply is matched by its id, and the
/// notifications (e.g. status.update) that arrive meanwhile are kept for next_notification().
/// Every failure — connect, timeout, a closed or garbled stream — throws std::runtime_error
/// with a message naming the socket; an error reply throws RpcCallError.
class Connection {
 public:
  /// Connects to `socket_path`; `timeout` bounds the connect and every wait for a reply.
  Connection(std::string socket_path, std::chrono::milliseconds timeout);
  /// Connects over TCP to `host_port` ("127.0.0.1:7766", "[::1]:7766") and logs in with
  /// auth.login {"token": token} (spmscand refuses every other method before it).
  Connection(const std::string& host_port, const std::string& token,
             std::chrono::milliseconds timeout);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Sends {"jsonrpc":"2.0","id":n,"method":…,"params":…} (params left out when null) and
  /// returns the reply's result.
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nullptr);

  /// The next notification (the whole message: method and params), waiting at most `wait`;
  /// nullopt when none came in time or SIGINT/SIGTERM arrived (see interrupted()).
  std::optional<nlohmann::json> next_notification(std::chrono::milliseconds wait);

  /// Makes SIGINT and SIGTERM end the waits of next_notification() instead of the process.
  void catch_interrupts();
  /// True once SIGINT or SIGTERM arrived after catch_interrupts().
  bool interrupted() const;

  const std::string& socket_path() const {
    return path_;
  }  ///< the path (or host:port) connected to

 private:
  struct Impl;
  std::string path_;
  std::chrono::milliseconds timeout_;
  std::uint64_t next_id_ = 1;
  std::deque<nlohmann::json> notifications_;
  std::unique_ptr<Impl> impl_;

  // The next whole message, waiting at most `wait`; nullopt on timeout, or on a signal when
  // `interruptible`.
  std::optional<nlohmann::json> read_message(std::chrono::milliseconds wait, bool interruptible);
};

}  // namespace spmscan::cli
