// raster_mode.hpp: the triangle raster (Raster) as a scan mode — the generator interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// ScanMode::kRaster: the triangle raster of raster.hpp, both directions imaged, with the
/// bounds and frame bookkeeping every mode generator offers (see Trajectory).
class RasterMode {
 public:
  /// Validates through Raster::make; the error names the field as "frame.…".
  static Result<RasterMode> make(const RasterConfig& c);

  /// Raster::fill.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const {
    return raster_.fill(s, u, v, tag);
  }
  /// True when s is a state of this raster (else fill() restarts at the next frame).
  bool reachable(const RasterState& s) const;
  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const RasterState& s) const;
  std::uint64_t frame_samples() const { return raster_.timing().frame_samples; }  ///< per frame
  double u_extent() const { return raster_.timing().stroke_extent; }  ///< u_e = 1 + 2·overscan
  double v_extent() const { return 1.0; }  ///< the rows and the return stay inside the image
  /// Bound of max(|Δu|, |Δv|) between consecutive samples: the faster stroke's step, or the
  /// slow axis' step across a turn (2/lines at once when overscan is 0) or the return.
  double max_step() const { return max_step_; }
  /// Samples of stroke `stroke` (forward strokes are even).
  std::uint32_t stroke_samples(std::uint32_t stroke) const;
  const Raster& raster() const { return raster_; }  ///< the raster

 private:
  explicit RasterMode(const Raster& r);
  Raster raster_;
  double max_step_ = 0.0;
};

}  // namespace spmscan
