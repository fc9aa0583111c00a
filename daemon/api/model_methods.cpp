// model_methods.cpp: model.get/set, model.profiles (list, select, save, delete) and model.fit.
#include <cctype>
#include <cmath>
#include <optional>
#include <vector>

#include "api/handlers.hpp"
#include "api/settings_json.hpp"
#include "engine/snapshot.hpp"
#include "fit/fit.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxFitPoints = 200000;  // a fit runs on the API thread: bound its time
constexpr std::size_t kMaxNameLength = 64;

// A profile saved through the API (a configured name is never one).
std::optional<config::ModelProfile> saved_profile(const Context& c, const std::string& name) {
  if (c.config.profiles.count(name) != 0) return std::nullopt;
  return find_profile(c.config, c.persistence, name);
}

// A configured or saved profile.
std::optional<config::ModelProfile> find_profile(const Context& c, const std::string& name) {
  return find_profile(c.config, c.persistence, name);
}

// Profile names: 1 … 64 of [A-Za-z0-9_.-], so that they are safe in files and messages.
std::string read_name(config::Fields& f) {
  const std::string allowed = "1 … 64 characters of A–Z, a–z, 0–9, '_', '.', '-'";
  const json& v = config::required(f, "name", allowed);
  if (!v.is_string()) config::refuse(f.path("name"), v, allowed, "not a string");
  const std::string name = v.get<std::string>();
  bool ok = !name.empty() && name.size() <= kMaxNameLength;
  for (const char ch : name) {
    ok =
        ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '-');
  }
  if (!ok) config::refuse(f.path("name"), v, allowed);
  return name;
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
  if (p.contains("x") || p.contains("y") || p.contains("minor_split_exponent")) {
    patch["model"] = {{"x", to_json(next.loops[0])},
                      {"y", to_json(next.loops[1])},
                      {"minor_split_exponent", next.hce.minor_split_exponent}};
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
  const std::string name = read_name(f);
  engine::Settings next = c.engine.settings();
  if (action == "select") {
    f.finish();
    const auto p = find_profile(c, name);
    if (!p) config::refuse(f.path("name"), name, "the name of a profile (model.profiles list)");
    next.loops = p->loops;
    next.hce = p->hce;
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
    p.loops = next.loops;
    p.hce = next.hce;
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

std::vector<double> read_points(config::Fields& f, const std::string& key) {
  const json& v = config::required(f, key, "an array of numbers");
  const std::string at = f.path(key);
  if (!v.is_array()) config::refuse(at, v, "an array of numbers", "wrong type");
  if (v.size() > kMaxFitPoints) {
    config::refuse(at, json(v.size()),
                   "at most " + std::to_string(kMaxFitPoints) + " points (model.fit's cap)",
                   "array length");
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& e = v[i];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      config::refuse(at + "/" + std::to_string(i), e, "a finite number");
    }
    out.push_back(e.get<double>());
  }
  return out;
}

json fit(const json& params, Context& c) {
  config::Fields f = params_of(params);
  std::string axis;
  config::required(f, "axis", "x or y");
  f.string("axis", axis, {"x", "y"});
  const std::vector<double> drive = read_points(f, "drive_V");
  const std::vector<double> displacement = read_points(f, "displacement_nm");
  if (drive.size() != displacement.size()) {
    config::refuse(f.path("displacement_nm"), json(displacement.size()),
                   std::to_string(drive.size()) + " points (as many as /drive_V)", "array length");
  }
  FitOptions options;
  std::string model = "improved";
  f.string("model", model, {"1995", "improved"});
  options.model = model == "1995" ? FitModel::k1995 : FitModel::kImproved;
  f.integer("m", options.m, 0, kMaxPower);
  if (options.m != 0 && options.m % 2 == 0) {
    config::refuse(f.path("m"), options.m, "0 (automatic) or an odd integer 1 … 99");
  }
  f.integer("n", options.n, 0, kMaxPower);
  bool apply = false;
  f.boolean("apply", apply);
  f.finish();
  auto r = fit_loop(drive, displacement, options);
  if (!r) {
    // fit_loop names its inputs x (the drive) and y (the response).
    ParamError e = r.error();
    e.field = e.field == "x" ? "/drive_V" : e.field == "y" ? "/displacement_nm" : "/" + e.field;
    throw rpc::to_rpc_error(e);
  }
  const FitResult& fr = r.value();
  json reply = {{"axis", axis},
                {"loop", to_json(fr.params)},
                {"m", fr.m},
                {"n", fr.n},
                {"converged", fr.converged},
                {"status", fit_status_name(fr.status)},
                {"residual_std_nm", fr.residual_std},
                {"bic", fr.bic},
                {"errors",
                 {{"max_abs_nm", fr.errors.max_abs},
                  {"max_rel_percent", fr.errors.max_rel_percent},
                  {"mean_rel_percent", fr.errors.mean_rel_percent},
                  {"rms_nm", fr.errors.rms},
                  {"points", fr.errors.points}}},
                {"applied", false}};
  if (apply) {
    engine::Settings next = c.engine.settings();
    next.loops[axis == "x" ? 0 : 1] = read_loop(to_json(fr.params), "/loop");
    json done = commit(c, next,
                       {{"model",
                         {{"x", to_json(next.loops[0])},
                          {"y", to_json(next.loops[1])},
                          {"minor_split_exponent", next.hce.minor_split_exponent}}}});
    reply.update(done);
    reply["applied"] = true;
  }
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
  add(server, ctx, "model.fit", fit);
}

}  // namespace spmscan::api
