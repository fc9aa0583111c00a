// calib_sequence.hpp: the identification drive sequences of a calibration run, as pure data.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/result.hpp"

namespace spmscan {

/// What a segment of a calibration sequence is for.
enum class CalibSegmentKind : std::uint8_t {
  kMove,           ///< a ramp at the slew limit between segments (fitted by nothing)
  kSettle,         ///< a rest or a major cycle run to settle the memory (not fitted)
  kMajorLoop,      ///< one recorded cycle of the slow major loop (fit_loop)
  kMinorLoop,      ///< the decaying triangle from the lower saturation point (minor-loop law)
  kReversalCurve,  ///< a first-order reversal curve: saturation → reversal point → saturation
  kHold,           ///< a held drive after a step (fit_creep)
  /// closed minor loops about a centre, from the lower saturation point up the ascending branch
  /// and cycled, the way a window scan runs (minor-loop law)
  kCentredLoop,
};

/// Name of a segment kind: "move", "settle", "major_loop", "minor_loop", "reversal_curve", "hold",
/// "centred_loop".
const char* calib_segment_kind_name(CalibSegmentKind k);

/// Samples [begin, end) of the sequence, what they are, and the n-th of their kind.
struct CalibSegment {
  CalibSegmentKind kind = CalibSegmentKind::kMove;
  int index = 0;          ///< 0, 1, … among the segments of this kind
  std::size_t begin = 0;  ///< first sample
  std::size_t end = 0;    ///< one past the last sample
  int start_at = 0;       ///< the saturation point it starts at: −1 lower, +1 upper, 0 neither
};

/// The drive's limits: every sample within ±max_volts, every step within slew_v_per_s.
struct CalibLimits {
  double max_volts = 300.0;         ///< |drive| ≤ this; 1e-3 … 1e4 V (the saturation drive)
  double slew_v_per_s = 3e4;        ///< |Δdrive| ≤ this / sample rate; 1e-3 … 1e9 V/s
  double sample_rate_hz = 10000.0;  ///< samples per second; 10 … 1e7 Hz
};

/// The shape of a calibration sequence (drives as fractions of max_volts).
struct CalibSequenceOptions {
  double start_volts = 0.0;   ///< where the drive is when the sequence starts; |·| ≤ max_volts
  double major_hz = 1.0;      ///< major loop frequency (lowered to keep within the slew); > 0
  int settle_cycles = 2;      ///< major cycles run before the recorded ones; 0 … 100
  int recorded_cycles = 2;    ///< major cycles recorded; 1 … 100
  int minor_turns = 6;        ///< turning points of the decaying triangle; 2 … 50
  double minor_decay = 0.75;  ///< ratio of successive amplitudes of the triangle; 0.1 … 0.95
  std::vector<double> reversal_points{0.5, 0.0, -0.5};  ///< FORC reversal points, each in (−1, 1)
  /// Centres of the closed minor loops (kCentredLoop); |centre| + the largest amplitude ≤ 1.
  std::vector<double> loop_centres{-0.5, 0.0, 0.5};
  std::vector<double> loop_amplitudes{0.1, 0.25};  ///< their half-spans, each 0.01 … 1 (of max)
  int loop_cycles = 2;                             ///< closed cycles of each; 1 … 20
  std::vector<double> hold_levels{0.6, -0.4, 0.2, -0.8, 0.4, 0.0};  ///< step targets, in [−1, 1]
  double hold_s = 3.0;  ///< length of each hold; 0.01 … 1e4 s
  double rest_s = 0.5;  ///< rest at the lower saturation point before the loop; 0 … 1e4 s
};

/// A calibration sequence: the drive at every sample and what each run of samples is.
struct CalibSequence {
  double sample_rate_hz = 0.0;
  double major_hz = 0.0;               ///< the major loop frequency used (after the slew limit)
  std::vector<double> drive;           ///< volts, one per sample
  std::vector<CalibSegment> segments;  ///< contiguous, covering every sample, in time order
  double duration_s = 0.0;             ///< drive.size() / sample_rate_hz

  /// The segments of one kind, in order.
  std::vector<CalibSegment> of_kind(CalibSegmentKind k) const;
};

/// The identification sequence within the limits: from start_volts a ramp to the lower
/// saturation point and a rest there; the slow major loop (−max·cos, settle_cycles then
/// recorded_cycles); the decaying triangle from the lower saturation point (turns at
/// ±max·decay^k about 0); first-order reversal curves from both saturation points; for every
/// centre and amplitude, from the lower saturation point up to centre + amplitude and
/// loop_cycles cycles down to centre − amplitude and back (at the triangle's speed); a ramp to
/// 0 V, a hold there and then steps to each hold level, each held hold_s. Every move between
/// segments is a ramp at the slew limit; no sample changes by more than slew/rate or leaves
/// ±max_volts. Errors name the field ("limits.max_volts", "options.hold_levels[2]", …).
Result<CalibSequence> calib_sequence(const CalibLimits& limits,
                                     const CalibSequenceOptions& options = {});

}  // namespace spmscan
