// frame_geometry.hpp: where a recorded frame should have been (lib/scan), and where it truly went.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "record_log.hpp"
#include "scan/raster.hpp"
#include "scan/window.hpp"

namespace spmscan::e2e {

/// The frame of scan.frame.get as the raster and window of lib/scan, at the engine's rate.
struct FrameModel {
  RasterConfig raster{};
  WindowConfig window{};
};

/// Builds the FrameModel of a frame object (docs/api.md: centre, size, angle_deg, pixels, lines,
/// line_rate_hz or tip_speed_nm_s, backward_speed_ratio, overscan).
inline FrameModel frame_model(const nlohmann::json& frame, double sample_rate_hz) {
  FrameModel m;
  m.raster.pixels_per_line = frame.at("pixels_per_line").get<int>();
  m.raster.lines = frame.at("lines").get<int>();
  m.raster.line_rate_hz = frame.value("line_rate_hz", 0.0);
  m.raster.tip_speed_nm_s = frame.value("tip_speed_nm_s", 0.0);
  m.window.size_x_nm = frame.at("size_x_nm").get<double>();
  m.window.size_y_nm = frame.at("size_y_nm").get<double>();
  if (m.raster.tip_speed_nm_s != 0.0) m.raster.line_length_nm = m.window.size_x_nm;
  m.raster.backward_speed_ratio = frame.value("backward_speed_ratio", 1.0);
  m.raster.overscan = frame.value("overscan", 0.0);
  m.raster.sample_rate_hz = sample_rate_hz;
  m.window.centre_x_nm = frame.value("centre_x_nm", 0.0);
  m.window.centre_y_nm = frame.value("centre_y_nm", 0.0);
  m.window.rotation_rad = frame.value("angle_deg", 0.0) * std::numbers::pi / 180.0;
  return m;
}

/// One frame judged against its intent: the nominal target of every recorded sample, computed
/// here from the frame parameters, and how many recorded tags disagree with the raster's.
struct Intended {
  std::vector<AxisNm> target;      ///< per record of the span, drift offset not included
  std::size_t tag_mismatches = 0;  ///< records whose line/pixel/flags differ from the raster's
};

/// Regenerates the raster from its first sample over `span` and maps it through the window.
inline Intended intended(const FrameModel& m, const std::vector<Record>& r, FrameSpan span) {
  Intended out;
  const auto raster = Raster::make(m.raster);
  const auto window = Window::make(m.window);
  if (!raster || !window) {
    out.tag_mismatches = span.end - span.begin;
    return out;
  }
  const std::size_t n = span.end - span.begin;
  std::vector<double> u(n), v(n);
  std::vector<RasterTag> tag(n);
  RasterState state{};
  raster->fill(state, u, v, tag);
  out.target.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.target[i] = window->at(u[i], v[i]);
    const Record& rec = r[span.begin + i];
    if (rec.line != tag[i].line || rec.pixel != tag[i].pixel || rec.flags != tag[i].flags)
      ++out.tag_mismatches;
  }
  return out;
}

/// RMS distance between true and intended position over the image samples of a span, nm;
/// `offset` (a drift offset, axis nm) is added to the intent.
inline double rms_image_error(const std::vector<Record>& r, FrameSpan span, const Intended& in,
                              AxisNm offset = {}) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = span.begin; i < span.end; ++i) {
    if (!(r[i].flags & RasterFlag::kImage)) continue;
    const AxisNm t = in.target[i - span.begin];
    const double dx = r[i].true_x_nm - (t.x + offset.x), dy = r[i].true_y_nm - (t.y + offset.y);
    sum += dx * dx + dy * dy;
    ++count;
  }
  return count ? std::sqrt(sum / static_cast<double>(count)) : NAN;
}

/// Centre and principal direction of a cloud of true image-sample positions.
struct Cloud {
  double centre_x = 0.0, centre_y = 0.0;  ///< mean position, nm
  double major_rad = 0.0;                 ///< direction of the largest spread, in (−π/2, π/2]
  double sd_major = 0.0, sd_minor = 0.0;  ///< standard deviations along and across it, nm
  double mean_t_s = 0.0;                  ///< mean time of the samples (sample index / rate)
  std::size_t samples = 0;
};

/// The cloud of the true positions of the image samples in `span`.
inline Cloud image_cloud(const std::vector<Record>& r, FrameSpan span, double sample_rate_hz) {
  Cloud c;
  double sx = 0, sy = 0, st = 0;
  for (std::size_t i = span.begin; i < span.end; ++i) {
    if (!(r[i].flags & RasterFlag::kImage)) continue;
    sx += r[i].true_x_nm;
    sy += r[i].true_y_nm;
    st += static_cast<double>(r[i].sample) / sample_rate_hz;
    ++c.samples;
  }
  if (c.samples == 0) return c;
  const double n = static_cast<double>(c.samples);
  c.centre_x = sx / n;
  c.centre_y = sy / n;
  c.mean_t_s = st / n;
  double cxx = 0, cyy = 0, cxy = 0;
  for (std::size_t i = span.begin; i < span.end; ++i) {
    if (!(r[i].flags & RasterFlag::kImage)) continue;
    const double dx = r[i].true_x_nm - c.centre_x, dy = r[i].true_y_nm - c.centre_y;
    cxx += dx * dx;
    cyy += dy * dy;
    cxy += dx * dy;
  }
  cxx /= n;
  cyy /= n;
  cxy /= n;
  // Eigen-decomposition of the 2×2 covariance.
  c.major_rad = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  const double mid = 0.5 * (cxx + cyy), half = std::hypot(0.5 * (cxx - cyy), cxy);
  c.sd_major = std::sqrt(mid + half);
  c.sd_minor = std::sqrt(std::max(0.0, mid - half));
  return c;
}

/// Angle difference a − b folded into (−π/2, π/2] (a principal direction has no sign).
inline double axis_angle_diff(double a, double b) {
  double d = std::remainder(a - b, std::numbers::pi);
  return d;
}

}  // namespace spmscan::e2e
