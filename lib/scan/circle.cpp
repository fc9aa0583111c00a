// circle.cpp: validation, timing and the closed-form generator of the circular scan.
#include "scan/circle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/param_check.hpp"
#include "scan/frame_timing.hpp"

namespace spmscan {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint32_t kMinTurnSamples = 16;  // a coarser polygon is no circle
constexpr double kStepTurns = 0.25;            // a ramp between circles lasts a quarter turn

double radius(std::uint32_t circle, int lines) {
  return static_cast<double>(static_cast<std::uint32_t>(lines) - circle) / lines;
}

// The smooth ramp from r0 to r1 at fraction x ∈ [0, 1) of its length.
double ramp(double r0, double r1, double x) {
  return r0 + (r1 - r0) * (0.5 * (1.0 - std::cos(std::numbers::pi * x)));
}

}  // namespace

Result<Circle> Circle::make(const RasterConfig& c) {
  const Result<FrameSpeed> fr = check_frame(c);
  if (!fr) return fr.error();
  const FrameSpeed& f = fr.value();
  const double period = f.by_rate ? 1.0 / c.line_rate_hz : kTwoPi / f.speed_per_s;
  const Result<std::uint32_t> n = stretch_samples(period, c, f);
  if (!n) return n.error();
  Circle ci;
  ci.cfg_ = c;
  ci.turn_ = n.value();
  const std::uint32_t need =
      std::max(static_cast<std::uint32_t>(c.pixels_per_line), kMinTurnSamples);
  if (ci.turn_ < need) {
    return check::bad("frame.sample_rate_hz", c.sample_rate_hz,
                      "≥ " + check::num(std::ceil(need / period)) + " Hz at this timing",
                      "a turn has " + std::to_string(ci.turn_) + " samples, at least " +
                          std::to_string(need) + " needed (pixels_per_line, and 16)");
  }
  const auto lines = static_cast<std::uint64_t>(c.lines);
  if (lines > 1) {
    ci.step_ =
        std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(ci.turn_ * kStepTurns)));
    const std::uint64_t ramps = (lines - 1) * ci.step_ % ci.turn_;
    ci.return_ = ci.turn_ + static_cast<std::uint32_t>((ci.turn_ - ramps) % ci.turn_);
  }
  ci.strokes_ = lines > 1 ? static_cast<std::uint32_t>(2 * lines) : 1;
  ci.frame_samples_ = lines * ci.turn_ + (lines - 1) * ci.step_ + ci.return_;
  // u = r·cos θ moves by at most r·Δθ + |Δr| a sample; the cosine ramp's steepest step is
  // π/2 times its mean.
  const double pitch = 1.0 / c.lines;
  double dr = 0.0;
  if (lines > 1) {
    dr = std::max(pitch / ci.step_, (1.0 - pitch) / ci.return_) * (0.5 * std::numbers::pi);
  }
  ci.max_step_ = kTwoPi / ci.turn_ + dr;
  return ci;
}

std::uint32_t Circle::stroke_samples(std::uint32_t stroke) const {
  if ((stroke & 1u) == 0) return turn_;
  return stroke + 1 == strokes_ ? return_ : step_;
}

std::uint64_t Circle::frame_offset(const RasterState& s) const {
  if (s.stroke >= strokes_ || s.sample >= stroke_samples(s.stroke)) return 0;
  return (std::uint64_t{turn_} + step_) * (s.stroke / 2) + ((s.stroke & 1u) != 0 ? turn_ : 0) +
         s.sample;
}

std::size_t Circle::fill(RasterState& s, std::span<double> u, std::span<double> v,
                         std::span<RasterTag> tag) const {
  const std::size_t n = std::min({u.size(), v.size(), tag.size()});
  const auto lines = static_cast<std::uint32_t>(cfg_.lines);
  const auto pixels = static_cast<std::uint64_t>(cfg_.pixels_per_line);
  if (n > 0 && (s.stroke >= strokes_ || s.sample >= stroke_samples(s.stroke)))
    s = {s.frame + 1, 0, 0};  // a state of another generator: restart at the next frame
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t circle = s.stroke / 2, k = s.sample;
    const std::uint32_t samples = stroke_samples(s.stroke);
    // The phase in whole samples of a turn, exact in integers: θ = 2π·m/n_turn.
    const std::uint64_t m = frame_offset(s) % turn_;
    const double theta = kTwoPi * (static_cast<double>(m) / turn_);
    RasterTag g;
    g.line = circle;
    g.pixel = kNoPixel;
    g.flags = RasterFlag::kForward;
    double r;
    if ((s.stroke & 1u) == 0) {
      r = radius(circle, cfg_.lines);
      g.flags |= RasterFlag::kImage;
      g.pixel = static_cast<std::uint32_t>(m * pixels / turn_);
      if (k == 0) g.flags |= RasterFlag::kLineStart;
      if (k == 0 && circle == 0) g.flags |= RasterFlag::kFrameStart;
      if (circle + 1 == lines && k + 1 == samples) g.flags |= RasterFlag::kFrameEnd;
    } else if (circle + 1 == lines) {  // the return to the outer circle
      r = ramp(radius(circle, cfg_.lines), 1.0, static_cast<double>(k) / samples);
      g.line = lines;
      g.flags |= RasterFlag::kReturn;
    } else {
      r = ramp(radius(circle, cfg_.lines), radius(circle + 1, cfg_.lines),
               static_cast<double>(k) / samples);
    }
    u[i] = r * std::cos(theta);
    v[i] = r * std::sin(theta);
    tag[i] = g;
    if (++s.sample == samples) {
      s.sample = 0;
      if (++s.stroke == strokes_) {
        s.stroke = 0;
        ++s.frame;
      }
    }
  }
  return n;
}

}  // namespace spmscan
