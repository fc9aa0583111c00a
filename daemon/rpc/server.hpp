// server.hpp: JSON-RPC 2.0 over line-delimited JSON on a Unix socket (and TCP when configured).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "model/result.hpp"
#include "rpc/error_code.hpp"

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
inline constexpr int kServerFull = -32005;     ///< max_clients connected: sent once, then closed
inline constexpr int kQueueFull = -32006;      ///< the request worker's queue is full: retry later
inline constexpr int kAuthRequired = -32010;   ///< TCP: a method before a successful auth.login
inline constexpr int kAuthFailed = -32011;     ///< auth.login with a wrong or malformed token
}  // namespace code

/// The lowest status.subscribe rate (a push every 100 s); the highest is max_status_rate_hz.
inline constexpr double kMinStatusRateHz = 0.01;
/// Default caps of the request worker's queue: lines of work waiting or running per client,
/// and in all (ServerConfig::work_queue_per_client, work_queue_total).
inline constexpr std::size_t kWorkQueuePerClient = 16;
/// Lines longer than this are parsed on the request worker too, and their control elements run
/// after their work: parsing megabytes of a fit's data must not hold up the API thread.
inline constexpr std::size_t kInlineParseBytes = 64 * 1024;
inline constexpr std::size_t kWorkQueueTotal = 256;

/// Where a method runs. kControl: at once on the API thread, never behind other work — only for
/// handlers that return in microseconds and touch nothing a work method writes unguarded
/// (emergency_stop, scan.stop, status.get, fault.reset, status.subscribe). kWork: on the request
/// worker thread, one at a time in arrival order (setters, fits, anything that reads settings or
/// config or does I/O).
enum class MethodClass : std::uint8_t { kWork, kControl };

/// An error a handler throws; the server turns it into the JSON-RPC error object. `message`
/// names the offending field by its JSON path and the allowed range.
struct RpcError {
  int code = code::kInvalidParams;
  std::string message;
  nlohmann::json data = nullptr;  ///< optional structured detail (e.g. {"field": "/x", …})
};

/// An RpcError from a rejected parameter: the code of its kind (code_of), its message
/// ("/x = 5 is invalid: allowed …") and a data object {"field", "value", "allowed"} a client can
/// act on.
inline RpcError to_rpc_error(const ParamError& e) {
  return RpcError{code_of(e.kind), e.message(),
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

/// A method: params (object, array or null) → result; throws RpcError to refuse. Called on the
/// API thread (kControl) or the worker thread (kWork).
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
  std::size_t max_clients = 128;     ///< further connections get one kServerFull line, then close
  double max_status_rate_hz = 50.0;  ///< highest status.subscribe rate (≥ kMinStatusRateHz)
  std::size_t work_queue_per_client = kWorkQueuePerClient;  ///< lines of work queued per client
  std::size_t work_queue_total = kWorkQueueTotal;           ///< lines of work queued in all

  // The bounds the config applies to these (their one home; spmscand.schema.json documents them).
  static constexpr int kMaxPort = 65535;                   ///< tcp_port (lowest 1)
  static constexpr std::size_t kMinLineBytes = 1024;       ///< max_line_bytes, lowest
  static constexpr std::size_t kMaxLineBytes = 64u << 20;  ///< max_line_bytes, highest
  static constexpr std::size_t kMaxBatch = 4096;           ///< max_batch (lowest 1)
  static constexpr std::size_t kMaxSendQueue = 1u << 16;   ///< send_queue_messages (≥ 1)
  static constexpr std::size_t kMaxClients = 4096;         ///< max_clients (lowest 1)
  static constexpr double kMinMaxStatusRateHz = 0.1;       ///< max_status_rate_hz, lowest
  static constexpr double kMaxMaxStatusRateHz = 1000.0;    ///< max_status_rate_hz, highest
};

/// The JSON-RPC server. Runs on the caller's io_context (the API thread) plus one request worker
/// thread of its own; every member is called on the API thread (or while it does not run).
/// Control methods run inline; the work methods of a line run on the worker, in arrival order,
/// and their reply is sent when done (replies are matched by id: a control reply may overtake
/// the same client's earlier work replies; work replies keep their order). A batch's control
/// elements run at once, its work elements on the worker, and one reply array is sent when all
/// are done. A full work queue answers at once with kQueueFull. Built-in methods: status.subscribe
/// {"rate_hz": r} (push "status.update" notifications whose params are a top-level JSON merge patch
/// (RFC 7386) from the client's last push: the members whose value changed, nested values compared
/// and sent whole, removed members as null; the first push after a subscribe holds all) and
/// status.unsubscribe. A client that does not read its replies is dropped, never allowed to
/// stall the others.
class Server {
 public:
  /// Creates (not yet listening).
  Server(boost::asio::io_context& io, const ServerConfig& cfg);
  ~Server();

  /// Registers a method under its dotted name, to run as `c` says.
  void add_method(const std::string& name, Handler h, MethodClass c = MethodClass::kWork);
  /// The status object pushed to subscribers (called on the API thread at the push rate).
  void set_status_source(std::function<nlohmann::json()> source);
  /// Answers a lone call of the kControl method `name` with params absent, null or {} by the
  /// result text `text` gives, serialized once and shared by every caller (status.get: once per
  /// engine update), with no json tree per request. Other calls of `name` (other params, in a
  /// batch) run the handler add_method registered under it, which must give the same result.
  void add_shared_text(const std::string& name,
                       std::function<std::shared_ptr<const std::string>()> text);
  /// Where client events go (connections, drops, refusals) for the caller to log.
  void on_client_event(ClientEventCallback callback);

  /// Binds and listens (removes a stale socket file first); error text names the path.
  Result<bool> listen();
  /// Stops accepting and closes every client; removes the socket file. Does not wait for the
  /// worker: a job running finishes, and its reply is dropped.
  void close();

  /// Runs `job` on the request worker after the work queued before it (e.g. a config reload);
  /// false when the queue is full or the worker stopped.
  bool post_work(std::function<void()> job);
  /// Stops the worker: nothing queued starts any more; waits up to `timeout` for the job that
  /// runs. True when the worker thread has ended; false when a job still runs.
  bool stop_worker(std::chrono::milliseconds timeout);

  /// Handles one request line and returns the reply line without its newline ("" when no reply
  /// is due: notifications); the sockets' parsing and dispatch, every call run inline on the
  /// caller's thread (for tests).
  std::string handle_line(const std::string& line, CallContext& ctx);

  std::size_t clients() const;            ///< connected clients
  std::uint64_t dropped_clients() const;  ///< clients dropped for a full send queue, since start

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spmscan::rpc
