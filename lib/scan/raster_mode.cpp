// raster_mode.cpp: the raster's step bound and frame bookkeeping for Trajectory.
#include "scan/raster_mode.hpp"

#include <algorithm>

#include "scan/frame_timing.hpp"

namespace spmscan {

RasterMode::RasterMode(const Raster& r) : raster_(r) {
  const RasterTiming& t = r.timing();
  const RasterConfig& c = r.config();
  const double ue = t.stroke_extent;
  const double step = 2.0 * ue / std::min(t.forward_samples, t.backward_samples);
  // v moves linearly in the fast axis' path: a row pitch over a turn, the frame back over the
  // return; a turn shorter than a step moves v by all of its distance at once.
  const double turn = 2.0 * (ue - 1.0);
  const double return_path = turn + 2.0 * ue * c.return_lines;
  const double pitch = 2.0 / c.lines;
  double turn_dv = 0.0;  // one row: v never leaves it
  if (c.lines > 1) turn_dv = turn > 0.0 ? pitch * std::min(1.0, step / turn) : pitch;
  const double return_dv = (2.0 - pitch) * std::min(1.0, step / return_path);
  max_step_ = std::max({step, turn_dv, return_dv});
}

Result<RasterMode> RasterMode::make(const RasterConfig& c) {
  Result<Raster> r = Raster::make(c);
  if (!r) return frame_error(r.error());
  return RasterMode(r.value());
}

bool RasterMode::reachable(const RasterState& s) const {
  return s.stroke < raster_.timing().strokes_per_frame && s.sample < stroke_samples(s.stroke);
}

std::uint64_t RasterMode::frame_offset(const RasterState& s) const {
  if (!reachable(s)) return 0;
  const RasterTiming& t = raster_.timing();
  const std::uint64_t cycle = std::uint64_t{t.forward_samples} + t.backward_samples;
  return cycle * (s.stroke / 2) + ((s.stroke & 1u) != 0 ? t.forward_samples : 0) + s.sample;
}

std::uint32_t RasterMode::stroke_samples(std::uint32_t stroke) const {
  const RasterTiming& t = raster_.timing();
  return (stroke & 1u) == 0 ? t.forward_samples : t.backward_samples;
}

}  // namespace spmscan
