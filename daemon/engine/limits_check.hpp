// limits_check.hpp: the one rule for output limits — coherent, and never wider than the hard ones.
#pragma once

#include <string>

#include "engine/settings.hpp"
#include "model/result.hpp"

namespace spmscan::engine {

/// Checks one channel against its hard counterpart: min_V and max_V inside the hard range,
/// max_V > min_V, 0 < slew_V_per_s ≤ the hard slew, park_V inside [min_V, max_V]. The error
/// names the field as `at` + ".min_V", ".max_V", ".slew_V_per_s" or ".park_V".
Result<bool> check_channel_limits(const ChannelLimits& c, const ChannelLimits& hard,
                                  const std::string& at);

/// Checks `limits` against the hard ones (the API may only narrow them); the error names the
/// field as "limits.x.max_V", "limits.centre_slew_nm_s", "limits.rotation_slew_deg_s" (in °/s,
/// the unit of the config and the API).
Result<bool> check_limits(const Limits& limits, const Limits& hard);

}  // namespace spmscan::engine
