// fifo_clock.cpp: the emulated DAC FIFO's arithmetic.
#include "drivers/fifo_clock.hpp"

#include <cmath>

#include "rt/clock.hpp"

namespace spmscan {

std::int64_t FifoClock::monotonic_ns() noexcept {
  return rt::now_ns();
}

void FifoClock::configure(double sample_rate_hz, std::uint32_t fifo_samples) {
  rate_per_ns_ = sample_rate_hz * 1e-9;
  fifo_ = fifo_samples;
}

void FifoClock::start() noexcept {
  started_.store(false, std::memory_order_relaxed);
  t0_.store(0, std::memory_order_relaxed);
  written_.store(0, std::memory_order_relaxed);
  underrun_.store(0, std::memory_order_relaxed);
}

std::uint64_t FifoClock::due(std::int64_t t) const noexcept {
  if (!started_.load(std::memory_order_acquire)) return 0;
  const std::int64_t dt = t - t0_.load(std::memory_order_relaxed);
  return dt <= 0 ? 0
                 : static_cast<std::uint64_t>(std::floor(static_cast<double>(dt) * rate_per_ns_));
}

std::uint32_t FifoClock::queued_at(std::int64_t t) const noexcept {
  const std::uint64_t w = written_.load(std::memory_order_relaxed);
  const std::uint64_t d = due(t);
  return w > d ? static_cast<std::uint32_t>(w - d) : 0;
}

bool FifoClock::fits(std::size_t n, std::int64_t t) const noexcept {
  return static_cast<std::uint64_t>(queued_at(t)) + n <= fifo_;
}

bool FifoClock::commit(std::size_t n, std::int64_t t) noexcept {
  if (!started_.load(std::memory_order_relaxed)) {
    t0_.store(t, std::memory_order_relaxed);
    started_.store(true, std::memory_order_release);
  }
  std::uint64_t w = written_.load(std::memory_order_relaxed);
  const std::uint64_t d = due(t);
  const bool underrun = w < d;
  if (underrun) {
    underrun_.fetch_add(d - w, std::memory_order_relaxed);
    w = d;
  }
  written_.store(w + n, std::memory_order_relaxed);
  return underrun;
}

}  // namespace spmscan
