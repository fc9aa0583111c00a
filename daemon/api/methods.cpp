// methods.cpp: registration of every method, the start-up settings, and reload on SIGHUP.
#include "api/methods.hpp"

#include <functional>

#include "api/handlers.hpp"
#include "codec/settings_json.hpp"
#include "codec/thermal_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

// The frame part of the settings (window placement and raster timing), as scan.frame.set has it.
void copy_frame(const engine::Settings& from, engine::Settings& to) {
  to.window.centre_x_nm = from.window.centre_x_nm;
  to.window.centre_y_nm = from.window.centre_y_nm;
  to.window.size_x_nm = from.window.size_x_nm;
  to.window.size_y_nm = from.window.size_y_nm;
  to.window.rotation_rad = from.window.rotation_rad;
  to.trajectory.frame = from.trajectory.frame;
}

// The mode part (everything of the trajectory but the frame).
void copy_mode(const engine::Settings& from, engine::Settings& to) {
  const RasterConfig frame = to.trajectory.frame;
  to.trajectory = from.trajectory;
  to.trajectory.frame = frame;
}

// Applies one persisted section to `s` through a copy: a section that fails leaves s as it was
// and is reported.
void apply_section(const json& tunables, const std::string& key, engine::Settings& s,
                   std::vector<std::string>* warnings,
                   const std::function<void(const json&, engine::Settings&)>& read) {
  if (!tunables.contains(key)) return;
  engine::Settings trial = s;
  try {
    read(tunables.at(key), trial);
    s = std::move(trial);
  } catch (const config::FieldError& e) {
    warnings->push_back("tunables.json: " + e.error.message() + "; the section is ignored");
  }
}

}  // namespace

void register_methods(rpc::Server& server, Context& ctx) {
  register_info(server, ctx);
  register_scan(server, ctx);
  register_model(server, ctx);
  register_fit(server, ctx);
  register_state(server, ctx);
  register_calibrate(server, ctx);
}

engine::Settings initial_settings(const config::DaemonConfig& config, Persistence& persistence,
                                  std::vector<std::string>* warnings) {
  persistence.load(warnings);
  const json& t = persistence.tunables();
  engine::Settings s = config.defaults;
  s.limits = config.hard_limits;
  const double rate = config.setup.sample_rate_hz;
  apply_section(t, "profile", s, warnings, [&](const json& j, engine::Settings& out) {
    if (!j.is_string()) config::refuse("/profile", j, "a profile name");
    const auto p = find_profile(config, persistence, j.get<std::string>());
    if (!p) config::refuse("/profile", j, "the name of a configured or saved profile");
    p->apply_to(out);
    out.profile = j.get<std::string>();
  });
  apply_section(t, "model", s, warnings,
                [](const json& j, engine::Settings& out) { read_model(j, "/model", out); });
  apply_section(t, "correction", s, warnings, [](const json& j, engine::Settings& out) {
    read_correction(j, "/correction", out);
  });
  apply_section(t, "thermal", s, warnings, [](const json& j, engine::Settings& out) {
    read_thermal(j, "/thermal", out.thermal);
  });
  apply_section(t, "hce_enabled", s, warnings, [](const json& j, engine::Settings& out) {
    if (!j.is_boolean()) config::refuse("/hce_enabled", j, "true or false");
    out.hce_enabled = j.get<bool>();
  });
  apply_section(t, "frame", s, warnings,
                [&](const json& j, engine::Settings& out) { read_frame(j, "/frame", rate, out); });
  apply_section(t, "mode", s, warnings, [](const json& j, engine::Settings& out) {
    read_mode(j, "/mode", out.trajectory);
  });
  apply_section(t, "drift", s, warnings, [](const json& j, engine::Settings& out) {
    read_drift(j, "/drift", out.drift, &out.drift_sensor);
  });
  apply_section(t, "limits", s, warnings, [&](const json& j, engine::Settings& out) {
    engine::Limits l = config.hard_limits;
    read_limits(j, "/limits", l);
    out.limits = clamp_to(l, config.hard_limits, warnings);
  });
  return s;
}

Result<bool> reload(Context& ctx, config::DaemonConfig fresh, std::vector<std::string>* notes) {
  std::vector<std::string> ignored;
  if (notes == nullptr) notes = &ignored;
  const config::DaemonConfig& old = ctx.config;
  const Persistence& p = ctx.persistence;
  const engine::Settings& d = fresh.defaults;
  engine::Settings next = ctx.engine.settings();
  // Config-only parts always follow the file; the tunables only where the API did not set them.
  next.window.calibration = d.window.calibration;
  next.window.plane_gx = d.window.plane_gx;
  next.window.plane_gy = d.window.plane_gy;
  next.z_volts_per_nm = d.z_volts_per_nm;
  if (!p.has("thermal")) next.thermal = d.thermal;
  if (!p.has("correction")) {
    next.correction = d.correction;
    next.correction_max_error_nm = d.correction_max_error_nm;
  }
  if (!p.has("frame")) copy_frame(d, next);
  if (!p.has("mode")) copy_mode(d, next);
  if (!p.has("drift")) next.drift = d.drift;
  if (!p.has("hce_enabled")) next.hce_enabled = d.hce_enabled;
  if (!p.has("model")) {
    auto profile = p.has("profile") ? find_profile(fresh, p, next.profile) : std::nullopt;
    if (p.has("profile") && !profile) {
      notes->push_back("the selected profile \"" + next.profile + "\" no longer exists; using \"" +
                       d.profile + "\"");
    }
    if (!profile) {
      profile = fresh.profiles.at(d.profile);
      next.profile = d.profile;
    }
    profile->apply_to(next);
  }
  next.limits =
      p.has("limits") ? clamp_to(next.limits, fresh.hard_limits, notes) : fresh.hard_limits;
  auto applied = ctx.engine.apply(next, fresh.hard_limits);
  if (!applied) return applied.error();
  // What the running engine and sockets were built with stays until a restart.
  if (fresh.setup.sample_rate_hz != old.setup.sample_rate_hz ||
      fresh.setup.period_s != old.setup.period_s ||
      fresh.setup.lead_periods != old.setup.lead_periods ||
      fresh.setup.rt_priority != old.setup.rt_priority ||
      fresh.setup.lock_memory != old.setup.lock_memory || fresh.setup.cpu != old.setup.cpu ||
      fresh.setup.stack_bytes != old.setup.stack_bytes) {
    notes->push_back("/engine changed: takes effect at the next restart");
  }
  if (fresh.driver != old.driver || fresh.driver_options != old.driver_options) {
    notes->push_back("/driver changed: takes effect at the next restart");
  }
  if (fresh.api.socket_path != old.api.socket_path ||
      fresh.api.socket_group != old.api.socket_group ||
      fresh.api.tcp_enabled != old.api.tcp_enabled ||
      fresh.api.tcp_address != old.api.tcp_address || fresh.api.tcp_port != old.api.tcp_port) {
    notes->push_back("/api sockets changed: take effect at the next restart");
  }
  if (fresh.state_dir != old.state_dir) {
    notes->push_back("/state_dir changed: takes effect at the next restart");
  }
  fresh.setup = old.setup;
  fresh.driver = old.driver;
  fresh.driver_options = old.driver_options;
  fresh.api = old.api;
  fresh.state_dir = old.state_dir;
  ctx.config = std::move(fresh);
  return true;
}

}  // namespace spmscan::api
