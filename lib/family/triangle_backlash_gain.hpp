// triangle_backlash_gain.hpp: backlash with gain on triangle pulses only (2020:46).
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// The "triangle_backlash_gain" loop: x = bx·tri_s α, y = (by − bx·tanγ)·[tri_s(u) − tri_c(u)] +
/// bx·tanγ·tri_s α, u = α − α_a·tanβ/(tanβ − tanγ) + T/8 (2020:46), with γ derived from
/// 2by/bx = tanβ + tanγ. tri_s − tri_c is the trapezoid of D = 3d, so this is (2020:47) at
/// d = T/4. Errors name beta_deg when the whiskers would be negative.
Result<std::shared_ptr<const FamilyCurve>> make_triangle_backlash_gain(const FamilySpec& spec);

}  // namespace spmscan
