// play_stage.hpp: the RT side of a play — the ramp from where the outputs are to the first sample,
// the drive sample by sample, the hold for the last sensor rows — and the sensor capture.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/play.hpp"

namespace spmscan::engine {

/// One play at a time. Every member is allocation-free, lock-free and non-throwing (RT thread);
/// the buffer is only borrowed: finish() is the last access, and the owner frees it after that.
class PlayStage {
 public:
  /// Takes the buffer (outcome running). `max_hold` bounds the samples held after the last one
  /// while sensor rows are missing (the driver's input latency plus the samples in flight).
  void begin(PlayBuffer* p, std::uint64_t max_hold) noexcept;
  /// The RT thread refused a play it was sent (a fault, or a state that changed since the API
  /// thread's check): its outcome becomes kFault (fault) or kStopped and it is let go at once.
  static void refuse(PlayBuffer* p, bool fault) noexcept;
  bool active() const noexcept { return buf_ != nullptr; }  ///< a play is being rendered

  /// n X/Y samples from `from` (the outputs where the last block left them), engine sample
  /// `first` onwards: towards the first sample by at most step[i] per sample (the slew rule;
  /// the sample that arrives is the first sample), then the drive, then the last sample held.
  void fill(std::size_t n, std::uint64_t first, std::array<double, 2> from,
            std::array<double, 2> step, double* x, double* y) noexcept;
  /// Input rows (tag per row, `inputs` values per row): the sensor values of the rows tagged
  /// within the drive go to sensor_x/y_nm[tag − first sample].
  void capture(std::span<const std::uint64_t> tags, std::span<const double> values,
               std::size_t inputs, int sensor_x, int sensor_y) noexcept;
  /// Every sample output and the row of the last one captured, or held max_hold samples.
  bool finished() const noexcept;
  /// Ends the play with outcome o (release) and lets go of the buffer.
  void finish(PlayOutcome o) noexcept;

  std::uint64_t played() const noexcept { return played_; }      ///< samples rendered
  std::uint64_t total() const noexcept { return total_; }        ///< samples of the play
  std::uint64_t captured() const noexcept { return captured_; }  ///< rows stored
  PlayOutcome outcome() const noexcept { return outcome_; }      ///< the last play's

 private:
  PlayBuffer* buf_ = nullptr;
  bool ramping_ = false;
  std::uint64_t first_ = 0;  // engine sample of the drive's sample 0 (once ramped)
  std::uint64_t played_ = 0, total_ = 0, captured_ = 0, held_ = 0, max_hold_ = 0;
  bool last_row_ = false;  // the row of the last sample arrived
  PlayOutcome outcome_ = PlayOutcome::kPending;
};

}  // namespace spmscan::engine
