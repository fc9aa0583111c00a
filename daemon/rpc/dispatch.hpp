// dispatch.hpp: JSON-RPC 2.0 request validation, batches and method dispatch for one line.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rpc/server.hpp"

namespace spmscan::rpc {

/// One request of a line that names a registered method: what to run and how to answer it.
struct Call {
  const Handler* handler = nullptr;
  MethodClass method_class = MethodClass::kWork;
  std::string method;
  nlohmann::json params;  ///< null when absent
  nlohmann::json id;      ///< null for a notification
  bool notification = false;
  std::size_t slot = 0;  ///< its reply's place in Plan::replies
};

/// A parsed line: the replies known without running anything (invalid requests, unknown
/// methods) and the calls still to run, whose replies go into their slots.
struct Plan {
  bool batch = false;
  std::vector<nlohmann::json> replies;  ///< one per request; null: none (yet)
  std::vector<Call> calls;
};

/// The reply to one call: result or error, null for a notification. Never throws.
nlohmann::json run_call(const Call& call, CallContext& ctx);
/// True when the caller may run `c`: logged in, or `c` is auth.login.
bool admitted(const Call& c, const CallContext& ctx);
/// The kAuthRequired reply of a call that was not admitted (null for a notification).
nlohmann::json auth_required(const Call& c);
/// Drops every call the caller may not run, answering each with auth_required(). The server
/// runs a line's control calls in order first (so an auth.login before them admits them), then
/// gates the line's work calls with the login state that left.
void gate(Plan& plan, const CallContext& ctx);
/// The reply of a plan whose calls have run: one object, a batch array, or null when none.
nlohmann::json plan_reply(const Plan& plan);

/// The method table and the JSON-RPC 2.0 rules (spec: jsonrpc.org/specification): one request
/// or batch per line in, at most one reply line out. Transport-free, so the sockets and the
/// tests share it.
class Dispatcher {
 public:
  /// A dispatcher refusing batches of more than max_batch requests.
  explicit Dispatcher(std::size_t max_batch) : max_batch_(max_batch) {}

  /// Registers a method of class `c`; a second registration of the same name is a programming
  /// error (std::invalid_argument).
  void add(const std::string& name, Handler h, MethodClass c = MethodClass::kWork);

  /// Parses and validates one line into its calls (nothing runs). The handlers it points to
  /// live as long as the dispatcher.
  Plan plan(const std::string& line) const;

  /// The reply to one line (a request, a notification or a batch), or null when none is due;
  /// every call runs here, on the caller's thread, in order.
  nlohmann::json handle(const std::string& line, CallContext& ctx) const;

  /// handle() serialized as one line (no newline); "" when no reply is due.
  std::string handle_line(const std::string& line, CallContext& ctx) const;

 private:
  /// Plans one request into `plan`: a known reply in its slot, or a call.
  void plan_one(nlohmann::json& request, Plan& plan) const;

  struct Method {
    Handler handler;
    MethodClass method_class;
  };
  std::size_t max_batch_;
  std::map<std::string, Method, std::less<>> methods_;
};

/// A JSON-RPC error reply {"jsonrpc": "2.0", "error": {code, message[, data]}, "id": id}.
nlohmann::json error_reply(int code, const std::string& message, const nlohmann::json& id,
                           const nlohmann::json& data = nullptr);

/// Serializes a reply or notification as one line; invalid UTF-8 is replaced, never thrown.
std::string to_line(const nlohmann::json& message);

}  // namespace spmscan::rpc
