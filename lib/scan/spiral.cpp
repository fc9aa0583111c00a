// spiral.cpp: validation, timing, arc-length inversion and the generator of the spiral scan.
#include "scan/spiral.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/param_check.hpp"
#include "scan/frame_timing.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kMinTurnSamples = 16.0;  // as the circle: a coarser polygon is no turn
constexpr int kNewtonSteps = 60;          // far more than the ~6 quadratic steps a root takes

}  // namespace

double Spiral::arc_of_theta(double theta) const {
  return 0.5 * a_ * (theta * std::sqrt(1.0 + theta * theta) + std::asinh(theta));
}

double Spiral::theta_of_arc(double s) const {
  double theta = std::sqrt(2.0 * s / a_);
  for (int i = 0; i < kNewtonSteps; ++i) {
    const double d = (arc_of_theta(theta) - s) / (a_ * std::sqrt(1.0 + theta * theta));
    if (!(d > 0.0)) break;  // from above the root, a step that does not fall has converged
    theta -= d;
  }
  return theta;
}

Result<Spiral> Spiral::make(const RasterConfig& c, int turns, bool constant_linear_speed) {
  const Result<FrameSpeed> fr = check_frame(c);
  if (!fr) return fr.error();
  const FrameSpeed& f = fr.value();
  if (turns < 1 || turns > kMaxTurns)
    return ParamError{"spiral_turns", std::to_string(turns), "an integer 1 … 65536", {}};
  Spiral sp;
  sp.turns_ = turns;
  sp.pixels_ = c.pixels_per_line;
  sp.linear_ = constant_linear_speed;
  sp.a_ = 1.0 / (kTwoPi * turns);
  const double theta_end = kTwoPi * turns;
  // The speed on the outer turn (frame units/s): 2π·line_rate_hz or the tip speed.
  const double speed = f.by_rate ? kTwoPi * c.line_rate_hz : f.speed_per_s;
  const double outer_arc = sp.arc_of_theta(theta_end) - sp.arc_of_theta(theta_end - kTwoPi);
  const double duration = constant_linear_speed ? sp.arc_of_theta(theta_end) / speed
                                                : theta_end / speed;  // ω = speed / 1
  const Result<std::uint32_t> n = stretch_samples(duration, c, f);
  if (!n) return n.error();
  sp.n_[0] = n.value();
  sp.ds_ = (constant_linear_speed ? sp.arc_of_theta(theta_end) : theta_end) / sp.n_[0];
  // The step on the outer turn: ds, or the chord of Δθ at r = 1 with the radial part.
  const double edge_step = constant_linear_speed ? sp.ds_ : sp.ds_ * std::sqrt(1.0 + sp.a_ * sp.a_);
  const double outer_samples = constant_linear_speed ? outer_arc / sp.ds_ : kTwoPi / sp.ds_;
  const double need = std::max(static_cast<double>(c.pixels_per_line), kMinTurnSamples);
  if (outer_samples < need) {
    return check::bad("frame.sample_rate_hz", c.sample_rate_hz,
                      "≥ " + check::num(std::ceil(c.sample_rate_hz * need / outer_samples)) +
                          " Hz at this timing",
                      "the outer turn has " + check::num(std::floor(outer_samples)) +
                          " samples, at least " + check::num(need) +
                          " needed (pixels_per_line, and 16)");
  }
  // The return's cosine profile peaks at π/2 times its mean speed.
  const double ret = std::ceil(0.5 * kPi / (c.backward_speed_ratio * edge_step));
  if (!(ret <= 2147483647.0)) {
    return check::bad("frame.backward_speed_ratio", c.backward_speed_ratio,
                      "a ratio giving at most 2^31 − 1 samples of return",
                      "the return would take " + check::num(ret) + " samples");
  }
  sp.n_[1] = static_cast<std::uint32_t>(std::max(1.0, ret));
  const double spiral_step = constant_linear_speed ? sp.ds_ : sp.ds_ * (1.0 + sp.a_);
  sp.max_step_ = std::max(spiral_step, 0.5 * kPi / sp.n_[1]);
  return sp;
}

double Spiral::theta_at(std::uint32_t k) const {
  const double x = ds_ * k;
  return linear_ ? theta_of_arc(x) : x;
}

std::uint64_t Spiral::frame_offset(const RasterState& s) const {
  if (s.stroke > 1 || s.sample >= n_[s.stroke]) return 0;
  return (s.stroke == 1 ? n_[0] : 0) + std::uint64_t{s.sample};
}

std::size_t Spiral::fill(RasterState& s, std::span<double> u, std::span<double> v,
                         std::span<RasterTag> tag) const {
  const std::size_t n = std::min({u.size(), v.size(), tag.size()});
  if (n > 0 && (s.stroke > 1 || s.sample >= n_[s.stroke]))
    s = {s.frame + 1, 0, 0};  // a state of another generator: restart at the next frame
  const auto last_turn = static_cast<std::uint32_t>(turns_ - 1);
  auto turn_of = [&](double theta) {
    return std::min(static_cast<std::uint32_t>(theta / kTwoPi), last_turn);
  };
  // The previous sample's turn decides kLineStart; it is recomputed, not carried, at a block
  // start so that any split gives the same tags.
  std::uint32_t prev_turn = s.stroke == 0 && s.sample > 0 ? turn_of(theta_at(s.sample - 1)) : 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = s.sample;
    RasterTag g;
    if (s.stroke == 0) {
      const double theta = theta_at(k);
      const double r = a_ * theta;
      u[i] = r * std::cos(theta);
      v[i] = r * std::sin(theta);
      const std::uint32_t turn = turn_of(theta);
      const double frac = theta / kTwoPi - turn;
      g.line = turn;
      g.pixel = std::min(static_cast<std::uint32_t>(std::max(0.0, frac * pixels_)),
                         static_cast<std::uint32_t>(pixels_ - 1));
      g.flags = RasterFlag::kForward | RasterFlag::kImage;
      if (k == 0 || turn != prev_turn) g.flags |= RasterFlag::kLineStart;
      if (k == 0) g.flags |= RasterFlag::kFrameStart;
      if (k + 1 == n_[0]) g.flags |= RasterFlag::kFrameEnd;
      prev_turn = turn;
    } else {
      u[i] = 0.5 * (1.0 + std::cos(kPi * (static_cast<double>(k) / n_[1])));
      v[i] = 0.0;
      g.line = static_cast<std::uint32_t>(turns_);
      g.pixel = kNoPixel;
      g.flags = RasterFlag::kReturn | (k == 0 ? RasterFlag::kLineStart : 0);
    }
    tag[i] = g;
    if (++s.sample == n_[s.stroke]) {
      s.sample = 0;
      if (++s.stroke == 2) {
        s.stroke = 0;
        ++s.frame;
      }
    }
  }
  return n;
}

}  // namespace spmscan
