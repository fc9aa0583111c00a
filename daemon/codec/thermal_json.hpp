// thermal_json.hpp: the self-heating constants (lib/scan/thermal.hpp ThermalConfig) as JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "scan/thermal.hpp"

namespace spmscan::api {

/// {"ambient_k", "x": {joule_per_v_nm, resistance_k_per_w, time_constant_s, beta_per_k,
/// length_m, direction}, "y": {…}}, partial (absent members unchanged). Validated by
/// ThermalModel::make (its ranges, the one home), refused with config::FieldError naming the
/// JSON path under `path` ("/thermal/x/beta_per_k").
void read_thermal(const nlohmann::json& j, const std::string& path, ThermalConfig& out);
nlohmann::json thermal_json(const ThermalConfig& c);  ///< the thermal object

}  // namespace spmscan::api
