// handlers.cpp: error mapping of the methods and the apply-then-persist step every change takes.
#include "api/handlers.hpp"

#include "codec/settings_json.hpp"

#include <cctype>
#include <utility>

namespace spmscan::api {

using nlohmann::json;

void add(rpc::Server& server, Context& ctx, const std::string& name, Method m, rpc::MethodClass c) {
  server.add_method(
      name,
      [&ctx, m = std::move(m)](const json& params, rpc::CallContext&) {
        try {
          return m(params, ctx);
        } catch (const config::FieldError& e) {
          throw rpc::to_rpc_error(e.error);
        }
      },
      c);
}

json commit(Context& ctx, const engine::Settings& next, const json& patch) {
  auto applied = ctx.engine.apply(next);
  if (!applied) throw rpc::to_rpc_error(applied.error());
  json reply = {{"settings_version", applied.value()}};
  if (!patch.empty()) {
    auto saved = ctx.persistence.merge(patch);
    if (!saved) report_save_error(ctx, reply, saved.error());
  }
  return reply;
}

void report_save_error(Context& ctx, json& reply, const ParamError& e) {
  reply["save_error"] = e.message();
  if (ctx.warn) ctx.warn("tunables: the change is in force but not saved: " + e.message());
}

std::optional<config::ModelProfile> find_profile(const config::DaemonConfig& config,
                                                 const Persistence& persistence,
                                                 const std::string& name) {
  const auto it = config.profiles.find(name);
  if (it != config.profiles.end()) return it->second;
  const json& t = persistence.tunables();
  if (!t.contains("profiles") || !t["profiles"].is_object() || !t["profiles"].contains(name)) {
    return std::nullopt;
  }
  config::ModelProfile p;
  try {
    read_profile(t["profiles"][name], "/profiles/" + name, p);
  } catch (const config::FieldError&) {
    return std::nullopt;
  }
  return p;
}

std::string read_profile_name(config::Fields& f, const std::string& key) {
  const std::string allowed = "1 … 64 characters of A–Z, a–z, 0–9, '_', '.', '-'";
  const json& v = config::required(f, key, allowed);
  if (!v.is_string()) config::refuse(f.path(key), v, allowed, "not a string");
  const std::string name = v.get<std::string>();
  bool ok = !name.empty() && name.size() <= kMaxProfileNameLength;
  for (const char ch : name) {
    ok =
        ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-');
  }
  if (!ok) config::refuse(f.path(key), v, allowed);
  return name;
}

config::Fields params_of(const json& params) {
  if (!params.is_null() && !params.is_object()) {
    config::refuse("", params, "named params: an object {…}", "positional params are not used");
  }
  return config::Fields(params, "", true);
}

}  // namespace spmscan::api
