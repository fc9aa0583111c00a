// calibrate_profile.hpp: a calibration's identification as a model profile and as status JSON.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "calib/calib_identify.hpp"
#include "codec/model_profile.hpp"
#include "model/result.hpp"

namespace spmscan::api {

/// The profile a calibration saves: `base` (the model in use) with, per identified axis
/// (ids[i] not null), the fitted limit cycle (a smooth loop), the minor-loop law the data chose
/// (HceOptions: law, p, table) and the creep law. The profile schema holds the logarithmic law
/// only, so when the data chose the bank of modes the log law's own fit stands in (the status
/// says both). Validated by the codec that reads profiles: its JSON (profile_json) is decoded by
/// read_profile and must give the same profile back; errors name the member ("/x/bx", …).
Result<config::ModelProfile> calib_profile(const config::ModelProfile& base,
                                           const std::array<const CalibIdentification*, 2>& ids,
                                           const std::string& description);

/// One axis's result in calibrate.status: mean_rel_percent (⟨δ⟩, 2020:90), the loop, the creep
/// law chosen and both fits' residuals, the creep law saved, the minor-loop law chosen (with
/// each law's RMS), predicted_residual_percent.
nlohmann::json calib_axis_json(const CalibIdentification& id);

}  // namespace spmscan::api
