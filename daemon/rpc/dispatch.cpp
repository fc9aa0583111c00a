// dispatch.cpp: JSON-RPC 2.0 request validation, batches and method dispatch for one line.
#include "rpc/dispatch.hpp"
#include "rpc/auth.hpp"

#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

namespace spmscan::rpc {

using nlohmann::json;

namespace {

/// Why a request object is not a valid JSON-RPC 2.0 request; nullopt when it is one.
std::optional<std::string> invalid_reason(const json& r) {
  if (!r.is_object()) return "request must be an object, not " + std::string(r.type_name());
  for (const auto& [key, value] : r.items()) {
    if (key != "jsonrpc" && key != "method" && key != "params" && key != "id") {
      return "/" + key +
             " is not a member of a JSON-RPC 2.0 request (allowed: jsonrpc, method, "
             "params, id)";
    }
  }
  if (r.contains("id")) {
    const json& id = r["id"];
    if (!id.is_string() && !id.is_number() && !id.is_null()) {
      return "/id must be a string, number or null";
    }
  }
  if (!r.contains("jsonrpc") || r["jsonrpc"] != "2.0") return "/jsonrpc must be \"2.0\"";
  if (!r.contains("method") || !r["method"].is_string()) return "/method must be a string";
  if (r.contains("params") && !r["params"].is_object() && !r["params"].is_array()) {
    return "/params must be an object or array";
  }
  return std::nullopt;
}

/// The id to answer an invalid request with: its own when that is valid, else null.
json reply_id(const json& r) {
  if (!r.is_object() || !r.contains("id")) return nullptr;
  const json& id = r["id"];
  return id.is_string() || id.is_number() ? id : json(nullptr);
}

}  // namespace

json error_reply(int code, const std::string& message, const json& id, const json& data) {
  json error{{"code", code}, {"message", message}};
  if (!data.is_null()) error["data"] = data;
  return json{{"jsonrpc", "2.0"}, {"error", std::move(error)}, {"id", id}};
}

std::string to_line(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

void Dispatcher::add(const std::string& name, Handler h) {
  if (!methods_.emplace(name, std::move(h)).second) {
    throw std::invalid_argument("rpc method registered twice: " + name);
  }
}

json Dispatcher::handle(const std::string& line, CallContext& ctx) const {
  json request;
  try {
    request = json::parse(line);
  } catch (const json::parse_error& e) {
    return error_reply(code::kParseError, std::string("parse error: ") + e.what(), nullptr);
  }
  if (!request.is_array()) return handle_one(request, ctx);

  if (request.empty()) {
    return error_reply(code::kInvalidRequest, "batch must not be empty", nullptr);
  }
  if (request.size() > max_batch_) {
    return error_reply(
        code::kBatchTooLarge,
        "batch of " + std::to_string(request.size()) +
            " requests is invalid: allowed at most max_batch = " + std::to_string(max_batch_),
        nullptr, json{{"size", request.size()}, {"max_batch", max_batch_}});
  }
  json replies = json::array();
  for (const json& r : request) {
    json reply = handle_one(r, ctx);
    if (!reply.is_null()) replies.push_back(std::move(reply));
  }
  return replies.empty() ? json(nullptr) : replies;
}

std::string Dispatcher::handle_line(const std::string& line, CallContext& ctx) const {
  const json reply = handle(line, ctx);
  return reply.is_null() ? std::string() : to_line(reply);
}

json Dispatcher::handle_one(const json& r, CallContext& ctx) const {
  if (auto why = invalid_reason(r)) return error_reply(code::kInvalidRequest, *why, reply_id(r));

  // A notification is not answered, not even with an error (JSON-RPC 2.0, section 4.1).
  const bool notification = !r.contains("id");
  const json id = notification ? json(nullptr) : r["id"];
  const std::string& name = r["method"].get_ref<const std::string&>();
  if (!ctx.authenticated && name != kLoginMethod) {
    // Not executed, whatever it is: a TCP connection must log in first (docs/api.md).
    if (notification) return nullptr;
    return error_reply(code::kAuthRequired,
                       "authentication required: call auth.login {\"token\": …} first on a TCP "
                       "connection",
                       id, json{{"method", name}});
  }
  const auto method = methods_.find(name);
  if (method == methods_.end()) {
    if (notification) return nullptr;
    return error_reply(code::kMethodNotFound, "/method \"" + name + "\" is not a method", id,
                       json{{"method", name}});
  }
  const json params = r.contains("params") ? r["params"] : json(nullptr);
  try {
    json result = method->second(params, ctx);
    if (notification) return nullptr;
    return json{{"jsonrpc", "2.0"}, {"result", std::move(result)}, {"id", id}};
  } catch (const RpcError& e) {
    return notification ? json(nullptr) : error_reply(e.code, e.message, id, e.data);
  } catch (const std::exception& e) {
    return notification ? json(nullptr)
                        : error_reply(code::kInternal, std::string("internal error: ") + e.what(),
                                      id, json{{"method", name}});
  }
}

}  // namespace spmscan::rpc
