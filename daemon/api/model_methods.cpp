// model_methods.cpp: model.get/set and model.profiles (list, select, save, delete).
#include <optional>

#include "api/handlers.hpp"
#include "codec/model_json.hpp"
#include "codec/settings_json.hpp"
#include "engine/snapshot.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

// A profile saved through the API (a configured name is never one).
std::optional<config::ModelProfile> saved_profile(const Context& c, const std::string& name) {
  if (c.config.profiles.count(name) != 0) return std::nullopt;
  return find_profile(c.config, c.persistence, name);
}

// A configured or saved profile.
std::optional<config::ModelProfile> find_profile(const Context& c, const std::string& name) {
  return find_profile(c.config, c.persistence, name);
}

json model_reply(const Context& c, const engine::Settings& s) {
  json m = model_json(s);
  const auto p = find_profile(c, s.profile);
  m["profile_modified"] = !p || !engine::same_model(s, *p);
  return m;
}

json model_set(const json& params, Context& c) {
  engine::Settings next = c.engine.settings();
  params_of(params);
  const json& p = params.is_null() ? json::object() : params;
  read_model(p, "", next);
  json patch = json::object();
  if (p.contains("x") || p.contains("y") || p.contains("minor_split_exponent") ||
      p.contains("minor_loops")) {
    patch["model"] = model_patch(next);
  }
  if (p.contains("hce_enabled")) patch["hce_enabled"] = next.hce_enabled;
  json reply = commit(c, next, patch);
  reply["model"] = model_reply(c, next);
  return reply;
}

json profiles_list(const Context& c) {
  json list = json::array();
  for (const auto& [name, p] : c.config.profiles) {
    json e = profile_json(p);
    e["name"] = name;
    e["source"] = "config";
    list.push_back(e);
  }
  const json& t = c.persistence.tunables();
  if (t.contains("profiles") && t["profiles"].is_object()) {
    for (const auto& [name, ignored] : t["profiles"].items()) {
      const auto p = saved_profile(c, name);
      if (!p || c.config.profiles.count(name) != 0) continue;
      json e = profile_json(*p);
      e["name"] = name;
      e["source"] = "saved";
      list.push_back(e);
    }
  }
  return {{"selected", c.engine.settings().profile}, {"profiles", list}};
}

json profiles(const json& params, Context& c) {
  config::Fields f = params_of(params);
  std::string action;
  config::required(f, "action", "one of list, select, save, delete");
  f.string("action", action, {"list", "select", "save", "delete"});
  if (action == "list") {
    f.finish();
    return profiles_list(c);
  }
  const std::string name = read_profile_name(f);
  engine::Settings next = c.engine.settings();
  if (action == "select") {
    f.finish();
    const auto p = find_profile(c, name);
    if (!p) config::refuse(f.path("name"), name, "the name of a profile (model.profiles list)");
    p->apply_to(next);
    next.profile = name;
    // The profile's model replaces any model set through model.set.
    json reply = commit(c, next, {{"profile", name}, {"model", nullptr}});
    reply["model"] = model_reply(c, next);
    return reply;
  }
  if (c.config.profiles.count(name) != 0) {
    config::refuse(f.path("name"), name, "a name that is not a configured profile",
                   "configured profiles change only in the config file");
  }
  if (action == "save") {
    config::ModelProfile p;
    f.string("description", p.description);
    f.finish();
    const std::string description = p.description;
    p = config::ModelProfile::of(next);
    p.description = description;
    next.profile = name;
    json reply = commit(
        c, next, {{"profiles", {{name, profile_json(p)}}}, {"profile", name}, {"model", nullptr}});
    reply["model"] = model_reply(c, next);
    return reply;
  }
  f.finish();  // delete
  if (!saved_profile(c, name)) {
    config::refuse(f.path("name"), name, "the name of a saved profile (model.profiles list)");
  }
  if (next.profile == name) {
    throw rpc::RpcError{rpc::code::kBusy,
                        "/name = \"" + name + "\" is in use: select another profile first",
                        {{"field", "/name"}, {"value", name}}};
  }
  json reply = json::object();
  auto saved = c.persistence.merge({{"profiles", {{name, nullptr}}}});
  if (!saved) report_save_error(c, reply, saved.error());
  reply["deleted"] = name;
  return reply;
}

}  // namespace

void register_model(rpc::Server& server, Context& ctx) {
  add(server, ctx, "model.get", [](const json& params, Context& c) {
    params_of(params).finish();
    return model_reply(c, c.engine.settings());
  });
  add(server, ctx, "model.set", model_set);
  add(server, ctx, "model.profiles", profiles);
}

}  // namespace spmscan::api
