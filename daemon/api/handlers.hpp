// handlers.hpp: what the method modules share — registration with error mapping, and commit.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/methods.hpp"
#include "codec/fields.hpp"

namespace spmscan::api {

/// A method body: params → result; throws config::FieldError (→ kInvalidParams) or RpcError.
using Method = std::function<nlohmann::json(const nlohmann::json& params, Context& ctx)>;

/// Registers `name` on the server with the FieldError → RpcError mapping (rpc::to_rpc_error:
/// the code follows the error's kind). Methods are work
/// (run on the request worker, one at a time) unless registered as rpc::MethodClass::kControl:
/// those run at once on the API thread and may touch only the engine's control calls
/// (emergency_stop, scan_stop, fault_reset, status) — never settings(), the config or files.
void add(rpc::Server& server, Context& ctx, const std::string& name, Method m,
         rpc::MethodClass c = rpc::MethodClass::kWork);

/// Applies `next` to the engine (which makes the range check; nothing changes when it
/// refuses), then merges `patch` into the persisted tunables. Returns {"settings_version": v},
/// plus "save_error" when the change is in force but could not be saved.
nlohmann::json commit(Context& ctx, const engine::Settings& next, const nlohmann::json& patch);

/// Puts a failed save into the reply's "save_error" and warns through ctx.warn (the log).
void report_save_error(Context& ctx, nlohmann::json& reply, const ParamError& e);

/// The model profile `name`: a configured one, else one saved through the API (nullopt when
/// neither exists or the saved one is no longer valid).
std::optional<config::ModelProfile> find_profile(const config::DaemonConfig& config,
                                                 const Persistence& persistence,
                                                 const std::string& name);

/// The longest profile name.
inline constexpr std::size_t kMaxProfileNameLength = 64;
/// The required member `key` as a profile name: 1 … 64 of [A-Za-z0-9_.-], so that names are
/// safe in files and messages (model.profiles, calibrate.run).
std::string read_profile_name(config::Fields& f, const std::string& key = "name");

/// Refuses any params but an object or null/absent (the methods take named params only).
config::Fields params_of(const nlohmann::json& params);

/// Registration of each module's methods.
void register_info(rpc::Server& server, Context& ctx);       ///< server.info, status.get
void register_scan(rpc::Server& server, Context& ctx);       ///< scan.*, move.to
void register_model(rpc::Server& server, Context& ctx);      ///< model.* but model.fit*
void register_fit(rpc::Server& server, Context& ctx);        ///< model.fit, model.fit.cancel
void register_state(rpc::Server& server, Context& ctx);      ///< drift.*, limits.*, state, faults
void register_calibrate(rpc::Server& server, Context& ctx);  ///< calibrate.run, status, cancel

}  // namespace spmscan::api
