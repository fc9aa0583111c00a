// model_profile.hpp: a named model (a loop per axis and its minor-loop law), shared by config and
// API.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "engine/settings.hpp"
#include "family/family.hpp"
#include "hce/axis.hpp"
#include "model/loop_params.hpp"

namespace spmscan::config {

/// A named model: the two axis loops, the HCE options and the creep laws of one scanner or
/// temperature.
/// Its one definition: docs/loop-schema.md "model profile", config/profile.schema.json.
struct ModelProfile {
  std::array<LoopParams, 2> loops{};                    ///< X, Y (a family's linear equivalent)
  std::array<std::optional<FamilySpec>, 2> families{};  ///< X, Y family loop, if any
  std::array<HceOptions, 2> hce{};                      ///< X, Y minor-loop law and exponent p
  std::array<std::optional<engine::CreepSettings>, 2> creep{};  ///< X, Y creep law (nullopt: off)
  std::string description;  ///< free text ("scanner S/N 1234 at 295 K")

  /// Puts the profile's model (loops, families, HCE options) into settings.
  void apply_to(engine::Settings& s) const {
    s.loops = loops;
    s.families = families;
    s.hce = hce;
    s.creep = creep;
  }
  /// The model of settings as a profile (no description).
  static ModelProfile of(const engine::Settings& s) {
    return {s.loops, s.families, s.hce, s.creep, {}};
  }

  friend bool operator==(const ModelProfile&, const ModelProfile&) = default;
};

}  // namespace spmscan::config
