// minor_sequence.hpp: the drive of the minor-loop identification — nested loops and FORCs.
#pragma once

#include <vector>

namespace spmscan {

/// The drive that identifies the minor-loop law (fit_minor_law), from the lower saturation drive
/// v_lo, as one record (start_at = −1), straight segments sampled at samples_per_span samples
/// per full sweep v_lo → v_hi:
/// 1. a decaying triangle about the centre: reversals at relative amplitudes 1, 0.85, 0.7, 0.55,
///    0.4, 0.25, 0.15, 0.08 (nested minor loops, each inside the last);
/// 2. first-order reversal curves from the lower saturation point (up to 10 … 85 % and back to
///    v_lo) and from the upper one (down to 90 … 15 % and back to v_hi);
/// 3. minor loops of 50, 25 and 10 % of the range, twice each, about centres at ±30 % of the
///    half-range and ±60 %, each entered from a saturation point.
/// Ends at v_lo. The controller drives it slowly enough that creep stays small (the law is
/// rate-independent).
std::vector<double> minor_law_drive(double v_lo, double v_hi, double samples_per_span);

/// The targets of a near-full check record (MinorRecord::near_full): from y_lo, three cycles
/// between `margin` and 1 − margin of the displacement range y_lo … y_hi (0.05: 5 … 95 %), like
/// a full-range scan; ends at y_lo. Drive them through the HCE of the identified limit cycle
/// (p = 1) and record its drive and the sensor: the check then weighs the loop as a scan does,
/// evenly in displacement.
std::vector<double> near_full_targets(double y_lo, double y_hi, double samples_per_span,
                                      double margin);

}  // namespace spmscan
