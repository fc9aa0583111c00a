// circle.hpp: the circular scan (1995:44) — concentric image circles joined by radial ramps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// ScanMode::kCircle, the circular scan of the 1995 paper: the axes run cos and sin of one
/// phase, u = r·cos ωt, v = r·sin ωt  // (1995:44)
/// (the paper drives X with b_y·cos α and Y with the sine; the HCE inverts each axis).
/// One image line is one revolution; a frame holds `lines` concentric circles of radius
/// r_j = (lines − j)/lines, from the outer edge r_0 = 1 inward (lines = 1: one circle, r = 1,
/// repeated). The phase runs on at constant ω for the whole frame, θ = 2π·i/n_turn at frame
/// sample i, so the frame never stops turning. Between circles the radius ramps smoothly,
/// r = r_j + (r_{j+1} − r_j)·(1 − cos(π·k/n_step))/2 over n_step = n_turn/4 samples (not
/// imaged); after the last circle a like ramp of one to two turns returns to r_0 (kReturn),
/// its length chosen so that a frame is a whole number of turns and the next frame starts at
/// θ = 0. Pixels are angular bins, pixel = ⌊(θ mod 2π)·N/2π⌋ counter-clockwise from +u.
/// line_rate_hz counts revolutions per second; tip_speed_nm_s is the speed on the outer
/// circle (its diameter is line_length_nm). overscan and backward_speed_ratio do not apply.
/// RasterState: stroke 2j is circle j, 2j + 1 the ramp after it (the return for the last).
class Circle {
 public:
  /// Validates the frame (fields "frame.…"); at least max(pixels_per_line, 16) samples a turn.
  static Result<Circle> make(const RasterConfig& c);

  /// Fills min(u.size(), v.size(), tag.size()) samples from s on, advancing s; returns the
  /// count. Every sample carries kForward (one sense of rotation); a circle's samples kImage
  /// and their angular bin. A state of another generator restarts at the next frame.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const RasterState& s) const;
  std::uint64_t frame_samples() const { return frame_samples_; }  ///< a whole number of turns
  double u_extent() const { return 1.0; }                         ///< the outer circle
  double v_extent() const { return 1.0; }                         ///< the outer circle
  /// Bound of max(|Δu|, |Δv|) per sample: the turn's 2π/n_turn plus the steepest ramp step.
  double max_step() const { return max_step_; }
  std::uint32_t turn_samples() const { return turn_; }  ///< n_turn, samples per revolution
  std::uint32_t ramp_samples() const {
    return step_;
  }                                                   ///< n_step, samples of a ramp between circles
  std::uint32_t strokes() const { return strokes_; }  ///< strokes per frame (circles and ramps)
  /// Samples of stroke `stroke`: a turn, a ramp, or the return for the last.
  std::uint32_t samples_of(std::uint32_t stroke) const { return stroke_samples(stroke); }

 private:
  Circle() = default;
  std::uint32_t stroke_samples(std::uint32_t stroke) const;

  RasterConfig cfg_{};
  std::uint32_t turn_ = 0;     // samples per revolution
  std::uint32_t step_ = 0;     // samples of a ramp between circles
  std::uint32_t return_ = 0;   // samples of the return ramp (0 when lines = 1)
  std::uint32_t strokes_ = 0;  // strokes per frame
  std::uint64_t frame_samples_ = 0;
  double max_step_ = 0.0;
};

}  // namespace spmscan
