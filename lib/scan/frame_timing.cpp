// frame_timing.cpp: validation of the shared frame settings and the sample-count helpers.
#include "scan/frame_timing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::num;
using check::within;

constexpr int kMaxCount = RasterConfig::kMaxCount;
constexpr double kMaxStretchSamples = 2147483647.0;

ParamError bad_count(const char* field, int v) {
  return {field, std::to_string(v), "an integer 1 … 65536", {}};
}

}  // namespace

ParamError frame_error(ParamError e) {
  e.field = "frame." + e.field;
  return e;
}

Result<FrameSpeed> check_frame_settings(const RasterConfig& c) {
  if (c.pixels_per_line < 1 || c.pixels_per_line > kMaxCount)
    return bad_count("pixels_per_line", c.pixels_per_line);
  if (c.lines < 1 || c.lines > kMaxCount) return bad_count("lines", c.lines);
  if (!within(c.sample_rate_hz, 1.0, 1e9))
    return bad("sample_rate_hz", c.sample_rate_hz, "1 … 1e9 Hz");
  if (!within(c.backward_speed_ratio, RasterConfig::kMinBackwardSpeedRatio,
              RasterConfig::kMaxBackwardSpeedRatio))
    return bad("backward_speed_ratio", c.backward_speed_ratio, "0.01 … 100");
  if (!within(c.overscan, 0.0, RasterConfig::kMaxOverscan))
    return bad("overscan", c.overscan, "0 … 1 (a fraction of the line length at each end)");
  FrameSpeed f;
  f.by_rate = c.line_rate_hz != 0.0;
  if (f.by_rate == (c.tip_speed_nm_s != 0.0)) {
    return bad("line_rate_hz", c.line_rate_hz,
               "exactly one of line_rate_hz and tip_speed_nm_s non-zero",
               "tip_speed_nm_s = " + num(c.tip_speed_nm_s));
  }
  if (f.by_rate) {
    if (!within(c.line_rate_hz, 1e-6, RasterConfig::kMaxLineRateHz))
      return bad("line_rate_hz", c.line_rate_hz, "1e-6 … 1e6 Hz");
    f.line_rate_hz = c.line_rate_hz;
    f.field = "line_rate_hz";
    f.value = c.line_rate_hz;
  } else {
    if (!within(c.tip_speed_nm_s, 1e-6, RasterConfig::kMaxTipSpeedNmS))
      return bad("tip_speed_nm_s", c.tip_speed_nm_s, "1e-6 … 1e12 nm/s");
    if (!within(c.line_length_nm, 1e-6, 1e12)) {
      return bad("line_length_nm", c.line_length_nm, "1e-6 … 1e12 nm (with tip_speed_nm_s)");
    }
    f.speed_per_s = 2.0 * c.tip_speed_nm_s / c.line_length_nm;  // the line spans 2 frame units
    f.field = "tip_speed_nm_s";
    f.value = c.tip_speed_nm_s;
  }
  return f;
}

Result<FrameSpeed> check_frame(const RasterConfig& c) {
  Result<FrameSpeed> f = check_frame_settings(c);
  if (!f) return frame_error(f.error());
  FrameSpeed out = f.value();
  out.field = out.by_rate ? "frame.line_rate_hz" : "frame.tip_speed_nm_s";
  return out;
}

Result<std::uint32_t> stretch_samples(double seconds, const RasterConfig& c, const FrameSpeed& f) {
  const double n = std::max(1.0, std::round(seconds * c.sample_rate_hz));
  if (!(n <= kMaxStretchSamples)) {
    return bad(f.field, f.value, "a value giving at most 2^31 − 1 samples per stretch",
               "a stretch of " + num(n) + " samples at sample_rate_hz = " + num(c.sample_rate_hz));
  }
  return static_cast<std::uint32_t>(n);
}

std::uint32_t first_sample_at_least(double ue, double step, std::uint32_t n, double target) {
  const double guess = std::ceil((target + ue) / step);
  auto k = static_cast<std::uint32_t>(std::clamp(guess, 0.0, static_cast<double>(n)));
  while (k > 0 && -ue + step * (k - 1) >= target)
    --k;
  while (k < n && -ue + step * k < target)
    ++k;
  return k;
}

std::uint32_t column_of(double u, int pixels_per_line) {
  const double p = std::max(0.0, (u + 1.0) * (0.5 * pixels_per_line));
  return std::min(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(pixels_per_line - 1));
}

double row_v(std::uint32_t row, int lines) {
  return (2.0 * row + 1.0) / lines - 1.0;
}

}  // namespace spmscan
