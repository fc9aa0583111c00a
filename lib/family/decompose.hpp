// decompose.hpp: piecewise-linear loops split into, or built from, two loops of (47) (Figs. 21–22).
#pragma once

#include <array>

#include "family/family.hpp"

namespace spmscan {

/// Fig. 21: the two loops of the same family whose sum (family "sum") is `loop` pointwise, split
/// at a1 (0 < a1 < a): a1 with b1x = a1·bx/a, b1y = a1·by/a and the same β, γ; then
/// a2 = a − a1, b2x = bx − b1x, b2y = by − b1y. Every loop of Fig. 20 splits so, as (47) is
/// homogeneous in (a, bx, by); for backlash the printed tanβ_i = T·b_iy/((T − 2d)·b_ix) then
/// gives β_i = β. Errors name "a1" or the family.
Result<std::array<FamilySpec, 2>> decompose(const FamilySpec& loop, double a1);

/// Fig. 21 for the loops whose b1y the paper leaves free — backlash (β_i from
/// tanβ_i = T·b_iy/((T − 2d)·b_ix), so that both parts keep d of (2020:51)), relay_gain,
/// relay_attenuation and relay (b_iy only moves the jump's share): b1x = a1·bx/a, b1y given
/// (0 < b1y < by), the rest to the second loop. Errors name "a1", "b1y" or the family.
Result<std::array<FamilySpec, 2>> decompose(const FamilySpec& loop, double a1, double b1y);

/// Fig. 22а, б: Backlash-Backlash-Backlash with gain (from backlash_gain, backlash_attenuation:
/// two backlash_gain loops) or without (from backlash: two backlash loops): b1x = bx/p,
/// b1y = by/p, β1 = β2 = β, γ1 = γ2 = γ, a2 = a − a1, b2x = bx − b1x, b2y = by − b1y (the
/// paper draws p = 2.4). The sum keeps (±bx, ±by); it has three sides of rise unless
/// a1 = a/p (then it is `loop`, Fig. 21). Errors name "a1", "p" or the part's key.
Result<std::array<FamilySpec, 2>> backlash_backlash_backlash(const FamilySpec& loop, double a1,
                                                             double p);

}  // namespace spmscan
