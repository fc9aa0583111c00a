// branch_table.hpp: a loop's two branches tabulated as drive over output, for the HCE of loops
// without a closed-form inverse (piecewise-linear, hybrid, sums).
#pragma once

#include <array>

#include "family/family.hpp"
#include "model/result.hpp"

namespace spmscan {

/// Cells of the uniform grid in s ∈ [−1, 1] a branch is tabulated on.
inline constexpr int kBranchCells = 256;

/// X_asc(s), X_desc(s) of a loop for s = (y − y0)/by ∈ [−1, 1] between its saturation levels,
/// in fixed-size inline storage (no heap: the daemon copies HceAxis values into its RT thread).
///
/// What is tabulated: on each branch (from the lower to the upper saturation point ascending,
/// back descending) the stretch from where the output leaves one saturation level to where it
/// first reaches the other; the range is the one both branches span. Plateaus and whiskers at a
/// branch's ends are dropped: a backlash's output stands while the drive crosses the dead band,
/// so its ascending branch begins at the dead band's far side, and at a reversal the drive jumps
/// the dead band (HceAxis scales that jump with the minor loop; the engine's slew stage limits
/// the step the driver sees). Inside, y must move strictly, so that each output has one drive
/// (x may fold back, as a Classical loop's does past its split point — the closed form inverts
/// those too); refused, naming α, x, y: a vertical segment or a jump of y (a relay: no drive
/// holds the output in between), a horizontal segment or a jump of x (the output stands while
/// the drive moves), y folding back (not one-to-one).
///
/// Each cell holds a straight piece, or two when a corner of the loop lies inside it, so a
/// piecewise-linear loop is reproduced to rounding; curved parts carry the linear-interpolation
/// error measured by max_error(). Lookup: one multiply, one compare, one multiply-add.
class BranchTable {
 public:
  /// Tabulates c's branches; fails (field "family") for a loop that is not one-to-one.
  static Result<BranchTable> make(const FamilyCurve& c);
  /// An empty table (every drive 0, output range [−1, 1]); make() builds real ones.
  BranchTable() = default;

  /// Drive on the ascending branch at s ∈ [−1, 1] (callers clamp).
  double ascending(double s) const { return lookup(asc_, s); }
  /// Drive on the descending branch at s ∈ [−1, 1] (callers clamp).
  double descending(double s) const { return lookup(desc_, s); }

  double y_min() const { return y_min_; }  ///< output at s = −1 (the lower saturation level)
  double y_max() const { return y_max_; }  ///< output at s = +1 (the upper saturation level)
  /// Largest |table − exact| in x units, measured at three points of every cell and at every
  /// corner level; linear interpolation between them can exceed it only by second-order terms.
  double max_error() const { return max_error_; }
  /// Corners of the loop placed exactly inside a cell (those sharing a cell with a larger one
  /// are interpolated and counted in max_error()).
  int kinks() const { return kinks_; }

 private:
  // x = lo_c + lo_k·f for f < knee, else hi_c + hi_k·f, with f ∈ [0, 1] the place in the cell.
  struct Cell {
    double knee = 1.0, lo_c = 0, lo_k = 0, hi_c = 0, hi_k = 0;
  };
  using Cells = std::array<Cell, kBranchCells>;

  static double lookup(const Cells& t, double s) {
    const double u = (s + 1.0) * (0.5 * kBranchCells);
    int i = static_cast<int>(u);
    i = i < 0 ? 0 : (i > kBranchCells - 1 ? kBranchCells - 1 : i);
    const double f = u - i;
    const Cell& c = t[static_cast<std::size_t>(i)];
    return f < c.knee ? c.lo_c + c.lo_k * f : c.hi_c + c.hi_k * f;
  }

  friend class BranchTableBuilder;

  Cells asc_{}, desc_{};
  double y_min_ = -1, y_max_ = 1, max_error_ = 0;
  int kinks_ = 0;
};

}  // namespace spmscan
