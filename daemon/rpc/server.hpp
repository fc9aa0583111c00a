// server.hpp: JSON-RPC 2.0 over line-delimited JSON on a Unix socket (and TCP when configured).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "model/result.hpp"

namespace spmscan::rpc {

/// Standard JSON-RPC 2.0 codes and spmscand's application codes (documented in docs/api.md).
namespace code {
inline constexpr int kParseError = -32700;
inline constexpr int kInvalidRequest = -32600;
inline constexpr int kMethodNotFound = -32601;
inline constexpr int kInvalidParams = -32602;
inline constexpr int kInternal = -32603;
inline constexpr int kBusy = -32001;           ///< not allowed in the engine's present state
inline constexpr int kFault = -32002;          ///< a fault is latched: fault.reset first
inline constexpr int kRange = -32003;          ///< the frame's drive would leave the voltage limits
inline constexpr int kBatchTooLarge = -32004;  ///< a batch beyond the configured cap
inline constexpr int kAuthRequired = -32010;   ///< TCP: a method before a successful auth.login
inline constexpr int kAuthFailed = -32011;     ///< auth.login with a wrong or malformed token
}  // namespace code

/// An error a handler throws; the server turns it into the JSON-RPC error object. `message`
/// names the offending field by its JSON path and the allowed range.
struct RpcError {
  int code = code::kInvalidParams;
  std::string message;
  nlohmann::json data = nullptr;  ///< optional structured detail (e.g. {"field": "/x", …})
};

/// An RpcError from a rejected parameter: its message ("/x = 5 is invalid: allowed …") and a
/// data object {"field", "value", "allowed"} a client can act on.
inline RpcError to_rpc_error(const ParamError& e, int error_code = code::kInvalidParams) {
  return RpcError{error_code, e.message(),
                  nlohmann::json{{"field", e.field}, {"value", e.value}, {"allowed", e.allowed}}};
}

/// How a caller reached the server: in process (tests), the Unix socket, or TCP.
enum class Transport : std::uint8_t { kLocal, kUnix, kTcp };

/// Who is calling (for subscriptions, access control and logging). A session keeps one for
/// the life of its connection.
struct CallContext {
  std::uint64_t client_id = 0;
  Transport transport = Transport::kLocal;
  bool authenticated = true;       ///< false on TCP until auth.login succeeds
  int failed_logins = 0;           ///< wrong tokens on this connection
  bool close_after_reply = false;  ///< set by auth.login after kMaxLoginFailures wrong tokens
};

/// A method: params (object, array or null) → result; throws RpcError to refuse.
using Handler = std::function<nlohmann::json(const nlohmann::json& params, CallContext& ctx)>;

/// What happened to a client connection, reported to the caller's callback for logging.
enum class ClientEvent : std::uint8_t {
  kConnected,    ///< accepted
  kClosed,       ///< the client closed, or the server did
  kDropped,      ///< its send queue overflowed: it does not read its replies
  kRefused,      ///< max_clients reached: closed at once
  kLineTooLong,  ///< a request line exceeded max_line_bytes: parse error sent, then closed
  kError,        ///< accept, socket or status-source failure (detail says which)
};
const char* client_event_name(ClientEvent e);  ///< "connected", "closed", …

/// Receives client events (on the API thread): the client id (0 when none), what happened, and
/// a detail text ("unix", "send queue full: 256 messages", the error text).
using ClientEventCallback =
    std::function<void(std::uint64_t client_id, ClientEvent event, const std::string& detail)>;

/// Server settings (the config's "api" object).
struct ServerConfig {
  std::string socket_path;                ///< Unix socket path (resolved by the config)
  std::string socket_group;               ///< group of the socket file; empty: the process's group
  unsigned socket_mode = 0660;            ///< file mode of the socket
  bool tcp_enabled = false;               ///< listen on TCP too
  std::string tcp_address = "127.0.0.1";  ///< TCP bind address (loopback by default)
  unsigned short tcp_port = 7766;         ///< TCP port
  bool tcp_allow_remote = false;          ///< a non-loopback tcp_address is allowed
  std::string tcp_token_file;             ///< the file the token was read from
  std::string tcp_token;                  ///< what auth.login must present on TCP
  std::size_t max_line_bytes = 1 << 20;   ///< longest request line; longer: parse error, dropped
  std::size_t max_batch = 64;             ///< largest batch; larger: one kBatchTooLarge error
  std::size_t send_queue_messages = 256;  ///< per client; a client whose queue overflows is dropped
  std::size_t max_clients = 64;           ///< further connections are closed at once
  double max_status_rate_hz = 50.0;       ///< highest status.subscribe rate
};

/// The JSON-RPC server. Runs on the caller's io_context (one API thread); every member is called
/// on that thread (or while it does not run). Built-in methods: status.subscribe {"rate_hz": r}
/// (push "status.update" notifications whose params are a top-level JSON merge patch (RFC 7386)
/// from the client's last push: the members whose value changed, nested values compared and
/// sent whole, removed members as null; the first push after a subscribe holds all) and
/// status.unsubscribe. A client that does not read its replies is dropped, never allowed to
/// stall the others.
class Server {
 public:
  /// Creates (not yet listening).
  Server(boost::asio::io_context& io, const ServerConfig& cfg);
  ~Server();

  /// Registers a method under its dotted name.
  void add_method(const std::string& name, Handler h);
  /// The status object pushed to subscribers (called on the API thread at the push rate).
  void set_status_source(std::function<nlohmann::json()> source);
  /// Where client events go (connections, drops, refusals) for the caller to log.
  void on_client_event(ClientEventCallback callback);

  /// Binds and listens (removes a stale socket file first); error text names the path.
  Result<bool> listen();
  /// Stops accepting and closes every client; removes the socket file.
  void close();

  /// Handles one request line and returns the reply line without its newline ("" when no reply
  /// is due: notifications); the same code path the sockets use, for tests.
  std::string handle_line(const std::string& line, CallContext& ctx);

  std::size_t clients() const;            ///< connected clients
  std::uint64_t dropped_clients() const;  ///< clients dropped for a full send queue, since start

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spmscan::rpc
