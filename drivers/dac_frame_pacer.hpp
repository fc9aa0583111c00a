// dac_frame_pacer.hpp: paces a DAC driver's I/O thread so that sample k goes out at its time
// (t0 + k / rate), not in bursts of a queue batch; it never skips a sample.
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

namespace spmscan {

/// Anchored at the first sample it sees; a sample that is due waits, one that is late goes
/// out at once; after a gap longer than kRestart (an underrun) it re-anchors, as a DAC FIFO
/// restarts from the block after an underrun, instead of bursting to catch up; so does a
/// sample due more than kMaxAhead ahead.
class FramePacer {
 public:
  static constexpr std::chrono::microseconds kSlack{100};  ///< ahead by less: output now
  static constexpr std::chrono::milliseconds kRestart{5};  ///< behind by more: re-anchor
  /// Ahead by more than any lead the engine keeps (an index that jumped): re-anchor, never
  /// sleep that long (deactivate drains the queue through the pacer).
  static constexpr std::chrono::milliseconds kMaxAhead{500};

  FramePacer(double rate_hz, bool enabled) : rate_hz_(rate_hz), enabled_(enabled) {}

  /// Blocks until sample is due (I/O thread).
  void wait_for(std::uint64_t sample) {
    if (!enabled_) return;
    using clock = std::chrono::steady_clock;
    const clock::time_point now = clock::now();
    if (!anchored_) anchor(sample, now);
    auto due = t0_ + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(
                         static_cast<double>(sample - s0_) / rate_hz_));
    if (now - due > kRestart || due - now > kMaxAhead) {
      anchor(sample, now);
      due = now;
    }
    if (due - now > kSlack) std::this_thread::sleep_until(due);
  }

 private:
  void anchor(std::uint64_t sample, std::chrono::steady_clock::time_point now) {
    s0_ = sample;
    t0_ = now;
    anchored_ = true;
  }

  double rate_hz_;
  bool enabled_;
  bool anchored_ = false;
  std::uint64_t s0_ = 0;
  std::chrono::steady_clock::time_point t0_{};
};

}  // namespace spmscan
