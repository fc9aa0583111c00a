// settings_json.hpp: engine::Settings sections ↔ the JSON objects of the config and the API.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "codec/model_json.hpp"  // the model profile (read_loop, read_profile, read_model)
#include "engine/settings.hpp"

namespace spmscan::api {

/// Bounds the codec itself owns (no lib make() checks these; the schemas document them). Lengths
/// and centres take kMaxNm (scan/window.hpp), the window's bounds WindowConfig's, the minor-loop
/// exponent HceOptions'.

/// |min_V|, |max_V|, |park_V| (V): no amplifier drives a piezo beyond this.
inline constexpr double kMaxVolts = 1e4;
inline constexpr double kMaxSlewV = 1e9;       ///< slew_V_per_s (V/s)
inline constexpr double kMaxSlewNm = 1e12;     ///< centre/size slew, tip speed (nm/s)
inline constexpr double kMaxSlewDeg = 1e6;     ///< rotation_slew_deg_s (°/s)
inline constexpr double kMaxAngleDeg = 360.0;  ///< |angle_deg|, |approach_deg| (°)

// Every read_* applies the members present in `j` to `out` (partial update: absent members keep
// their values) and throws config::FieldError naming the JSON path (`path` prefixes it), the
// value and the allowed range. Angles are degrees in JSON, radians inside.

/// The frame: centre_x_nm, centre_y_nm, size_x_nm, size_y_nm, angle_deg, pixels_per_line, lines,
/// line_rate_hz or tip_speed_nm_s, backward_speed_ratio, overscan. `sample_rate_hz` is the
/// engine's, for the raster's own timing check.
void read_frame(const nlohmann::json& j, const std::string& path, double sample_rate_hz,
                engine::Settings& out);
nlohmann::json frame_json(const engine::Settings& s);  ///< the frame object

/// The scan mode: mode and the TrajectoryConfig options of the modes.
void read_mode(const nlohmann::json& j, const std::string& path, TrajectoryConfig& out);
nlohmann::json mode_json(const TrajectoryConfig& t);  ///< the mode object

/// The window's calibration matrix, sample plane and the Z drive of the plane term.
void read_window(const nlohmann::json& j, const std::string& path, engine::Settings& out);
nlohmann::json window_json(const engine::Settings& s);  ///< the window object

/// The user drift: velocity_nm_s {x, y}, and offset_nm {x, y} (a one-knot table at t = 0) or
/// table [{t_s, x_nm, y_nm}, …].
/// With `sensor`, also "sensor": {enabled, max_step_nm, max_velocity_nm_s} (drift.sensor).
void read_drift(const nlohmann::json& j, const std::string& path, UserDriftConfig& out,
                SensorDriftConfig* sensor = nullptr);
nlohmann::json drift_json(const UserDriftConfig& d);  ///< {velocity_nm_s, table}
/// drift.sensor: {enabled, max_step_nm, max_velocity_nm_s}.
nlohmann::json sensor_drift_json(const SensorDriftConfig& c);
/// The sensor's estimate for status: {on, velocity_nm_s {x, y}, frames, rejected}.
nlohmann::json sensor_estimate_json(const SensorDriftReport& r);

/// Limits: x, y, z {min_V, max_V, slew_V_per_s, park_V}, centre_slew_nm_s, size_slew_nm_s,
/// rotation_slew_deg_s.
void read_limits(const nlohmann::json& j, const std::string& path, engine::Limits& out);
nlohmann::json limits_json(const engine::Limits& l);  ///< the limits object

/// Refuses (FieldError) limits wider than `hard` anywhere by the engine's one rule
/// (engine::check_limits), its field names mapped onto JSON pointers under `path`.
void check_within(const engine::Limits& l, const engine::Limits& hard, const std::string& path);
/// `l` narrowed to `hard` where it exceeds it; each change is described in `notes`.
engine::Limits clamp_to(engine::Limits l, const engine::Limits& hard,
                        std::vector<std::string>* notes);

/// correction.max_error_nm: the open minor loops' error estimate that starts a correction
/// between frames; 0 turns it off.
inline constexpr double kMaxCorrectionErrorNm = engine::kMaxCorrectionErrorNm;
/// The compulsory correction: slew_V_per_s, settle_s, error_per_open_span and max_error_nm
/// (Settings::correction_max_error_nm).
void read_correction(const nlohmann::json& j, const std::string& path, engine::Settings& out);
nlohmann::json correction_json(const engine::Settings& s);  ///< the correction object

}  // namespace spmscan::api
