// config.cpp: parsing and validation of spmscand's configuration file, every field by JSON path.
#include "config/config.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "codec/fields.hpp"
#include "codec/settings_json.hpp"
#include "codec/thermal_json.hpp"
#include "drivers/driver.hpp"
#include "rpc/auth.hpp"
#include "rpc/tcp_address.hpp"
#include "schema/json_guard.hpp"

namespace spmscan::config {

using nlohmann::json;

namespace {

const std::vector<std::string> kLogLevels = {"trace", "debug",    "info", "warn",
                                             "error", "critical", "off"};

// $NAME when set and not empty, else "".
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

void read_setup(const json& j, engine::EngineSetup& s) {
  Fields f(j, "/engine");
  f.number("sample_rate_hz", s.sample_rate_hz, engine::EngineSetup::kMinSampleRateHz,
           engine::EngineSetup::kMaxSampleRateHz, "Hz");
  f.number("period_s", s.period_s, engine::EngineSetup::kMinPeriodS,
           engine::EngineSetup::kMaxPeriodS, "s");
  f.integer("lead_periods", s.lead_periods, 1, engine::EngineSetup::kMaxLeadPeriods);
  f.integer("rt_priority", s.rt_priority, 0, engine::EngineSetup::kMaxRtPriority);
  f.boolean("lock_memory", s.lock_memory);
  f.integer("cpu", s.cpu, -1, engine::EngineSetup::kMaxCpu);
  f.size("stack_bytes", s.stack_bytes, engine::EngineSetup::kMinStackBytes,
         engine::EngineSetup::kMaxStackBytes);
  f.number("heartbeat_timeout_s", s.heartbeat_timeout_s, engine::EngineSetup::kMinHeartbeatS,
           engine::EngineSetup::kMaxHeartbeatS, "s");
  f.number("underrun_fault_s", s.underrun_fault_s, engine::EngineSetup::kMinUnderrunFaultS,
           engine::EngineSetup::kMaxUnderrunFaultS, "s");
  f.boolean("stage_timing", s.stage_timing);
  f.finish();
  // A period must hold a whole number of samples for the blocks to tile time exactly.
  const double per_period = s.sample_rate_hz * s.period_s;
  if (per_period < 1 || std::abs(per_period - std::round(per_period)) > 1e-6) {
    refuse("/engine/period_s", s.period_s,
           "a multiple of 1/sample_rate_hz = " + std::to_string(1.0 / s.sample_rate_hz) + " s",
           "sample_rate_hz × period_s = " + std::to_string(per_period) +
               " samples is not a whole number ≥ 1");
  }
}

void read_driver(const json& j, DaemonConfig& c) {
  Fields f(j, "/driver");
  required(f, "name", "a driver name (" + driver_names() + ")");
  f.string("name", c.driver);
  if (make_driver(c.driver) == nullptr) {
    refuse("/driver/name", c.driver, "one of " + driver_names(), "unknown driver");
  }
  if (const json* o = f.object("options")) c.driver_options = *o;
  f.finish();
}

/// TCP access (docs/api.md): a literal address, loopback unless allow_remote; when enabled, a
/// token from a file only the daemon's user can read.
void check_tcp(rpc::ServerConfig& a) {
  if (auto r = rpc::check_tcp_address(a.tcp_address, a.tcp_allow_remote); !r) {
    throw FieldError{r.error()};
  }
  if (!a.tcp_enabled) return;
  auto token = rpc::read_token_file(a.tcp_token_file);
  if (!token) throw FieldError{token.error()};
  a.tcp_token = token.value();
}

void read_api(const json& j, rpc::ServerConfig& a) {
  Fields f(j, "/api");
  f.string("socket_path", a.socket_path);
  f.string("socket_group", a.socket_group);
  if (const json* tcp = f.object("tcp")) {
    Fields t(*tcp, "/api/tcp");
    t.boolean("enabled", a.tcp_enabled);
    t.string("address", a.tcp_address);
    if (auto r = rpc::tcp_bind_address(a.tcp_address); !r) throw FieldError{r.error()};
    int port = a.tcp_port;
    t.integer("port", port, 1, rpc::ServerConfig::kMaxPort);
    a.tcp_port = static_cast<unsigned short>(port);
    t.boolean("allow_remote", a.tcp_allow_remote);
    t.string("token_file", a.tcp_token_file);
    t.finish();
  }
  check_tcp(a);
  f.size("max_batch", a.max_batch, 1, rpc::ServerConfig::kMaxBatch);
  f.size("max_line_bytes", a.max_line_bytes, rpc::ServerConfig::kMinLineBytes,
         rpc::ServerConfig::kMaxLineBytes);
  f.size("send_queue_messages", a.send_queue_messages, 1, rpc::ServerConfig::kMaxSendQueue);
  f.size("max_clients", a.max_clients, 1, rpc::ServerConfig::kMaxClients);
  f.number("max_status_rate_hz", a.max_status_rate_hz, rpc::ServerConfig::kMinMaxStatusRateHz,
           rpc::ServerConfig::kMaxMaxStatusRateHz, "Hz");
  f.finish();
}

void read_profiles(const json& j, DaemonConfig& c) {
  Fields f(j, "/profiles");
  for (const auto& [name, p] : j.items()) {
    ModelProfile profile;
    api::read_profile(p, f.path(name), profile);
    f.get(name);
    c.profiles[name] = profile;
  }
  if (c.profiles.count("default") == 0) {
    throw FieldError{ParamError{"/profiles/default", "(missing)", "a model profile object",
                                "the profile \"default\" must exist"}};
  }
}

void read_defaults(const json& j, const engine::EngineSetup& setup, DaemonConfig& c) {
  Fields f(j, "/defaults");
  engine::Settings& d = c.defaults;
  if (const json* v = f.object("frame"))
    api::read_frame(*v, "/defaults/frame", setup.sample_rate_hz, d);
  if (const json* v = f.object("mode")) api::read_mode(*v, "/defaults/mode", d.trajectory);
  if (const json* v = f.object("window")) api::read_window(*v, "/defaults/window", d);
  if (const json* v = f.object("drift"))
    api::read_drift(*v, "/defaults/drift", d.drift, &d.drift_sensor);
  if (const json* v = f.object("correction")) {
    api::read_correction(*v, "/defaults/correction", d);
  }
  if (const json* v = f.object("thermal")) api::read_thermal(*v, "/defaults/thermal", d.thermal);
  f.boolean("hce_enabled", d.hce_enabled);
  std::vector<std::string> names;
  for (const auto& [name, p] : c.profiles)
    names.push_back(name);
  f.string("profile", d.profile, names);
  f.finish();
  const ModelProfile& p = c.profiles.at(d.profile);
  p.apply_to(d);
  d.trajectory.frame.sample_rate_hz = setup.sample_rate_hz;
  d.limits = c.hard_limits;
}

DaemonConfig read_config(const json& j) {
  DaemonConfig c;
  Fields f(j, "");
  if (const json* v = f.object("engine")) read_setup(*v, c.setup);
  if (const json* v = f.object("driver")) read_driver(*v, c);
  f.string("voltage_reference", c.voltage_reference, {"amplifier_input", "amplifier_output"});
  if (const json* v = f.object("limits")) api::read_limits(*v, "/limits", c.hard_limits);
  const json* profiles = f.object("profiles");
  if (profiles == nullptr) {
    throw FieldError{ParamError{"/profiles", "(missing)", "an object of model profiles",
                                "the profile \"default\" must exist"}};
  }
  read_profiles(*profiles, c);
  if (const json* v = f.object("defaults")) {
    read_defaults(*v, c.setup, c);
  } else {
    read_defaults(json::object(), c.setup, c);
  }
  if (const json* v = f.object("api")) read_api(*v, c.api);
  f.string("state_dir", c.state_dir);
  f.string("data_dir", c.data_dir);
  f.string("run_as_user", c.run_as_user);
  f.string("run_as_group", c.run_as_group);
  if (c.run_as_user.empty() && !c.run_as_group.empty()) {
    refuse("/run_as_group", c.run_as_group, "a group only together with /run_as_user");
  }
  f.string("log_level", c.log_level, kLogLevels);
  f.finish();
  // Where the files live: the config, else systemd's directories, else the FHS defaults.
  if (c.api.socket_path.empty()) {
    const std::string runtime = env("RUNTIME_DIRECTORY");
    c.api.socket_path =
        (runtime.empty() ? std::string("/run/spmscand") : runtime) + "/spmscand.sock";
  }
  if (c.state_dir.empty()) {
    const std::string state = env("STATE_DIRECTORY");
    c.state_dir = state.empty() ? std::string("/var/lib/spmscand") : state;
  }
  if (c.data_dir.empty()) c.data_dir = c.state_dir + "/data";
  return c;
}

}  // namespace

Result<DaemonConfig> parse(const std::string& text, const std::string& source) {
  auto parsed = schema::parse_json(text);
  if (!parsed) return ParamError{source, "(not JSON)", "a JSON object", parsed.error().message};
  const json j = std::move(parsed.value());
  try {
    DaemonConfig c = read_config(j);
    c.source = source;
    return c;
  } catch (const FieldError& e) {
    ParamError err = e.error;
    err.reason = err.reason.empty() ? "in " + source : err.reason + "; in " + source;
    return err;
  }
}

Result<DaemonConfig> load(const std::string& path) {
  if (path.empty()) return parse(embedded_default(), "(embedded default)");
  std::ifstream in(path, std::ios::binary);
  if (!in) return ParamError{"config", path, "a readable file", "cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return ParamError{"config", path, "a readable file", "read error"};
  return parse(text.str(), path);
}

}  // namespace spmscan::config
