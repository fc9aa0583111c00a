// thermal_stage.cpp: the frame loss of the drive, and the thermal node stepped with it.
#include "engine/thermal_stage.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan::engine {

void ThermalStage::take(const std::optional<ThermalModel>& m) {
  model_ = m;
  idle();
}

void ThermalStage::scan_block(const std::array<std::span<const double>, 2>& x,
                              const std::array<std::span<const double>, 2>& h,
                              std::span<const RasterTag> tags, double frame_rate_hz) {
  if (!model_) return;
  const std::size_t n = std::min({x[0].size(), x[1].size(), h[0].size(), h[1].size(), tags.size()});
  for (std::size_t k = 0; k < n; ++k) {
    if (started_) {
      for (int i = 0; i < 2; ++i)
        acc_[i] += 0.5 * (x[i][k] + x_prev_[i]) * (h[i][k] - h_prev_[i]);  // ∮ x dh
    }
    if (tags[k].flags & RasterFlag::kFrameStart) {
      if (started_) {  // the frame before closed here: its loss heats the next one
        loss_ = {std::abs(acc_[0]), std::abs(acc_[1])};
        rate_hz_ = frame_rate_hz;
      }
      started_ = true;
      acc_ = {};
    }
    for (int i = 0; i < 2; ++i) {
      x_prev_[i] = x[i][k];
      h_prev_[i] = h[i][k];
    }
  }
}

void ThermalStage::idle() {
  started_ = false;
  acc_ = {};
  loss_ = {};
  rate_hz_ = 0.0;
}

void ThermalStage::step(double dt_s) {
  if (!model_) return;
  model_->step({loss_[0], rate_hz_}, {loss_[1], rate_hz_}, dt_s);  // (1995:28) → (1995:46)
}

}  // namespace spmscan::engine
