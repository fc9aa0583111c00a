// sensor_drift.cpp: the first line's sums of sensor and intended target, and the estimate
// updated from them at every frame start.
#include "engine/sensor_drift.hpp"

#include <algorithm>

namespace spmscan::engine {

void SensorDriftStage::scan_start() {
  started_ = false;
  dirty_ = true;
  in_line_ = false;
  n_target_ = n_sensed_ = 0;
}

// Frame F−1 ends: its measurement updates the estimate when it is complete and of the
// reference's kind in an unchanged geometry; frame F starts being measured.
void SensorDriftStage::frame_start(double t_s) {
  const bool complete = n_target_ > 0 && n_sensed_ == n_target_;
  if (started_ && on() && complete && frame_clean_) {
    if (!est_.referenced) ref_after_approach_ = frame_after_approach_;
    if (frame_after_approach_ != ref_after_approach_ && ++other_kind_ >= 2) {
      est_ = sensor_drift_freeze(est_);  // the scan changed its habit: a new reference
      ref_after_approach_ = frame_after_approach_;
    }
    if (frame_after_approach_ == ref_after_approach_) {
      other_kind_ = 0;
      const double n = static_cast<double>(n_target_);
      const SensorFrameError m{{(sensed_[0] - target_[0]) / n, (sensed_[1] - target_[1]) / n},
                               t_sum_ / n};
      est_ = sensor_drift_update(est_, cfg_, m, t_s);
    }
  }
  if (dirty_) est_ = sensor_drift_freeze(est_);
  frame_clean_ = !dirty_;  // a change during frame F−1 leaves F's memory state new too
  dirty_ = false;
  frame_after_approach_ = approached_;
  approached_ = false;
  started_ = true;
  in_line_ = true;
  begin_ = end_ = 0;
  target_[0] = target_[1] = sensed_[0] = sensed_[1] = t_sum_ = 0.0;
  n_target_ = n_sensed_ = 0;
}

void SensorDriftStage::scan_block(std::uint64_t first, std::span<const double> tx,
                                  std::span<const double> ty, AxisNm correction,
                                  std::span<const RasterTag> tags, double fs) {
  const std::size_t n = std::min({tx.size(), ty.size(), tags.size()});
  for (std::size_t k = 0; k < n; ++k) {
    const RasterTag& t = tags[k];
    if (t.flags & RasterFlag::kFrameStart) frame_start(static_cast<double>(first + k) / fs);
    if (!in_line_) continue;
    if (t.line != 0) {
      in_line_ = false;
      continue;
    }
    if (!(t.flags & RasterFlag::kImage)) {  // the line's image samples end: one stretch
      if (n_target_ > 0) in_line_ = false;
      continue;
    }
    if (n_target_ == 0) begin_ = first + k;
    end_ = first + k + 1;
    target_[0] += tx[k] - correction.x;
    target_[1] += ty[k] - correction.y;
    t_sum_ += static_cast<double>(first + k) / fs;
    ++n_target_;
  }
}

void SensorDriftStage::sensor_rows(std::span<const std::uint64_t> sample,
                                   std::span<const double> values, std::size_t inputs, int col_x,
                                   int col_y) noexcept {
  if (col_x < 0 || col_y < 0) return;
  const std::size_t cx = static_cast<std::size_t>(col_x), cy = static_cast<std::size_t>(col_y);
  if (cx >= inputs || cy >= inputs) return;
  sensor_ = true;
  if (n_target_ == 0) return;
  for (std::size_t r = 0; r < sample.size() && (r + 1) * inputs <= values.size(); ++r) {
    if (sample[r] < begin_ || sample[r] >= end_) continue;
    sensed_[0] += values[r * inputs + cx];
    sensed_[1] += values[r * inputs + cy];
    ++n_sensed_;
  }
}

}  // namespace spmscan::engine
