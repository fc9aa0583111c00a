// dispatch.cpp: JSON-RPC 2.0 request validation, batches and method dispatch for one line.
#include "rpc/dispatch.hpp"
#include "rpc/auth.hpp"

#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

#include "schema/json_guard.hpp"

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

void Dispatcher::add(const std::string& name, Handler h, MethodClass c) {
  if (!methods_.emplace(name, Method{std::move(h), c}).second) {
    throw std::invalid_argument("rpc method registered twice: " + name);
  }
}

Plan Dispatcher::plan(const std::string& line) const {
  Plan plan;
  schema::JsonResult parsed = schema::parse_json(line);
  if (!parsed) {
    const schema::JsonError& e = parsed.error();
    plan.replies.push_back(
        error_reply(code::kParseError, "parse error: " + e.message, nullptr,
                    json{{"kind", schema::json_error_kind_name(e.kind)}, {"offset", e.offset}}));
    return plan;
  }
  json request = std::move(parsed.value());
  if (!request.is_array()) {
    plan_one(request, plan);
    return plan;
  }

  if (request.empty()) {
    plan.replies.push_back(error_reply(code::kInvalidRequest, "batch must not be empty", nullptr));
    return plan;
  }
  if (request.size() > max_batch_) {
    plan.replies.push_back(error_reply(
        code::kBatchTooLarge,
        "batch of " + std::to_string(request.size()) +
            " requests is invalid: allowed at most max_batch = " + std::to_string(max_batch_),
        nullptr, json{{"size", request.size()}, {"max_batch", max_batch_}}));
    return plan;
  }
  plan.batch = true;
  for (json& r : request)
    plan_one(r, plan);
  return plan;
}

bool admitted(const Call& c, const CallContext& ctx) {
  return ctx.authenticated || c.method == kLoginMethod;
}

json auth_required(const Call& c) {
  // Not executed, whatever it is: a TCP connection must log in first (docs/api.md).
  if (c.notification) return nullptr;
  return error_reply(
      code::kAuthRequired,
      "authentication required: call auth.login {\"token\": …} first on a TCP connection", c.id,
      json{{"method", c.method}});
}

void gate(Plan& plan, const CallContext& ctx) {
  if (ctx.authenticated) return;
  std::vector<Call> allowed;
  for (Call& c : plan.calls) {
    if (admitted(c, ctx)) {
      allowed.push_back(std::move(c));
    } else {
      plan.replies[c.slot] = auth_required(c);
    }
  }
  plan.calls = std::move(allowed);
}

json Dispatcher::handle(const std::string& line, CallContext& ctx) const {
  Plan p = plan(line);
  for (const Call& c : p.calls)
    p.replies[c.slot] = admitted(c, ctx) ? run_call(c, ctx) : auth_required(c);
  return plan_reply(p);
}

std::string Dispatcher::handle_line(const std::string& line, CallContext& ctx) const {
  const json reply = handle(line, ctx);
  return reply.is_null() ? std::string() : to_line(reply);
}

void Dispatcher::plan_one(json& r, Plan& plan) const {
  const std::size_t slot = plan.replies.size();
  plan.replies.emplace_back(nullptr);
  if (auto why = invalid_reason(r)) {
    plan.replies[slot] = error_reply(code::kInvalidRequest, *why, reply_id(r));
    return;
  }
  // A notification is not answered, not even with an error (JSON-RPC 2.0, section 4.1).
  const bool notification = !r.contains("id");
  const json id = notification ? json(nullptr) : r["id"];
  const std::string& name = r["method"].get_ref<const std::string&>();
  const auto method = methods_.find(name);
  if (method == methods_.end()) {
    // No handler: run_call answers "not a method" (after the login gate, which comes first).
    plan.calls.push_back(
        Call{nullptr, MethodClass::kControl, name, nullptr, id, notification, slot});
    return;
  }
  // The params move into the call (a fit's arrays can be megabytes).
  plan.calls.push_back(Call{&method->second.handler, method->second.method_class, name,
                            r.contains("params") ? std::move(r["params"]) : json(nullptr), id,
                            notification, slot});
}

json run_call(const Call& c, CallContext& ctx) {
  if (c.handler == nullptr) {
    if (c.notification) return nullptr;
    return error_reply(code::kMethodNotFound, "/method \"" + c.method + "\" is not a method", c.id,
                       json{{"method", c.method}});
  }
  try {
    json result = (*c.handler)(c.params, ctx);
    if (c.notification) return nullptr;
    return json{{"jsonrpc", "2.0"}, {"result", std::move(result)}, {"id", c.id}};
  } catch (const RpcError& e) {
    return c.notification ? json(nullptr) : error_reply(e.code, e.message, c.id, e.data);
  } catch (const std::exception& e) {
    return c.notification ? json(nullptr)
                          : error_reply(code::kInternal, std::string("internal error: ") + e.what(),
                                        c.id, json{{"method", c.method}});
  }
}

json plan_reply(const Plan& plan) {
  if (!plan.batch) return plan.replies.empty() ? json(nullptr) : plan.replies.front();
  json replies = json::array();
  for (const json& r : plan.replies) {
    if (!r.is_null()) replies.push_back(r);
  }
  return replies.empty() ? json(nullptr) : replies;
}

}  // namespace spmscan::rpc
