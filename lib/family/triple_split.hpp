// triple_split.hpp: the triple loop made by an added vertical split (2020:76–77, Fig. 33).
#pragma once

#include "family/family.hpp"
#include "family/propeller_split.hpp"

namespace spmscan {

/// a_x, b̂x, a_y, b̂y of (2020:77) (m = 1) for split a at α = α_a and saturation (bx, by).
SplitCoefficients triple_split_coefficients(double a, double bx, double by, int n, double alpha_a);

/// "triple_split": (2020:76) with (2020:77); α_a = 0 is the Classical loop, α_a < 0 overlaps.
Result<std::shared_ptr<const FamilyCurve>> make_triple_split(const FamilySpec& spec);

}  // namespace spmscan
