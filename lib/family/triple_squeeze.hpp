// triple_squeeze.hpp: the triple loop made by squeezing with a negative Δα2 (2020 §II.D.4).
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// "triple_squeeze": a smooth loop with a Δα2 negative enough that its branches overlap (cross
/// twice, Fig. 34); a weaker squeeze is an error naming the Δα2 where overlap begins.
Result<std::shared_ptr<const FamilyCurve>> make_triple_squeeze(const FamilySpec& spec);

}  // namespace spmscan
