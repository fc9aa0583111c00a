// latency_histogram.hpp: a wake-up latency histogram in 1 µs bins up to a few ms — one writer
// (the RT thread) counting with relaxed atomics, any reader copying it at any time.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

namespace spmscan::rt {

/// Bins of 1 µs: bin k counts latencies of k µs (truncated, as cyclictest's -h counts them);
/// later ones are counted as overflow.
inline constexpr int kLatencyRangeUs = 4096;

/// A copy of the histogram.
struct LatencyCounts {
  std::array<std::uint64_t, kLatencyRangeUs> bins{};  ///< bins[k]: latencies of k µs
  std::uint64_t overflow = 0;                         ///< latencies ≥ kLatencyRangeUs µs
  std::uint64_t max_us = 0;                           ///< largest latency seen, µs

  std::uint64_t total() const {
    std::uint64_t t = overflow;
    for (const std::uint64_t c : bins)
      t += c;
    return t;
  }
  /// The q-quantile in µs: the bin where the count reaches q·total (the bin k counts [k, k+1)
  /// µs); max_us when it lies beyond the bins (an upper bound), NaN when nothing was counted.
  double quantile_us(double q) const {
    const std::uint64_t n = total();
    if (n == 0) return NAN;
    const double want = q * static_cast<double>(n);
    double acc = 0;
    for (int k = 0; k < kLatencyRangeUs; ++k) {
      acc += static_cast<double>(bins[static_cast<std::size_t>(k)]);
      if (acc >= want) return k;
    }
    return static_cast<double>(max_us);
  }
};

/// The RT thread records; readers copy. Counts are relaxed atomics: a copy taken while the RT
/// thread records may miss the latest one, never tear a count.
class LatencyHistogram {
 public:
  /// Counts one latency (ns, negative counted as 0). Single writer; wait-free.
  void record(std::int64_t late_ns) {
    const auto us = static_cast<std::uint64_t>(late_ns > 0 ? late_ns / 1000 : 0);
    auto& c = us < static_cast<std::uint64_t>(kLatencyRangeUs) ? bins_[us] : overflow_;
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (us > max_us_.load(std::memory_order_relaxed)) max_us_.store(us, std::memory_order_relaxed);
  }
  /// A copy of every count (any thread).
  LatencyCounts read() const {
    LatencyCounts r;
    for (std::size_t k = 0; k < bins_.size(); ++k)
      r.bins[k] = bins_[k].load(std::memory_order_relaxed);
    r.overflow = overflow_.load(std::memory_order_relaxed);
    r.max_us = max_us_.load(std::memory_order_relaxed);
    return r;
  }

 private:
  std::array<std::atomic<std::uint64_t>, kLatencyRangeUs> bins_{};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::uint64_t> max_us_{0};
};

}  // namespace spmscan::rt
