// minor_split.hpp: identification of the minor-loop split exponent p (a* = a·(bx*/bx)^p).
#pragma once

#include <span>

#include "model/loop_params.hpp"
#include "model/result.hpp"

namespace spmscan {

/// What the identification of p found.
struct MinorSplitFit {
  double exponent;      ///< p of HceOptions::minor_split_exponent, in [0.5, 4]
  double rms_drive;     ///< RMS of the rule's drive minus the measured drive at p, x units
  double rms_drive_p1;  ///< the same for the 1995 rule (p = 1), measured in the same run
};

/// p of a* = a·(bx*/bx)^p that makes the HCE's minor-loop rule reproduce a measured record:
/// the HCE of `loop` (the identified limit cycle) is fed the measured displacement y in time
/// order, its drive compared with the measured drive x, and p chosen by golden-section search
/// on [0.5, 4] for the least RMS difference. The record must start at the saturation point
/// `start_at` (−1 lower, +1 upper) — e.g. the bottom of a major cycle — and should hold minor
/// loops (a drive of smaller amplitude than the limit cycle's). Errors name the field.
Result<MinorSplitFit> fit_minor_split_exponent(const LoopParams& loop, std::span<const double> x,
                                               std::span<const double> y, double start_at = -1.0);

}  // namespace spmscan
