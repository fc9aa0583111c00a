// config.hpp: spmscand's configuration file — parsed, validated with JSON paths, embedded default.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/settings.hpp"
#include "model/result.hpp"
#include "rpc/server.hpp"

namespace spmscan::config {

/// A named model: the two axis loops and the HCE options of one scanner or temperature.
/// Its one definition: docs/loop-schema.md "model profile", config/profile.schema.json.
struct ModelProfile {
  std::array<LoopParams, 2> loops{};                    ///< X, Y (a family's linear equivalent)
  std::array<std::optional<FamilySpec>, 2> families{};  ///< X, Y family loop, if any
  std::array<HceOptions, 2> hce{};                      ///< X, Y minor-loop law and exponent p
  std::string description;                              ///< free text ("scanner S/N 1234 at 295 K")

  /// Puts the profile's model (loops, families, HCE options) into settings.
  void apply_to(engine::Settings& s) const {
    s.loops = loops;
    s.families = families;
    s.hce = hce;
  }
  /// The model of settings as a profile (no description).
  static ModelProfile of(const engine::Settings& s) { return {s.loops, s.families, s.hce, {}}; }
};

/// The whole configuration after validation.
struct DaemonConfig {
  engine::EngineSetup setup{};   ///< RT thread: rates, priority, memory lock
  engine::Settings defaults{};   ///< tunables at start (before the persisted ones)
  engine::Limits hard_limits{};  ///< limits the API may narrow but never widen
  std::string driver = "sim";    ///< registry name of the DAC driver
  nlohmann::json driver_options = nlohmann::json::object();  ///< the driver's own options
  std::string voltage_reference =
      "amplifier_output";                        ///< what the volts are: amplifier input or output
  std::map<std::string, ModelProfile> profiles;  ///< named models; "default" always exists
  rpc::ServerConfig api{};                       ///< socket paths, caps
  std::string state_dir;                         ///< where tunables persist (resolved)
  std::string data_dir;      ///< the only place client-named files live (default <state_dir>/data)
  std::string run_as_user;   ///< drop to this user once real time is acquired; empty: stay
  std::string run_as_group;  ///< with run_as_user: this group instead of the user's own
  std::string log_level = "info";  ///< spdlog level name
  std::string source;              ///< the file read, or "(embedded default)"
};

/// The embedded default configuration (runs the sim driver), as JSON text.
const char* embedded_default();

/// Parses and validates a configuration; an empty path takes the embedded default. The socket
/// path defaults to $RUNTIME_DIRECTORY/spmscand.sock, else /run/spmscand/spmscand.sock, and the
/// state directory to $STATE_DIRECTORY, else /var/lib/spmscand, and the data directory to
/// <state_dir>/data. A TCP token file is read here (see rpc/auth.hpp). The error names the field by
/// its JSON path ("/engine/sample_rate_hz = 5e6 is invalid: allowed 1000 … 200000").
Result<DaemonConfig> load(const std::string& path);

/// Parses a configuration from JSON text (load() without the file); `source` names it.
Result<DaemonConfig> parse(const std::string& text, const std::string& source);

}  // namespace spmscan::config
