// model_json.hpp: the model profile as JSON — a loop per axis (any the HCE inverts), its law.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "codec/model_profile.hpp"
#include "engine/settings.hpp"
#include "hce/creep.hpp"

namespace spmscan::api {

// The one definition of the model profile (docs/loop-schema.md "The model profile",
// config/profile.schema.json). Every read_* applies the members present (partial update) and
// throws config::FieldError naming the JSON path under `path`, the value and the allowed range.

/// Minor-loop split exponent p: HceOptions' own bounds (the one home), under the codec's names.
inline constexpr double kMinSplitExponent = HceOptions::kMinSplitExponent;
inline constexpr double kMaxSplitExponent = HceOptions::kMaxSplitExponent;

/// Creep law bounds: CreepModel::make's (lib/hce/creep.cpp), which the reader also calls, so
/// that its cross-field rule horizon_s ≥ 10·t0_s is refused at the member's path too.
inline constexpr double kMinCreepGamma = 0.0, kMaxCreepGamma = kCreepGammaMax;   ///< per decade
inline constexpr double kMinCreepT0 = kCreepT0MinS, kMaxCreepT0 = kCreepT0MaxS;  ///< s
/// horizon_s, s (≥ 10·t0_s, so at least ten times the shortest t0).
inline constexpr double kMinCreepHorizon = 10 * kCreepT0MinS, kMaxCreepHorizon = kCreepHorizonMaxS;

/// One axis's loop as the daemon holds it: a smooth loop, or a family loop plus its linear
/// equivalent (x0, y0 ± bx, by spanning the branch table's compensable range).
struct AxisLoop {
  LoopParams loop{};
  std::optional<FamilySpec> family;
};

/// A loop object of docs/loop-schema.md that the HCE can invert: a plain smooth loop (harmonic
/// y, odd n) or {"family": …} of any family HceAxis::make(FamilyCurve) inverts. Refused, with
/// the HCE's reason and the path: composites ("terms"), double and triple loops, loops whose
/// branches are not one-to-one (relays, vertical sides).
AxisLoop read_loop(const nlohmann::json& j, const std::string& path);
/// The loop object: the family form when `family` is set, else the plain one.
nlohmann::json loop_json(const LoopParams& loop, const std::optional<FamilySpec>& family);

/// A minor-loop law {"law": "scaled" | "congruent" | "table", "p": 0.5 … 4, "table": {amplitude,
/// ratio}} (p: the scaled law's exponent, kept but unused by the congruent law; table: the table
/// law's, required by it, written only when set).
void read_minor_loop(const nlohmann::json& j, const std::string& path, HceOptions& out);
nlohmann::json minor_loop_json(const HceOptions& o);  ///< {"law", "p"[, "table"]}

/// One axis's creep law: null (off) or {"law": "log", "gamma_per_decade", "t0_s", "horizon_s"}
/// (absent members keep the axis's present values, or the defaults when it was off). The law
/// names the other members, so that a bank of modes ("law": "modes", "tau_s", "weight") can be
/// added beside it.
void read_creep_axis(const nlohmann::json& j, const std::string& path,
                     std::optional<engine::CreepSettings>& out);
nlohmann::json creep_axis_json(
    const std::optional<engine::CreepSettings>& c);  ///< null or {law, …}

/// A model profile: x, y (loop objects), minor_loops {x, y}, minor_split_exponent (p of both
/// axes; reads back as X's), creep {x, y} (null: both off), description.
void read_profile(const nlohmann::json& j, const std::string& path, config::ModelProfile& out);
nlohmann::json profile_json(const config::ModelProfile& p);  ///< the profile object

/// The model in use: the profile's members (no description) and hce_enabled.
void read_model(const nlohmann::json& j, const std::string& path, engine::Settings& out);
/// The model object: x, y, minor_loops, minor_split_exponent, creep, hce_enabled, profile.
nlohmann::json model_json(const engine::Settings& s);
/// What tunables.json's "model" holds after a model change: x, y, minor_loops,
/// minor_split_exponent, creep (read back by read_model).
nlohmann::json model_patch(const engine::Settings& s);

}  // namespace spmscan::api
