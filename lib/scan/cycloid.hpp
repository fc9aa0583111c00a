// cycloid.hpp: the cycloid scan — a circle whose centre runs the raster, one turn per pixel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/raster.hpp"
#include "scan/raster_mode.hpp"

namespace spmscan {

/// ScanMode::kCycloid, built on the circular scan as the 1995 paper suggests: the tip turns on
/// a circle of radius ρ (cycloid_radius) about a centre (u_c, v_c) that runs the triangle
/// raster of the frame (Raster: rows, overscan, return, backward_speed_ratio),
///   u = u_c + ρ·cos φ,  v = v_c + ρ·sin φ,  φ = 2π·M·k/n_stroke,
/// k the sample in the raster's stroke of n_stroke samples and M = round(pixels_per_line·u_e)
/// turns a stroke (u_e = 1 + 2·overscan): the centre advances 2u_e/M ≈ 2/pixels_per_line a
/// turn, about one pixel, in either direction, and every stroke starts at φ = 0 so strokes and
/// frames join without a jump. Tags are the raster's, of the centre (line, column, flags).
/// The path leaves the image by ρ: u_extent = u_e + ρ, v_extent = 1 + ρ.
class Cycloid {
 public:
  /// Validates the raster (fields "frame.…") and cycloid_radius (0 < ρ ≤ 1); at least 8
  /// samples a turn in the faster stroke.
  static Result<Cycloid> make(const RasterConfig& c, double radius);
  static constexpr double kMaxRadius = 1.0;  ///< largest radius, frame units (smallest > 0)

  /// Fills min(u.size(), v.size(), tag.size()) samples from s on, advancing s; returns the
  /// count. A state of another generator restarts at the next frame.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const RasterState& s) const { return centre_.frame_offset(s); }
  std::uint64_t frame_samples() const { return centre_.frame_samples(); }  ///< the raster's
  double u_extent() const { return centre_.u_extent() + radius_; }         ///< u_e + ρ
  double v_extent() const { return 1.0 + radius_; }                        ///< 1 + ρ
  /// Bound of max(|Δu|, |Δv|) per sample: the raster's plus the circle's ρ·Δφ.
  double max_step() const { return max_step_; }
  std::uint32_t turns_per_stroke() const { return turns_; }  ///< M
  const Raster& raster() const { return centre_.raster(); }  ///< the centre's raster
  double radius() const { return radius_; }                  ///< ρ, frame units

 private:
  Cycloid(const RasterMode& centre, double radius, std::uint32_t turns);
  RasterMode centre_;
  double radius_ = 0.0;
  std::uint32_t turns_ = 1;
  double max_step_ = 0.0;
};

}  // namespace spmscan
