// fifo_clock.hpp: a DAC's output FIFO emulated from CLOCK_MONOTONIC, for the software drivers.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace spmscan {

/// The fill of a DAC FIFO that outputs one sample per period: samples written minus samples
/// the DAC would have output since its clock started. The clock starts at the first block
/// after start() (a buffered DAC starts its sample clock with its first sample, so the gap
/// between activate() and the first write() is no underrun). When a block arrives after the
/// FIFO ran dry, the samples the DAC lacked are counted as underrun and the FIFO restarts
/// from that block. Written only by the RT thread; every member is wait-free and
/// allocation-free; the counters are atomics, so any thread may read them.
class FifoClock {
 public:
  /// Nanoseconds on a monotonic clock.
  using NowFn = std::int64_t (*)() noexcept;
  /// CLOCK_MONOTONIC in nanoseconds (a vDSO read: no system call).
  static std::int64_t monotonic_ns() noexcept;

  /// A FIFO clocked by now (tests pass their own clock).
  explicit FifoClock(NowFn now = &monotonic_ns) : now_(now) {}

  /// Sets the output rate and FIFO depth (non-RT, before start()).
  void configure(double sample_rate_hz, std::uint32_t fifo_samples);
  /// Empties the FIFO and zeroes the counters; the clock starts with the next commit().
  void start() noexcept;

  /// The time to pass to fits() and commit(), so that both judge the same instant.
  std::int64_t now() const noexcept { return now_(); }
  /// Samples queued at time t (0 before the first commit, and once the FIFO ran dry).
  std::uint32_t queued_at(std::int64_t t) const noexcept;
  /// Samples queued now.
  std::uint32_t queued() const noexcept { return queued_at(now()); }
  /// True when n more samples fit the FIFO at time t.
  bool fits(std::size_t n, std::int64_t t) const noexcept;
  /// Adds n samples written at time t; true when the FIFO had run dry before them (underrun).
  bool commit(std::size_t n, std::int64_t t) noexcept;

  /// Samples the DAC lacked, summed over all underruns since start().
  std::uint64_t underrun_samples() const noexcept {
    return underrun_.load(std::memory_order_relaxed);
  }
  /// Samples written since start(), the DAC's skipped (underrun) slots included.
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  std::uint32_t fifo_samples() const noexcept { return fifo_; }  ///< the FIFO depth

 private:
  std::uint64_t due(std::int64_t t) const noexcept;  // samples output by t

  NowFn now_;
  double rate_per_ns_ = 0.0;
  std::uint32_t fifo_ = 0;
  std::atomic<bool> started_{false};
  std::atomic<std::int64_t> t0_{0};
  std::atomic<std::uint64_t> written_{0}, underrun_{0};
};

}  // namespace spmscan
