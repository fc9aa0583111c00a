// model_profile.hpp: a named model (two axis loops and the HCE options), shared by config and API.
#pragma once

#include <array>
#include <string>

#include "hce/axis.hpp"
#include "model/loop_params.hpp"

namespace spmscan::config {

/// A named model: the two axis loops and the HCE options of one scanner or temperature.
struct ModelProfile {
  std::array<LoopParams, 2> loops{};  ///< X, Y
  HceOptions hce{};                   ///< minor-loop split exponent
  std::string description;            ///< free text ("scanner S/N 1234 at 295 K")

  friend bool operator==(const ModelProfile&, const ModelProfile&) = default;
};

}  // namespace spmscan::config
