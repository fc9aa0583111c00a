// memory.cpp: push, wipe-out and the branch between the last two turning points.
#include "hce/memory.hpp"

#include <cmath>

namespace spmscan {

void TurningPointMemory::reset(double at) {
  depth_ = 0;
  branch_.dir = at > 0.0 ? -1.0 : 1.0;
  y_prev_ = at > 0.0 ? upper_.y : lower_.y;
  rebuild_branch();
}

void TurningPointMemory::reverse(TurningPoint at) {
  // Rule 4: reversing where the branch began closes nothing and opens nothing — at the last
  // turning point it erases it; at a saturation point the limit cycle simply turns.
  const double eps = 1e-12 * (upper_.y - lower_.y);
  if (branch_.dir * (at.y - branch_.from.y) <= eps) {
    if (depth_ > 0) --depth_;
  } else if (depth_ == 0 && branch_.dir * (at.y - branch_.to.y) >= -eps) {
    // Reversal at (or clamped beyond) the saturation point ahead: the limit cycle turns there
    // and nothing is remembered — the scanner itself forgets its history at saturation.
  } else {
    if (depth_ == kMaxTurningPoints) {  // forget the innermost loop, keep the outer history
      depth_ -= 2;
      ++forgotten_;
    }
    stack_[static_cast<std::size_t>(depth_++)] = at;
  }
  branch_.dir = -branch_.dir;
  rebuild_branch();
}

void TurningPointMemory::wipe_out() {
  depth_ -= depth_ >= 2 ? 2 : 1;  // rule 3
  rebuild_branch();
}

void TurningPointMemory::rebuild_branch() {
  const TurningPoint& sat_ahead = branch_.dir > 0.0 ? upper_ : lower_;
  const TurningPoint& sat_behind = branch_.dir > 0.0 ? lower_ : upper_;
  branch_.from = depth_ > 0 ? stack_[static_cast<std::size_t>(depth_ - 1)] : sat_behind;
  branch_.to = depth_ > 1 ? stack_[static_cast<std::size_t>(depth_ - 2)] : sat_ahead;
  branch_.major = depth_ == 0;
  branch_.to_saturation = depth_ == 1;
  ++version_;
}

}  // namespace spmscan
