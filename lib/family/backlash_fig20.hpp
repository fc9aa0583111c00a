// backlash_fig20.hpp: the twelve named loops of Fig. 20 as restrictions of (2020:47).
#pragma once

#include "family/family.hpp"

namespace spmscan {

/// The loops of Fig. 20, in the figure's order (а … к).
enum class Fig20 {
  kBacklashGain,                   ///< (а) Люфт с Усилением, (2020:47) itself
  kBacklashGainNoWhiskers,         ///< (б) parallelogram loop
  kBacklashAttenuation,            ///< (в) γ < 0
  kBacklashAttenuationNoWhiskers,  ///< (г)
  kBacklash,                       ///< (д) γ = 0 (2020:50–51)
  kBacklashNoWhiskers,             ///< (е)
  kRelayGain,                      ///< (ё) β = 90° (2020:52)
  kRelayGainNoWhiskers,            ///< (ж) bx = a
  kRelayAttenuation,               ///< (з)
  kRelayAttenuationNoWhiskers,     ///< (и)
  kRelay,                          ///< (й) Schmitt trigger (2020:53)
  kRelayNoWhiskers,                ///< (к) rectangular loop
};

/// Builds loop L of Fig. 20 from a validated spec of its family: β = 90° for relays, γ = 0
/// without gain, and without whiskers tanβ = by/(bx − a) (or bx = a for a relay; text after
/// (2020:53)); the cross-field errors name the key.
Result<std::shared_ptr<const FamilyCurve>> make_fig20(Fig20 loop, const FamilySpec& spec);

/// make_fig20 for a fixed loop, as a registry factory.
template <Fig20 L>
Result<std::shared_ptr<const FamilyCurve>> make_fig20_family(const FamilySpec& spec) {
  return make_fig20(L, spec);
}

}  // namespace spmscan
