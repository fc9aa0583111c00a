// cycloid.cpp: validation and the generator of the cycloid scan (raster centre + circle).
#include "scan/cycloid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint32_t kMinTurnSamples = 8;  // fewer and the circle is a polygon of chords

}  // namespace

Cycloid::Cycloid(const RasterMode& centre, double radius, std::uint32_t turns)
    : centre_(centre), radius_(radius), turns_(turns) {
  const RasterTiming& t = centre.raster().timing();
  const double dphi = kTwoPi * turns / std::min(t.forward_samples, t.backward_samples);
  max_step_ = centre.max_step() + radius * dphi;
}

Result<Cycloid> Cycloid::make(const RasterConfig& c, double radius) {
  const Result<RasterMode> centre = RasterMode::make(c);
  if (!centre) return centre.error();
  if (!(radius > 0.0 && radius <= kMaxRadius)) {
    return check::bad("cycloid_radius", radius, "0 < cycloid_radius ≤ 1 (frame units)");
  }
  const RasterTiming& t = centre->raster().timing();
  const auto turns =
      static_cast<std::uint32_t>(std::max(1L, std::lround(c.pixels_per_line * t.stroke_extent)));
  const std::uint32_t fastest = std::min(t.forward_samples, t.backward_samples);
  if (fastest < kMinTurnSamples * turns) {
    const double need = c.sample_rate_hz * kMinTurnSamples * turns / fastest;
    return check::bad("frame.sample_rate_hz", c.sample_rate_hz,
                      "≥ " + check::num(std::ceil(need)) + " Hz at this timing",
                      "the cycloid turns " + std::to_string(turns) + " times in a stroke of " +
                          std::to_string(fastest) + " samples, 8 samples a turn needed");
  }
  return Cycloid(centre.value(), radius, turns);
}

std::size_t Cycloid::fill(RasterState& s, std::span<double> u, std::span<double> v,
                          std::span<RasterTag> tag) const {
  const std::size_t n = std::min({u.size(), v.size(), tag.size()});
  if (n > 0 && !centre_.reachable(s)) s = {s.frame + 1, 0, 0};  // as the raster restarts
  RasterState at = s;  // walks along with the raster to know each sample's stroke phase
  centre_.fill(s, u, v, tag);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t samples = centre_.stroke_samples(at.stroke);
    const double phi = kTwoPi * (static_cast<double>(turns_) * at.sample / samples);
    u[i] += radius_ * std::cos(phi);
    v[i] += radius_ * std::sin(phi);
    if (++at.sample == samples) {
      at.sample = 0;
      if (++at.stroke == centre_.raster().timing().strokes_per_frame) at.stroke = 0;
    }
  }
  return n;
}

}  // namespace spmscan
