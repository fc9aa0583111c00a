// spiral.hpp: the Archimedean spiral scan — centre out at constant angular or linear speed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// ScanMode::kSpiral: the Archimedean spiral r = a·θ, a = 1/(2π·turns), from the centre out
/// to r = 1 at θ_end = 2π·turns; u = r·cos θ, v = r·sin θ. Its arc length is
///   s(θ) = (a/2)·(θ·√(1 + θ²) + asinh θ).
/// Constant angular speed: θ = ω·t. Constant linear speed: s = c·t, and θ(s) inverts s(θ) by
/// Newton's method from θ₀ = √(2s/a) — an upper bound of the root (s(θ) ≥ aθ²/2) on a convex
/// increasing function, so the iteration falls monotonically onto it, a pure function of s.
/// The rate: line_rate_hz is the turns per second of the outer turn (at constant angular
/// speed, of every turn; at constant linear speed c = 2π·line_rate_hz); tip_speed_nm_s the
/// speed along the path (at constant angular speed, on the outer turn, ω = tip speed / the
/// radius line_length_nm/2). After the edge the tip returns straight down the +u axis to the
/// centre, u = (1 + cos(π·k/n_ret))/2, v = 0 (kReturn, not imaged), its peak speed
/// backward_speed_ratio × the speed at the edge. Pixel/line tags: line = turn index
/// ⌊θ/2π⌋, pixel = angular bin ⌊(θ/2π − line)·N⌋. frame.lines and overscan do not apply.
/// RasterState: stroke 0 is the spiral, stroke 1 the return.
class Spiral {
 public:
  /// Validates the frame (fields "frame.…") and spiral_turns (1 … 65536); at least
  /// max(pixels_per_line, 16) samples on the outer turn.
  static Result<Spiral> make(const RasterConfig& c, int turns, bool constant_linear_speed);
  static constexpr int kMaxTurns = 65536;  ///< most turns (fewest 1)

  /// Fills min(u.size(), v.size(), tag.size()) samples from s on, advancing s; returns the
  /// count. The spiral's samples carry kForward and kImage, kLineStart at each turn's first
  /// sample. A state of another generator restarts at the next frame.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const RasterState& s) const;
  std::uint64_t frame_samples() const { return std::uint64_t{n_[0]} + n_[1]; }  ///< per frame
  double u_extent() const { return 1.0; }                                       ///< the edge r = 1
  double v_extent() const { return 1.0; }                                       ///< the edge r = 1
  double max_step() const { return max_step_; }           ///< bound of max(|Δu|, |Δv|) per sample
  std::uint32_t spiral_samples() const { return n_[0]; }  ///< samples from the centre out
  std::uint32_t return_samples() const { return n_[1]; }  ///< samples of the return
  /// Arc length per sample at constant linear speed (frame units), else 0.
  double arc_step() const { return linear_ ? ds_ : 0.0; }
  /// θ of the spiral point at arc length s (frame units) from the centre.
  double theta_of_arc(double s) const;
  /// Arc length from the centre to angle θ, s(θ).
  double arc_of_theta(double theta) const;
  int turns() const { return turns_; }  ///< turns from the centre to the edge
  /// Per sample: arc length at constant linear speed, Δθ at constant angular speed.
  double sample_step() const { return ds_; }
  bool constant_linear_speed() const { return linear_; }  ///< how θ advances per sample

 private:
  Spiral() = default;
  double theta_at(std::uint32_t k) const;  // θ of spiral sample k

  int turns_ = 1, pixels_ = 1;
  bool linear_ = true;
  double a_ = 0.0;        // r = a·θ
  double ds_ = 0.0;       // arc length per sample (linear) or Δθ per sample (angular)
  std::uint32_t n_[2]{};  // samples of the spiral, of the return
  double max_step_ = 0.0;
};

}  // namespace spmscan
