// triple_saturation.hpp: the triple loop joined at saturation points (2020:73–75, Figs. 31–32).
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// "triple_saturation": a centre loop (part 0) with an outer loop (part 1) joined at each of its
/// saturation points (2020:73); self_intersecting traces the outer loops backwards.
Result<std::shared_ptr<const FamilyCurve>> make_triple_saturation(const FamilySpec& spec);

}  // namespace spmscan
