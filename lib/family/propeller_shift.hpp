// propeller_shift.hpp: the Propeller squeezed by a zero split and a phase shift (2020:72).
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// "propeller_shift": the smooth loop with a = 0 and Δα2 solved from (2020:72) so that the split
/// at half height (α_d = π/6) is a_d (Fig. 29b).
Result<std::shared_ptr<const FamilyCurve>> make_propeller_shift(const FamilySpec& spec);

}  // namespace spmscan
