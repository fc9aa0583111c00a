// shifted.hpp: the shifted loop as a sum of two (2020:47) loops (2020:58–61, Figs. 24–25, 30, 35).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "family/family.hpp"

namespace spmscan {

/// The geometry of a shifted loop as the user gives it (angles in radians). The ascending branch
/// runs up the lower whisker, up a first side, along the shifted segment (slope γ, width w; the
/// point a_h on it is (a_h, h), its middle), up a second side and along the upper whisker to
/// (bx, by); the descending branch is its image under (x, y) → (−x, −y).
struct ShiftedGeometry {
  double w;      ///< width of the shifted segment
  double h;      ///< height of the point a_h, the middle of the shifted segment
  double beta;   ///< slope β of the sides of the sum, rad
  double gamma;  ///< slope γ of the whiskers and the shifted segment, rad
  double bx;     ///< saturation point, x
  double by;     ///< saturation point, y
  double a_h;    ///< x of the middle a_h of the shifted segment
};

/// The two (2020:47) loops a shifted loop is the sum of: b1x = b2x = bx/2, γ1 = γ2 = γ, β2 = β1,
/// b2y = by − b1y.
struct ShiftedSolution {
  double a;      ///< split of the sum (2020:58)
  double a1;     ///< split of loop 1 (2020:59)
  double a2;     ///< split of loop 2, solved from (2020:60)
  double b1y;    ///< saturation y of loop 1, solved from (2020:60)
  double beta1;  ///< slope β1 = β2 of the two loops, rad, solved from (2020:60)
};

/// The α of the points of (2020:60) on the sum of the loops of s: d1, where loop 1 reaches its
/// upper base (left end of the shifted segment); e2 − T/2, where loop 2 leaves its lower base
/// (right end); d2, where loop 2 reaches its upper base (top of the second side); a_h.
struct ShiftedPoints {
  double d1;      ///< α_d1
  double e2_low;  ///< α_e2 − T/2
  double d2;      ///< α_d2
  double a_h;     ///< α_ah = a_h·T/(4bx)
};

/// The points of (2020:60) for geometry g and loops s.
ShiftedPoints shifted_points(const ShiftedGeometry& g, const ShiftedSolution& s);

/// The "backlash_gain" spec of loop i (1 or 2) of s.
FamilySpec shifted_part(const ShiftedGeometry& g, const ShiftedSolution& s, int i);

/// a by (2020:58), a1 by (2020:59), and a2, b1y, β1 by Eigen's hybrid solver on (2020:60),
/// started from their values when the two sides do not overlap (tanβ1 = 2tanβ − tanγ). Errors
/// name `field` (the key the family lets the user set for the width).
Result<ShiftedSolution> solve_shifted(const ShiftedGeometry& g, const std::string& field = "w");

/// The left-hand sides of (2020:60) minus their right-hand sides (w, h, tanβ) for s.
Result<std::array<double, 3>> shifted_residuals(const ShiftedGeometry& g, const ShiftedSolution& s);

/// "shifted": the user's geometry (2020:58–60, Fig. 24).
Result<std::shared_ptr<const FamilyCurve>> make_shifted(const FamilySpec& spec);
/// "three_level": a < 0, w by (2020:61), a_h = h/tanβ (Fig. 25): shared sides, a middle loop.
Result<std::shared_ptr<const FamilyCurve>> make_three_level(const FamilySpec& spec);
/// "double_shifted": a = 0, with a bridge of height h or without (h = w·tanγ/2) (Fig. 30).
Result<std::shared_ptr<const FamilyCurve>> make_double_shifted(const FamilySpec& spec);
/// "triple_shifted": a < 0, w beyond (2020:61) and h > 0: outer loops open on the sides of a
/// clockwise middle loop and cross it (Fig. 35).
Result<std::shared_ptr<const FamilyCurve>> make_triple_shifted(const FamilySpec& spec);

}  // namespace spmscan
