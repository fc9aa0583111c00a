// dispatch.hpp: JSON-RPC 2.0 request validation, batches and method dispatch for one line.
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "rpc/server.hpp"

namespace spmscan::rpc {

/// The method table and the JSON-RPC 2.0 rules (spec: jsonrpc.org/specification): one request
/// or batch per line in, at most one reply line out. Transport-free, so the sockets and the
/// tests share it.
class Dispatcher {
 public:
  /// A dispatcher refusing batches of more than max_batch requests.
  explicit Dispatcher(std::size_t max_batch) : max_batch_(max_batch) {}

  /// Registers a method; a second registration of the same name is a programming error
  /// (std::invalid_argument).
  void add(const std::string& name, Handler h);

  /// The reply to one line (a request, a notification or a batch), or null when none is due.
  nlohmann::json handle(const std::string& line, CallContext& ctx) const;

  /// handle() serialized as one line (no newline); "" when no reply is due.
  std::string handle_line(const std::string& line, CallContext& ctx) const;

 private:
  nlohmann::json handle_one(const nlohmann::json& request, CallContext& ctx) const;

  std::size_t max_batch_;
  std::map<std::string, Handler, std::less<>> methods_;
};

/// A JSON-RPC error reply {"jsonrpc": "2.0", "error": {code, message[, data]}, "id": id}.
nlohmann::json error_reply(int code, const std::string& message, const nlohmann::json& id,
                           const nlohmann::json& data = nullptr);

/// Serializes a reply or notification as one line; invalid UTF-8 is replaced, never thrown.
std::string to_line(const nlohmann::json& message);

}  // namespace spmscan::rpc
