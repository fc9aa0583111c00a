// creep_stage.cpp: the per-sample creep inverse and the model's stepping outside a scan.
#include "engine/creep_stage.hpp"

#include <algorithm>

namespace spmscan::engine {

void CreepStage::take(const std::optional<CreepModel>& m,
                      const std::optional<CreepSettings>& settings) {
  if (settings == settings_) return;  // the model in use goes on, its history with it
  settings_ = settings;
  model_ = m;
  if (model_) model_->reset(h_);
}

void CreepStage::rest_at(double h) {
  h_ = h;
  if (model_) model_->reset(h);
}

std::uint32_t CreepStage::compensate(std::span<const double> target, std::span<double> h, double lo,
                                     double hi) {
  const std::size_t n = std::min(target.size(), h.size());
  std::uint32_t held = 0;
  if (!model_) {
    std::copy_n(target.begin(), n, h.begin());
    if (n > 0) h_ = target[n - 1];
    return 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double t = target[i];
    double v = t - model_->creep();  // h + creep = target (lib/hce/creep.hpp)
    if (v < lo && t >= lo) {
      v = lo;
      ++held;
    } else if (v > hi && t <= hi) {
      v = hi;
      ++held;
    }
    model_->step(v);
    h[i] = v;
  }
  if (n > 0) h_ = h[n - 1];
  return held;
}

void CreepStage::follow(double h_end, std::size_t n) {
  if (n == 0) return;
  if (!model_) {
    h_ = h_end;
    return;
  }
  const double from = h_, inv = 1.0 / static_cast<double>(n);
  for (std::size_t i = 1; i <= n; ++i)
    model_->step(from + (h_end - from) * (static_cast<double>(i) * inv));
  h_ = h_end;
}

}  // namespace spmscan::engine
