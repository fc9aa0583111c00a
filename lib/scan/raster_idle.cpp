// raster_idle.cpp: validation, timing and the closed-form generator of the idle-stroke raster.
#include "scan/raster_idle.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"
#include "scan/frame_timing.hpp"

namespace spmscan {

Result<RasterIdle> RasterIdle::make(const RasterConfig& c, double idle_speed_ratio) {
  const Result<FrameSpeed> fr = check_frame(c);
  if (!fr) return fr.error();
  const FrameSpeed& f = fr.value();
  if (!check::within(idle_speed_ratio, kMinIdleSpeedRatio, kMaxIdleSpeedRatio)) {
    return check::bad("idle_speed_ratio", idle_speed_ratio, "1 … 100",
                      "the retrace runs at least as fast as the forward line");
  }
  RasterIdle r;
  r.cfg_ = c;
  r.ue_ = 1.0 + 2.0 * c.overscan;
  const double t_fwd = f.by_rate ? idle_speed_ratio / ((1.0 + idle_speed_ratio) * c.line_rate_hz)
                                 : 2.0 * r.ue_ / f.speed_per_s;
  const double t_dur[2] = {t_fwd, t_fwd / idle_speed_ratio};
  for (int d = 0; d < 2; ++d) {
    const Result<std::uint32_t> n = stretch_samples(t_dur[d], c, f);
    if (!n) return n.error();
    r.n_[d] = n.value();
    r.step_[d] = 2.0 * r.ue_ / r.n_[d];
  }
  r.image_begin_ = first_sample_at_least(r.ue_, r.step_[0], r.n_[0], -1.0);
  r.image_end_ = first_sample_at_least(r.ue_, r.step_[0], r.n_[0], 1.0);
  if (r.image_end_ - r.image_begin_ < static_cast<std::uint32_t>(c.pixels_per_line)) {
    const double need = (c.pixels_per_line + 1.0) * r.ue_ / t_fwd;  // one sample per pixel
    return check::bad(
        "frame.sample_rate_hz", c.sample_rate_hz,
        "≥ " + check::num(std::ceil(need)) + " Hz at this timing",
        "a forward line has " + std::to_string(r.image_end_ - r.image_begin_) +
            " image samples for pixels_per_line = " + std::to_string(c.pixels_per_line));
  }
  r.frame_samples_ = (std::uint64_t{r.n_[0]} + r.n_[1]) * static_cast<std::uint64_t>(c.lines);
  const double pitch = 2.0 / c.lines;
  r.max_step_ = std::max({r.step_[0], r.step_[1], (2.0 - pitch) / r.n_[1]});
  return r;
}

std::uint64_t RasterIdle::frame_offset(const RasterState& s) const {
  if (s.stroke >= 2u * static_cast<std::uint32_t>(cfg_.lines) || s.sample >= n_[s.stroke & 1u])
    return 0;
  return (std::uint64_t{n_[0]} + n_[1]) * (s.stroke / 2) + ((s.stroke & 1u) != 0 ? n_[0] : 0) +
         s.sample;
}

std::size_t RasterIdle::fill(RasterState& s, std::span<double> u, std::span<double> v,
                             std::span<RasterTag> tag) const {
  const std::size_t n = std::min({u.size(), v.size(), tag.size()});
  const auto lines = static_cast<std::uint32_t>(cfg_.lines);
  const std::uint32_t strokes = 2 * lines;
  if (n > 0 && (s.stroke >= strokes || s.sample >= n_[s.stroke & 1u]))
    s = {s.frame + 1, 0, 0};  // a state of another generator: restart at the next frame
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t line = s.stroke / 2, k = s.sample;
    const bool forward = (s.stroke & 1u) == 0;
    RasterTag g;
    g.line = line;
    g.pixel = kNoPixel;
    g.flags = k == 0 ? RasterFlag::kLineStart : 0;
    if (forward) {
      u[i] = -ue_ + step_[0] * k;
      v[i] = row_v(line, cfg_.lines);
      g.flags |= RasterFlag::kForward;
      if (s.stroke == 0 && k == 0) g.flags |= RasterFlag::kFrameStart;
      if (k >= image_begin_ && k < image_end_) {
        g.flags |= RasterFlag::kImage;
        g.pixel = column_of(u[i], cfg_.pixels_per_line);
        if (line + 1 == lines && k + 1 == image_end_) g.flags |= RasterFlag::kFrameEnd;
      }
    } else {
      const bool last = line + 1 == lines;  // the last retrace returns to the first row
      const double v0 = row_v(line, cfg_.lines);
      const double v1 = row_v(last ? 0 : line + 1, cfg_.lines);
      u[i] = ue_ - step_[1] * k;
      v[i] = v0 + (v1 - v0) * (static_cast<double>(k) / n_[1]);
      if (last) g.flags |= RasterFlag::kReturn;
    }
    tag[i] = g;
    if (++s.sample == n_[forward ? 0 : 1]) {
      s.sample = 0;
      if (++s.stroke == strokes) {
        s.stroke = 0;
        ++s.frame;
      }
    }
  }
  return n;
}

}  // namespace spmscan
