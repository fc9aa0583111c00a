// frame_range.hpp: the range check of a frame — the drive range over the approach and two
// frames from the trajectory's turning points, O(lines), and the full render it stands for.
#pragma once

#include <cstdint>

#include "engine/snapshot.hpp"
#include "model/result.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// A drive range that does not fit the limits, for errors ("X drive reaches 312.4 V, 12.4 V
/// above limits.x.max_V").
struct RangeCheck {
  bool ok = true;
  double min_V[3]{}, max_V[3]{};  ///< compensated drive range per channel over a whole frame
  /// Trajectory samples generated plus HCE evaluations made: the work the check did.
  std::uint64_t work = 0;
};

/// The drive range of a snapshot's frame: the approach from the lower saturation point and two
/// frames (the first from the approach's memory, the second from the first's), with copies of
/// its HCE axes, exactly as frame_range_render() renders them but fed only the samples where a
/// target can turn (Trajectory::visit_key_samples) and the turning points of its memory: the
/// HCE is rate-independent and its memory changes only at reversals, so it holds the same
/// turning points. Drives between those samples are bounded by the branch they lie on,
/// interior extremes included, so the range is that of the render or wider by at most the
/// sampling's step past a branch's peak. Uses the drive in use: compensated when
/// settings.hce_enabled, else linear. The work is O(lines) or O(turns), never O(samples).
RangeCheck frame_range(const Snapshot& s, AxisNm drift_offset);

/// The reference: the approach (512 samples) and two whole frames rendered sample by sample at
/// the trajectory's own rate through the RT thread's stages. O(samples): tests and benchmarks.
RangeCheck frame_range_render(const Snapshot& s, AxisNm drift_offset);

/// frame_range() against s.settings.limits; the error has field "frame", the reached voltage as
/// value, the limits as allowed and the reason "X drive reaches 312.4 V, 12.4 V above
/// limits.x.max_V".
Result<RangeCheck> check_frame_range(const Snapshot& s, AxisNm drift_offset);

}  // namespace spmscan::engine
