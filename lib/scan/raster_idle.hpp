// raster_idle.hpp: the raster with an idle stroke — forward lines imaged, a faster retrace.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// ScanMode::kRasterIdle, the conventional raster: every line is scanned forward (u rising)
/// and imaged, then the fast axis runs back idle at idle_speed_ratio × the forward speed while
/// the slow axis steps to the next row. With u_e = 1 + 2·overscan, line j (row
/// v_j = −1 + (2j+1)/lines) is
///   forward  u = −u_e + 2u_e·k/n_f,  v = v_j,                          k = 0 … n_f − 1,
///   retrace  u =  u_e − 2u_e·k/n_r,  v = v_j + (v_{j+1} − v_j)·k/n_r,  k = 0 … n_r − 1,
/// and the last line's retrace is the frame's return (kReturn), v running back to v_0. The
/// timing follows RasterConfig: line_rate_hz counts forward + retrace cycles per second
/// (n_f : n_r = idle_speed_ratio : 1) or tip_speed_nm_s sets the forward speed;
/// backward_speed_ratio and return_lines do not apply (the retrace is not imaged).
/// RasterState: stroke 2j is line j forward, 2j + 1 its retrace.
class RasterIdle {
 public:
  /// Validates the frame (fields "frame.…") and idle_speed_ratio (1 … 100).
  static Result<RasterIdle> make(const RasterConfig& c, double idle_speed_ratio);
  static constexpr double kMinIdleSpeedRatio = 1.0;    ///< idle_speed_ratio, lowest
  static constexpr double kMaxIdleSpeedRatio = 100.0;  ///< idle_speed_ratio, highest

  /// Fills min(u.size(), v.size(), tag.size()) samples from s on, advancing s; returns the
  /// count. Forward lines carry kForward, image samples kImage and their column; the retrace
  /// carries the line's index. A state of another generator restarts at the next frame.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const RasterState& s) const;
  std::uint64_t frame_samples() const { return frame_samples_; }  ///< lines·(n_f + n_r)
  double u_extent() const { return ue_; }                         ///< u_e = 1 + 2·overscan
  double v_extent() const { return 1.0; }  ///< rows and the return stay inside the image
  /// Bound of max(|Δu|, |Δv|) per sample: the retrace's u step, or v's over the return.
  double max_step() const { return max_step_; }
  std::uint32_t forward_samples() const { return n_[0]; }  ///< n_f, overscan included
  std::uint32_t retrace_samples() const { return n_[1]; }  ///< n_r

 private:
  RasterIdle() = default;
  RasterConfig cfg_{};
  std::uint32_t n_[2]{};                           // samples of the forward stroke, the retrace
  std::uint32_t image_begin_ = 0, image_end_ = 0;  // forward image samples [begin, end)
  double step_[2]{};                               // |Δu| per sample of either stroke
  double ue_ = 1.0;
  std::uint64_t frame_samples_ = 0;
  double max_step_ = 0.0;
};

}  // namespace spmscan
