// play_stage.cpp: the RT side of a play — ramp, drive, hold — and the sensor capture.
#include "engine/play_stage.hpp"

#include "engine/pipeline.hpp"

namespace spmscan::engine {

void PlayStage::begin(PlayBuffer* p, std::uint64_t max_hold) noexcept {
  buf_ = p;
  ramping_ = true;
  first_ = played_ = captured_ = held_ = 0;
  total_ = p->size();
  max_hold_ = max_hold;
  last_row_ = false;
  outcome_ = PlayOutcome::kRunning;
  p->outcome.store(PlayOutcome::kRunning, std::memory_order_release);
}

void PlayStage::refuse(PlayBuffer* p, bool fault) noexcept {
  p->outcome.store(fault ? PlayOutcome::kFault : PlayOutcome::kStopped, std::memory_order_release);
}

void PlayStage::fill(std::size_t n, std::uint64_t first, std::array<double, 2> from,
                     std::array<double, 2> step, double* x, double* y) noexcept {
  const double* xv = buf_->x_V.data();
  const double* yv = buf_->y_V.data();
  for (std::size_t k = 0; k < n; ++k) {
    if (ramping_) {
      slew_towards(&from[0], xv[0], step[0]);
      slew_towards(&from[1], yv[0], step[1]);
      ramping_ = !(from[0] == xv[0] && from[1] == yv[0]);
      if (ramping_) {
        x[k] = from[0];
        y[k] = from[1];
        continue;
      }
      first_ = first + k;  // the sample that arrives is the drive's first
    }
    std::uint64_t i = total_ - 1;  // after the last sample: held there
    if (played_ < total_)
      i = played_++;
    else
      ++held_;
    x[k] = xv[i];
    y[k] = yv[i];
  }
  buf_->played.store(played_, std::memory_order_relaxed);
}

void PlayStage::capture(std::span<const std::uint64_t> tags, std::span<const double> values,
                        std::size_t inputs, int sensor_x, int sensor_y) noexcept {
  if (buf_ == nullptr || ramping_ || inputs == 0) return;
  const auto sx = static_cast<std::size_t>(sensor_x), sy = static_cast<std::size_t>(sensor_y);
  for (std::size_t r = 0; r < tags.size(); ++r) {
    if (tags[r] < first_ || tags[r] - first_ >= played_) continue;  // not (yet) of the drive
    const std::uint64_t k = tags[r] - first_;
    buf_->sensor_x_nm[k] = values[r * inputs + sx];
    buf_->sensor_y_nm[k] = values[r * inputs + sy];
    ++captured_;
    if (k == total_ - 1) last_row_ = true;
  }
  buf_->captured.store(captured_, std::memory_order_relaxed);
}

bool PlayStage::finished() const noexcept {
  return buf_ != nullptr && played_ == total_ && (last_row_ || held_ >= max_hold_);
}

void PlayStage::finish(PlayOutcome o) noexcept {
  if (buf_ == nullptr) return;
  outcome_ = o;
  buf_->played.store(played_, std::memory_order_relaxed);
  buf_->captured.store(captured_, std::memory_order_relaxed);
  buf_->outcome.store(o, std::memory_order_release);  // the last access: the owner may free it
  buf_ = nullptr;
}

}  // namespace spmscan::engine
