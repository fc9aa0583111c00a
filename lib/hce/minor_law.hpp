// minor_law.hpp: the minor-loop laws of the HCE — how a minor loop's split follows from its span.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hce/memory.hpp"
#include "model/result.hpp"

namespace spmscan {

/// How a minor loop's branch follows from the limit cycle.
enum class MinorLoopLaw : std::uint8_t {
  /// The limit cycle scaled to the turning points (1995 Fig. 2, eq. 6; a* = a·bx*/bx): the
  /// minor loops of a PZT scanner, whose hysteresis shrinks with the amplitude.
  kScaled = 0,
  /// The limit-cycle branch of the same direction translated, unscaled, so that it starts at the
  /// turning point (Masing's rule): the congruent minor loops of a backlash (play) dominated
  /// scanner, whose dead band keeps its width at every amplitude.
  kCongruent = 1,
  /// The scaled branch with the split ratio a*/a of a closed minor loop (between two turning
  /// points) read from a MinorSplitTable against its relative amplitude bx*/bx, and that of a
  /// first-order reversal curve (from a turning point to the saturation point) as kScaled's
  /// (bx*/bx)^p: thin small loops and near-full loops each as measured.
  kTable = 2,
};

/// The range of the scaled law's exponent p (a* = a·(bx*/bx)^p) — the one home of the bound.
inline constexpr double kMinSplitExponent = 0.5, kMaxSplitExponent = 4.0;

/// An interpolated monotone table of the split ratio q = a*/a against the relative amplitude
/// r = bx*/bx of a minor loop. Piecewise linear between the knots (which keeps the knots'
/// monotony: q never decreases with r), proportional to r below the first knot (the 1995 scaling
/// of the smallest loops), and linear up to the limit cycle (r = 1, q = 1) after the last.
/// Fixed size: an HceOptions holding it stays trivially copyable for the RT thread.
struct MinorSplitTable {
  static constexpr int kMaxKnots = 8;            ///< knots held at most
  static constexpr double kMinAmplitude = 1e-3;  ///< lowest knot amplitude r
  int knots = 0;                                 ///< knots in use, 1 … kMaxKnots
  std::array<double, kMaxKnots> amplitude{};     ///< r_k, strictly increasing in [1e-3, 1]
  std::array<double, kMaxKnots> ratio{};         ///< q_k, non-decreasing, r_k^4 ≤ q_k ≤ r_k^0.5

  /// The split ratio q(r) for 0 ≤ r ≤ 1 (the table must be valid).
  double at(double r) const;
  /// The bounds of q_k at amplitude r: those of the scaled law's exponent range.
  static double min_ratio(double r);
  static double max_ratio(double r);

  friend bool operator==(const MinorSplitTable&, const MinorSplitTable&) = default;
};

/// Options of the HCE of one axis.
struct HceOptions {
  /// p of the minor-loop split a* = a·(bx*/bx)^p. p = 1 is the 1995 rule (the limit cycle scaled
  /// to the turning points, 1995 Fig. 2); p > 1 makes small loops thinner than that, as real PZT
  /// (and the simulated piezo) shows — identify it from one minor loop. 0.5 … 4.
  double minor_split_exponent = 1.0;
  /// The minor-loop law; minor_split_exponent applies to kScaled (every minor branch) and to
  /// kTable (its first-order reversal curves), split_table to kTable's closed minor loops.
  MinorLoopLaw minor_loops = MinorLoopLaw::kScaled;
  /// The table of kTable (fit_minor_law identifies it).
  MinorSplitTable split_table{};

  /// The range of minor_split_exponent check_options() accepts.
  static constexpr double kMinSplitExponent = spmscan::kMinSplitExponent;
  static constexpr double kMaxSplitExponent = spmscan::kMaxSplitExponent;

  friend bool operator==(const HceOptions&, const HceOptions&) = default;
};

/// Refuses options outside their ranges, naming the field bare ("minor_split_exponent",
/// "split_table.ratio[2]").
Result<bool> check_options(const HceOptions& options);
/// Refuses a table whose knots are out of order or whose ratios leave their bounds, naming the
/// member under `path`: "split_table.ratio[2]", or with json_pointer "<path>/ratio/2".
Result<bool> check_table(const MinorSplitTable& t, const std::string& path = "split_table",
                         bool json_pointer = false);

namespace detail {

/// Affine map of the current branch onto the major one: s = s_off + s_gain·y and
/// x = x_off + kx·X(s, dir, w), refreshed whenever the memory's branch changes.
struct HceBranchMap {
  double dir = 1, s_gain = 0, s_off = 0, kx = 1, x_off = 0, w = 1;
};

/// The limit cycle the branch maps are made from: the unit drives at its saturation points and
/// its half-height by.
struct LimitCycleEnds {
  double x_unit_lo, x_unit_hi, by;
};

/// The map of branch b under the law of `options` (the one home of the laws, shared by the HCE
/// and the forward model). Called at reversals only.
HceBranchMap minor_branch_map(const MemoryBranch& b, const HceOptions& options,
                              const LimitCycleEnds& ends);

}  // namespace detail
}  // namespace spmscan
