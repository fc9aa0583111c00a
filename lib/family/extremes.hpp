// extremes.hpp: saturation points found numerically, for loops without a closed form for them.
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// Samples per period when searching a curve's extremes.
inline constexpr int kExtremeSamples = 8192;

/// The saturation points of c by search: over one period from branch_start(kAscending), the
/// first α where y reaches its highest value (within 1e-12 of the y range), then the first α
/// after it where y reaches its lowest. Candidates are kExtremeSamples samples plus the corners;
/// a smooth extreme is then refined by golden-section search between its neighbours.
SaturationPoints saturation_by_search(const FamilyCurve& c);

}  // namespace spmscan
