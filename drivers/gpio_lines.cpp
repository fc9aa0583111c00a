// gpio_lines.cpp: the recording GPIO back end.
#include "drivers/gpio_lines.hpp"

#include <time.h>

#include <utility>

namespace spmscan {
namespace {

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace

RecordingLines::RecordingLines(GpioLineConfig config, std::size_t reserve)
    : config_(std::move(config)), levels_(config_.initial) {
  levels_.resize(config_.offsets.size(), false);
  transitions_.reserve(reserve);
}

bool RecordingLines::open(std::string*) {
  levels_ = config_.initial;
  levels_.resize(config_.offsets.size(), false);
  transitions_.clear();
  polls_ = 0;
  dropped_ = 0;
  return true;
}

void RecordingLines::set(int i, bool level) noexcept {
  if (levels_[i] == level) return;
  levels_[i] = level;
  if (transitions_.size() < kMaxTransitions)
    transitions_.push_back({now_ns(), i, level});
  else
    ++dropped_;
}

bool RecordingLines::interlock_tripped() noexcept {
  if (config_.interlock < 0) return false;
  ++polls_;
  return config_.trip_at_poll != 0 && polls_ >= config_.trip_at_poll;
}

}  // namespace spmscan
