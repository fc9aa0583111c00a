// minor_law.hpp: the minor-loop law chosen by the data — scaled (p), congruent or table.
#pragma once

#include <array>
#include <span>

#include "hce/minor_law.hpp"
#include "model/loop_params.hpp"
#include "model/result.hpp"

namespace spmscan {

/// One identification record: the drive the controller commanded and the sensor's reading of
/// each sample, starting at the saturation point start_at (−1 lower, +1 upper).
struct MinorRecord {
  std::span<const double> x;  ///< drive, the loop's x units (V)
  std::span<const double> y;  ///< sensor reading, the loop's y units (nm)
  double start_at = -1.0;     ///< the saturation point the record starts at
  /// A near-full check: loops of nearly the full range (a full-range scan), whose error the
  /// chosen law must keep at p = 1's or better.
  bool near_full = false;
  /// Leading samples driven but not scored: the history before the measured part.
  std::size_t warmup = 0;
};

/// Near-full check records held at most.
inline constexpr int kMaxNearFullRecords = 8;

/// Closed minor loops of at least this relative amplitude bx*/bx are near-full: the table law's
/// fit holds them at the 1995 rule (q = r), since a full-range scan runs on them (r ≈ 0.9) and
/// their thinning does not carry over from records to compensation.
inline constexpr double kNearFullAmplitude = 0.8;

/// The knots of the fitted split table (relative amplitudes r = bx*/bx); the last is held.
inline constexpr int kMinorTableKnots = 6;
inline constexpr double kMinorTableAmplitudes[kMinorTableKnots] = {0.1, 0.2, 0.3, 0.45, 0.6, 0.8};

/// How well one law's forward model reproduces the records: RMS of the predicted minus the
/// sensed displacement over all samples, and over the samples on near-full branches.
struct MinorLawError {
  double rms = 0.0;  ///< y units
  /// RMS over the records that are not near-full checks of the error relative to the branch's
  /// amplitude, (ŷ − y)/max(r, 0.05): every loop size counts alike however few samples a small
  /// loop has — what the fits minimize, y units.
  double rms_relative = 0.0;
  double rms_near = 0.0;  ///< y units, over the near-full records
  std::size_t near = 0;   ///< samples of the near-full records
  /// RMS of each near-full record, in their order (the bound holds for each).
  std::array<double, kMaxNearFullRecords> near_each{};
};

/// What fit_minor_law found: each law's best form and errors, and the one the data chose.
struct MinorLawFit {
  HceOptions chosen;            ///< the law chosen (minor_loops with its p or table)
  double exponent = 1.0;        ///< the scaled law's fitted p
  MinorSplitTable table;        ///< the table law's fitted table (its closed minor loops)
  double table_exponent = 1.0;  ///< the table law's p (its first-order reversal curves)
  MinorLawError scaled_p1;      ///< the 1995 rule, p = 1 (the baseline)
  MinorLawError scaled;         ///< the scaled law at the fitted p
  MinorLawError congruent;      ///< Masing's rule
  MinorLawError tabled;         ///< the table law
};

/// Errors of the forward model of `loop` under `options` on the records.
Result<MinorLawError> minor_law_error(const LoopParams& loop, const HceOptions& options,
                                      std::span<const MinorRecord> records);

/// Identifies the minor-loop law from records of nested minor loops (e.g. minor_law_drive())
/// given the identified limit cycle `loop`: runs the forward model (HceForward, the HCE's laws
/// mirrored) on each record's drive and compares it with the sensor reading, so the noise of
/// the reading makes no false turning points. Fits p of the scaled law (golden section on
/// [0.5, 4]) and the table's ratios (coordinate descent, each ratio within its bounds and its
/// neighbours), and chooses the law of least RMS among those whose near-full error is not
/// worse than p = 1's on any near_full record (p = 1 itself when none is). The table's fit
/// holds that bound itself (a penalty beyond it). Errors name the field ("records[2].y").
Result<MinorLawFit> fit_minor_law(const LoopParams& loop, std::span<const MinorRecord> records);

}  // namespace spmscan
