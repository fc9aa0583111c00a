// memory.hpp: minor-loop memory — a stack of turning points with Preisach-style wipe-out.
#pragma once

#include <array>
#include <cstdint>

namespace spmscan {

/// A point where the motion reversed: the drive x and the displacement y at that moment.
struct TurningPoint {
  double x;  ///< drive at the reversal
  double y;  ///< displacement at the reversal
};

/// Turning points kept at most; deeper nesting forgets the innermost loop (counted).
inline constexpr int kMaxTurningPoints = 64;

/// The branch being followed: from the last turning point towards the one it will close on,
/// as the major-loop branch of the same direction scaled to their span (1995 Fig. 2, eq. 6;
/// a* = a·bx*/bx) and shifted (1995:5) so that its saturation points are the turning points.
struct MemoryBranch {
  double dir = 1.0;     ///< +1 ascending, −1 descending
  TurningPoint from{};  ///< where the branch starts
  TurningPoint to{};    ///< where it closes (a turning point, or the saturation point)
  bool major = true;    ///< true when from and to are the saturation points (the limit cycle)
  /// True when the branch runs from a turning point to the saturation point ahead (a
  /// first-order reversal curve: one turning point held).
  bool to_saturation = false;
};

/// The turning-point rule of spmscan's HCE, stated:
/// 1. The memory starts at a saturation point (after the compulsory correction), stack empty.
/// 2. When the target reverses, the last point becomes a turning point and is pushed; the new
///    branch runs from it towards the previous turning point (or the saturation point ahead
///    when there is none).
/// 3. When the motion reaches the point a branch closes on, that minor loop is wiped out: the
///    two turning points of the loop are popped (one, when it was the only one) and the motion
///    continues on the branch that the loop had interrupted.
/// 4. A reversal at (or behind) the point the branch began — the last turning point, or the
///    saturation point — adds no loop of zero span: it erases that turning point, or turns the
///    limit cycle at its saturation point.
/// 5. A reversal at or beyond the saturation point ahead (a clamped target) turns the limit
///    cycle there and keeps no turning point: saturation wipes out all history.
class TurningPointMemory {
 public:
  /// A memory whose limit cycle has the saturation points lower and upper.
  TurningPointMemory(TurningPoint lower, TurningPoint upper) : lower_(lower), upper_(upper) {
    reset(-1.0);
  }

  /// Forget every turning point: the motion is at the saturation point of direction `at`
  /// (−1 lower, +1 upper) and its next move is towards the other one.
  void reset(double at);

  /// Follows the motion to displacement y, where the previous sample was the drive x_prev at
  /// y_prev (the memory keeps y_prev itself; x_prev is asked for only at a reversal, through
  /// the callable). Returns the branch that y lies on.
  template <class DriveOfPrevious>
  const MemoryBranch& follow(double y, DriveOfPrevious&& x_prev) {
    const double dy = y - y_prev_;
    if ((dy > 0.0 && branch_.dir < 0.0) || (dy < 0.0 && branch_.dir > 0.0)) {
      reverse({x_prev(), y_prev_});
    }
    while (branch_.dir * (y - branch_.to.y) >= 0.0 && depth_ > 0)
      wipe_out();
    y_prev_ = y;
    return branch_;
  }

  const MemoryBranch& branch() const { return branch_; }  ///< the branch being followed
  int depth() const { return depth_; }                    ///< turning points held
  std::uint64_t forgotten() const { return forgotten_; }  ///< loops dropped when the stack was full
  double y_prev() const { return y_prev_; }               ///< the last displacement followed
  std::uint64_t version() const { return version_; }      ///< changes whenever the branch does
  /// The turning point i (0 = the oldest) of the depth() held.
  const TurningPoint& turning_point(int i) const { return stack_[static_cast<std::size_t>(i)]; }

 private:
  void reverse(TurningPoint at);
  void wipe_out();
  void rebuild_branch();

  TurningPoint lower_, upper_;
  std::array<TurningPoint, kMaxTurningPoints> stack_{};
  int depth_ = 0;
  std::uint64_t forgotten_ = 0;
  double y_prev_ = 0.0;
  std::uint64_t version_ = 0;
  MemoryBranch branch_{};
};

}  // namespace spmscan
