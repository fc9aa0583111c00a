// sensor_drift.hpp: the drift the position sensor sees, in the RT path — per frame the sums of
// the sensor and of the intended targets over the first line, handed to the pure estimator
// (lib/scan/sensor_drift.hpp) at the frame's end → DriftComponents::sensor.
#pragma once

#include <cstdint>
#include <span>

#include "scan/raster.hpp"
#include "scan/sensor_drift.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// The measurement point is the first image line of every frame: the scan revisits it in the
/// same state of the HCE's memory each frame, so sensor − intended target there changes from
/// frame to frame only by drift. The renderer adds the intended targets of that line as it
/// renders them; the sensor rows (tagged with the output sample they describe) arrive later
/// and are summed over the same samples. At the next frame start the frame whose sums are
/// complete (as many sensor rows as targets) updates the estimate. A frame is not used when
/// the window changed since the frame before it, and frames after an approach (the compulsory
/// correction) and frames after a frame are two memory states: only the reference's kind is
/// used (two frames of the other kind in a row make it the reference's). Allocation-free.
class SensorDriftStage {
 public:
  /// The settings from now on (enabled, limits); off, the component is 0 and nothing updates.
  void take(const SensorDriftConfig& c) { cfg_ = c; }
  /// A new scan starts (a new trajectory): its frames are a new geometry.
  void scan_start();
  /// The window or the frame changed: the frames measured next are a new geometry.
  void geometry_changed() { dirty_ = true; }
  /// The driver has a position sensor (DriverInfo): the estimate is on from the start, so that
  /// the status does not change when its first rows arrive.
  void attach_sensor() { sensor_ = true; }
  /// The approach to the frame's start begins (after a compulsory correction).
  void approached() { approached_ = true; }

  /// A scan block from output sample `first`: its targets, the correcting part of the drift
  /// offset in them (thermal + sensor: target − correction is the intended target) and the
  /// raster tags; t = sample / fs.
  void scan_block(std::uint64_t first, std::span<const double> tx, std::span<const double> ty,
                  AxisNm correction, std::span<const RasterTag> tags, double fs);
  /// Input rows: `sample` their tags, `values` row-major with `inputs` columns, of which
  /// `col_x`, `col_y` carry the position sensor (DriverInfo::sensor_input_x/y). The first call
  /// with both columns valid attaches the sensor.
  void sensor_rows(std::span<const std::uint64_t> sample, std::span<const double> values,
                   std::size_t inputs, int col_x, int col_y) noexcept;

  bool on() const { return sensor_ && cfg_.enabled; }  ///< the estimate runs
  /// The correction offset at time t_s (DriftComponents::sensor), 0 when not on().
  AxisNm offset(double t_s) const { return on() ? sensor_drift_offset(est_, t_s) : AxisNm{}; }
  const SensorDriftState& estimate() const { return est_; }  ///< for status

 private:
  void frame_start(double t_s);

  SensorDriftConfig cfg_{};
  SensorDriftState est_{};
  bool sensor_ = false;
  // The frame being measured.
  bool in_line_ = false;               // its first line is being rendered
  std::uint64_t begin_ = 0, end_ = 0;  // the line's samples [begin_, end_)
  double target_[2]{}, sensed_[2]{}, t_sum_ = 0.0;
  std::uint64_t n_target_ = 0, n_sensed_ = 0;
  bool frame_after_approach_ = false, frame_clean_ = false;
  // Context.
  bool started_ = false;             // a frame start has been seen since scan_start()
  bool dirty_ = false;               // the geometry changed since the measured frame started
  bool approached_ = false;          // an approach since the last frame start
  bool ref_after_approach_ = false;  // the kind of frame the reference is
  int other_kind_ = 0;               // frames of the other kind in a row
};

}  // namespace spmscan::engine
