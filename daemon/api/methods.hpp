// methods.hpp: spmscand's JSON-RPC methods on the engine — registration, context and reload.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/fit_job.hpp"
#include "api/persistence.hpp"
#include "config/config.hpp"
#include "engine/engine.hpp"
#include "model/result.hpp"
#include "rpc/server.hpp"

namespace spmscan::api {

class CalibJob;

/// What the methods act on. The caller (main) owns every member. Work methods (and the SIGHUP
/// reload) run on the request worker only, one at a time, so config and persistence need no
/// lock; control methods (API thread) touch only the engine's thread-safe control calls.
struct Context {
  engine::Engine& engine;        ///< the running engine
  config::DaemonConfig& config;  ///< the validated config (hard limits, profiles, defaults)
  Persistence& persistence;      ///< <state_dir>/tunables.json
  /// When the daemon started, for server.info's uptime.
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  std::string version = "0.1.0";  ///< reported by server.info
  /// Where a warning goes (the daemon sets it to its log): e.g. a change in force but not saved.
  std::function<void(const std::string&)> warn = nullptr;
  /// The model.fit in progress (status.get shows it, model.fit.cancel stops it).
  std::shared_ptr<FitJob> fit = std::make_shared<FitJob>();
  /// The calibration run (calibrate.*; register_methods makes it on the engine when null).
  /// Last: destroyed first, it stops and joins its thread while the rest is still there.
  std::shared_ptr<CalibJob> calib = nullptr;
};

/// Registers every method (server.info, status.get, scan.*, move.to, model.*, drift.*,
/// limits.*, state.reset, fault.reset, emergency_stop) and the status source of
/// status.subscribe. ctx must outlive the server.
void register_methods(rpc::Server& server, Context& ctx);

/// The engine's status as the JSON object of status.get and status.update.
nlohmann::json status_json(const Context& ctx);

/// The settings to start the engine with: the config's defaults overridden by the persisted
/// tunables (persisted limits clamped to the hard ones). Problems with the tunables file are
/// returned in `warnings` for the caller to log; they never make this fail.
engine::Settings initial_settings(const config::DaemonConfig& config, Persistence& persistence,
                                  std::vector<std::string>* warnings);

/// Reapplies a reloaded config (SIGHUP): its hard limits (the current limits narrowed where
/// they exceed them), its profiles, and its defaults for every tunable the API has not
/// overridden. Refused, changing nothing, when the engine refuses the resulting settings
/// (e.g. the frame no longer fits the new limits, or the model changes while scanning).
/// What needs a restart (engine setup, driver, api) is kept as it was and named in `notes`,
/// with every persisted value the new hard limits clamped.
Result<bool> reload(Context& ctx, config::DaemonConfig fresh,
                    std::vector<std::string>* notes = nullptr);

}  // namespace spmscan::api
