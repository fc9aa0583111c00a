// raster.cpp: validation, timing and the closed-form sample generator of the triangle raster.
#include "scan/raster.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"
#include "scan/frame_timing.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::num;

constexpr int kMaxCount = RasterConfig::kMaxCount;
// Strokes longer than this many samples are a units error (and overflow the 32-bit counters).
constexpr double kMaxStrokeSamples = 2147483647.0;

// The recorded-direction coordinate of sample k: w runs from −u_e up towards u_e in every
// stroke; a forward line has u = w, a backward one u = −w.
double stroke_w(double ue, double step, std::uint32_t k) {
  return -ue + step * k;
}

}  // namespace

Result<Raster> Raster::make(const RasterConfig& c) {
  const Result<FrameSpeed> speed = check_frame_settings(c);
  if (!speed) return speed.error();
  if (c.return_lines < 1 || c.return_lines > kMaxCount) {
    return ParamError{"return_lines", std::to_string(c.return_lines), "an integer 1 … 65536",
                      "the slow axis needs at least one stroke to return across the frame"};
  }
  if ((c.lines + c.return_lines) % 2 != 0) {
    return ParamError{
        "return_lines", std::to_string(c.return_lines),
        "a count that makes lines + return_lines even (lines = " + std::to_string(c.lines) + ")",
        "every frame begins with a forward line where the last one ended"};
  }

  const double ue = 1.0 + 2.0 * c.overscan;
  const double r = c.backward_speed_ratio;
  const bool by_rate = speed->by_rate;
  double t_fwd = 0.0, t_bwd = 0.0;  // stroke durations (s)
  if (by_rate) {
    const double period = 1.0 / c.line_rate_hz;
    t_fwd = period * r / (1.0 + r);
    t_bwd = period / (1.0 + r);
  } else {
    t_fwd = ue * c.line_length_nm / c.tip_speed_nm_s;
    t_bwd = t_fwd / r;
  }
  const char* timing_field = by_rate ? "line_rate_hz" : "tip_speed_nm_s";
  const double timing_value = by_rate ? c.line_rate_hz : c.tip_speed_nm_s;
  const double n_fwd = std::round(t_fwd * c.sample_rate_hz);
  const double n_bwd = std::round(t_bwd * c.sample_rate_hz);
  if (std::max(n_fwd, n_bwd) > kMaxStrokeSamples) {
    return bad(timing_field, timing_value, "a value giving at most 2^31 − 1 samples per line",
               "a line of " + num(std::max(n_fwd, n_bwd)) +
                   " samples at sample_rate_hz = " + num(c.sample_rate_hz));
  }

  Raster ra;
  ra.cfg_ = c;
  ra.ue_ = ue;
  ra.turn_ = 2.0 * (ue - 1.0);
  ra.return_path_ = ra.turn_ + 2.0 * ue * c.return_lines;
  ra.half_pixels_ = 0.5 * c.pixels_per_line;
  const double n_dir[2] = {n_fwd, n_bwd};
  for (int d = 0; d < 2; ++d) {
    Stroke& st = ra.stroke_[d];
    st.samples = static_cast<std::uint32_t>(n_dir[d]);
    if (st.samples > 0) {
      st.step = 2.0 * ue / st.samples;
      st.image_begin = first_sample_at_least(ue, st.step, st.samples, -1.0);
      st.image_end = first_sample_at_least(ue, st.step, st.samples, 1.0);
    }
    if (st.samples == 0 ||
        st.image_end - st.image_begin < static_cast<std::uint32_t>(c.pixels_per_line)) {
      // One sample per pixel in the faster direction, with one to spare for the rounding.
      const double need = (c.pixels_per_line + 1.0) * ue / std::min(t_fwd, t_bwd);
      return bad("sample_rate_hz", c.sample_rate_hz,
                 "≥ " + num(std::ceil(need)) + " Hz at this timing",
                 "a " + std::string(d == 0 ? "forward" : "backward") + " line has " +
                     std::to_string(st.image_end - st.image_begin) +
                     " image samples for pixels_per_line = " + std::to_string(c.pixels_per_line));
    }
  }
  RasterTiming& t = ra.timing_;
  t.forward_samples = ra.stroke_[0].samples;
  t.backward_samples = ra.stroke_[1].samples;
  t.forward_image_samples = ra.stroke_[0].image_end - ra.stroke_[0].image_begin;
  t.backward_image_samples = ra.stroke_[1].image_end - ra.stroke_[1].image_begin;
  t.strokes_per_frame = static_cast<std::uint32_t>(c.lines + c.return_lines);
  const std::uint64_t cycle = std::uint64_t{t.forward_samples} + t.backward_samples;
  t.frame_samples = cycle * (t.strokes_per_frame / 2);
  t.stroke_extent = ue;
  t.line_rate_hz = c.sample_rate_hz / static_cast<double>(cycle);
  t.frame_rate_hz = c.sample_rate_hz / static_cast<double>(t.frame_samples);
  return ra;
}

double Raster::row_v(std::uint32_t row) const {
  return (2.0 * row + 1.0) / cfg_.lines - 1.0;
}

std::size_t Raster::fill(RasterState& s, std::span<double> u, std::span<double> v,
                         std::span<RasterTag> tag) const {
  const std::size_t n = std::min({u.size(), v.size(), tag.size()});
  const auto lines = static_cast<std::uint32_t>(cfg_.lines);
  const double row_dv = 2.0 / cfg_.lines;   // v between neighbouring rows
  const double ret_v0 = row_v(lines - 1);   // the return starts at the last row…
  const double ret_dv = row_v(0) - ret_v0;  // …and ends at the first
  const double half_turn = 0.5 * turn_;
  if (n > 0 &&
      (s.stroke >= timing_.strokes_per_frame || s.sample >= stroke_[s.stroke & 1u].samples)) {
    s = {s.frame + 1, 0, 0};  // a state of another raster: restart at the next frame
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool fwd = (s.stroke & 1u) == 0;
    const Stroke& st = stroke_[fwd ? 0 : 1];
    const std::uint32_t k = s.sample;
    const double w = stroke_w(ue_, st.step, k);
    RasterTag g;
    g.line = s.stroke;
    g.pixel = kNoPixel;
    g.flags = fwd ? RasterFlag::kForward : 0;
    if (k == 0) {
      g.flags |= RasterFlag::kLineStart;
      if (s.stroke == 0) g.flags |= RasterFlag::kFrameStart;
    }
    double vv;
    if (s.stroke >= lines) {  // the return: path since the last image line's image end
      const double path = half_turn + 2.0 * ue_ * (s.stroke - lines) + (w + ue_);
      g.flags |= RasterFlag::kReturn;
      vv = ret_v0 + ret_dv * (path / return_path_);
    } else if (k < st.image_begin) {  // the turn in: path since the previous image end
      const double path = half_turn + (w + ue_);
      if (s.stroke == 0) {
        vv = ret_v0 + ret_dv * ((path + 2.0 * ue_ * cfg_.return_lines) / return_path_);
      } else {
        vv = row_v(s.stroke - 1) + row_dv * (path / turn_);
      }
    } else if (k < st.image_end) {  // the image: a staircase row
      vv = row_v(s.stroke);
      g.flags |= RasterFlag::kImage;
      auto p = static_cast<std::uint32_t>((w + 1.0) * half_pixels_);
      p = std::min(p, static_cast<std::uint32_t>(cfg_.pixels_per_line - 1));
      g.pixel = fwd ? p : static_cast<std::uint32_t>(cfg_.pixels_per_line - 1) - p;
      if (s.stroke == lines - 1 && k + 1 == st.image_end) g.flags |= RasterFlag::kFrameEnd;
    } else {  // the turn out: path since this line's image end
      const double path = w - 1.0;
      if (s.stroke == lines - 1) {
        vv = ret_v0 + ret_dv * (path / return_path_);
      } else {
        vv = row_v(s.stroke) + row_dv * (path / turn_);
      }
    }
    u[i] = fwd ? w : -w;
    v[i] = vv;
    tag[i] = g;
    if (++s.sample == st.samples) {
      s.sample = 0;
      if (++s.stroke == timing_.strokes_per_frame) {
        s.stroke = 0;
        ++s.frame;
      }
    }
  }
  return n;
}

}  // namespace spmscan
