// frame_timing.hpp: the frame settings every scan mode shares — validation and sample counts.
#pragma once

#include <cstdint>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// How the frame's timing was requested: by a rate (line_rate_hz) or by a tip speed.
struct FrameSpeed {
  bool by_rate = true;       ///< line_rate_hz sets the timing (else tip_speed_nm_s does)
  double line_rate_hz = 0;   ///< the requested rate (by_rate only)
  double speed_per_s = 0.0;  ///< tip speed in frame units per second, 2·tip/line_length (else 0)
  const char* field = "";    ///< "frame.line_rate_hz" or "frame.tip_speed_nm_s"
  double value = 0.0;        ///< the value of that field
};

/// Marks `e` as a field of TrajectoryConfig::frame ("lines" → "frame.lines").
ParamError frame_error(ParamError e);

/// Validates the settings of RasterConfig that every mode uses — pixels_per_line, lines,
/// sample_rate_hz, backward_speed_ratio, overscan and exactly one of line_rate_hz and
/// tip_speed_nm_s (with line_length_nm) — naming fields as RasterConfig's members ("lines").
Result<FrameSpeed> check_frame_settings(const RasterConfig& c);

/// check_frame_settings with the fields named as in TrajectoryConfig, "frame.…".
Result<FrameSpeed> check_frame(const RasterConfig& c);

/// The sample count of a stretch lasting `seconds`, round(seconds·sample_rate_hz) and at least
/// 1; an error on the timing field when it exceeds 2^31 − 1 (a units error: the counters of
/// RasterState are 32-bit).
Result<std::uint32_t> stretch_samples(double seconds, const RasterConfig& c, const FrameSpeed& f);

/// The first k ∈ [0, n] with −ue + step·k ≥ target (n if none), by the arithmetic the
/// generators use for a stroke of the fast axis.
std::uint32_t first_sample_at_least(double ue, double step, std::uint32_t n, double target);

/// Image column of fast-axis coordinate u ∈ [−1, 1): floor((u + 1)·N/2), clamped to N − 1.
std::uint32_t column_of(double u, int pixels_per_line);

/// Row j's slow-axis coordinate, v = −1 + (2j + 1)/lines, as the raster's rows.
double row_v(std::uint32_t row, int lines);

}  // namespace spmscan
