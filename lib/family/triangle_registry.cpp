// triangle_registry.cpp: the registry entries of the triangle families (2020:40–56, Figs. 19–23).
#include <array>

#include "family/backlash_fig20.hpp"
#include "family/family.hpp"
#include "family/threshold.hpp"
#include "family/triangle.hpp"
#include "family/triangle_backlash_gain.hpp"
#include "family/triangle_inverse.hpp"
#include "family/triangle_rotation.hpp"

namespace spmscan {

namespace {

constexpr auto kR = ParamKind::kReal;

constexpr FamilyParam kA{"a", 0.2, 0.0, 1e12, kR, "split point a (coercivity)"};
// Relays without whiskers have bx = a, so a is their input amplitude and must be > 0.
constexpr FamilyParam kAPositive{"a", 0.2, 0.0, 1e12, kR, "split point a = bx", true};
constexpr FamilyParam kBx{"bx", 0.6, 0.0, 1e12, kR, "saturation point, x", true};
constexpr FamilyParam kBy{"by", 0.8, 0.0, 1e12, kR, "saturation point, y", true};
constexpr FamilyParam kD1{"dalpha1_rad", 0, -10, 10, kR, "phase shift Δα1"};
constexpr FamilyParam kD2{"dalpha2_rad", 0, -10, 10, kR, "phase shift Δα2"};
constexpr FamilyParam kD3{"dalpha3_rad", 0, -10, 10, kR, "phase shift Δα3"};
// β up to 90° (the relay) for the universal forms (47), (54); below 90° for the backlash loops.
constexpr FamilyParam kBetaTo90{"beta_deg", 75, 0, 90, kR, "slope β through the split, 90° relay",
                                true};
constexpr FamilyParam kBeta{"beta_deg", 75,  0, 90, kR, "slope β through the split point",
                            true,       true};
constexpr FamilyParam kGamma{"gamma_deg",
                             20,
                             -90,
                             90,
                             kR,
                             "whisker slope γ: > 0 gain, < 0 "
                             "attenuation",
                             true,
                             true};
constexpr FamilyParam kGain{"gamma_deg", 20, 0, 90, kR, "gain γ (усиление)", true, true};
constexpr FamilyParam kAttenuation{"gamma_deg", -20, -90, 0, kR, "attenuation γ < 0 (ослабление)",
                                   true,        true};

constexpr std::array kTriangleParams{
    kA,
    kBx,
    kBy,
    FamilyParam{"m", 1, 1, 99, ParamKind::kOddInteger, "curvature power m"},
    FamilyParam{"n", 1, 1, 99, ParamKind::kInteger, "type power n: 1 Leaf, even Crescent"},
    kD1,
    kD2,
    kD3};
constexpr std::array kRotationParams{kA, kBx, kBy, kGamma};
constexpr std::array kInverseParams{kA, kBx, kBy, kD1, kD2, kD3};
constexpr std::array kTriangleBacklashParams{
    kA, kBx, kBy,
    FamilyParam{"beta_deg", 65, 0, 90, kR, "slope β; γ from 2by/bx = tanβ + tanγ", true, true}};
constexpr std::array kUniversalParams{kA, kBx, kBy, kBetaTo90, kGamma};
constexpr std::array kGainNoWhiskersParams{kA, kBx, kBy, kGain};
constexpr std::array kAttenuationParams{kA, kBx, kBy, kBeta, kAttenuation};
constexpr std::array kAttenuationNoWhiskersParams{kA, kBx, kBy, kAttenuation};
constexpr std::array kBacklashParams{kA, kBx, kBy, kBeta};
constexpr std::array kNoWhiskersParams{kA, kBx, kBy};
constexpr std::array kRelayGainParams{kA, kBx, kBy, kGain};
constexpr std::array kRelayGainNoWhiskersParams{kAPositive, kBy, kGain};
constexpr std::array kRelayAttenuationParams{kA, kBx, kBy, kAttenuation};
constexpr std::array kRelayAttenuationNoWhiskersParams{kAPositive, kBy, kAttenuation};
constexpr std::array kRelayParams{kA, kBx, kBy};
constexpr std::array kRelayNoWhiskersParams{kAPositive, kBy};

constexpr std::array kTriangle{
    FamilyInfo{"triangle", "loop on triangle pulses: Leaf (m = n = 1), two-segment loop",
               "2020:40–41", "Fig. 19a", kTriangleParams, 0, 0, &TriangleFamily::make},
    FamilyInfo{"triangle_rotation", "parallelogram loop with gain by rotation", "2020:42",
               "Fig. 20б, г, е, ж, и, к", kRotationParams, 0, 0, &TriangleRotationFamily::make},
    FamilyInfo{"triangle_inverse", "Leaf on triangle pulses by the inverse equations", "2020:43–45",
               "Fig. 19б", kInverseParams, 0, 0, &TriangleInverseFamily::make},
    FamilyInfo{"triangle_backlash_gain", "backlash with gain on triangle pulses (Люфт с Усилением)",
               "2020:46", "Fig. 20а–е", kTriangleBacklashParams, 0, 0,
               &make_triangle_backlash_gain},
    FamilyInfo{"backlash_gain", "backlash with gain (Люфт с Усилением), the universal form",
               "2020:47–49", "Fig. 20а", kUniversalParams, 0, 0,
               &make_fig20_family<Fig20::kBacklashGain>},
    FamilyInfo{"backlash_gain_no_whiskers",
               "backlash with gain without whiskers (Люфт с Усилением без Усов), parallelogram",
               "2020:47", "Fig. 20б", kGainNoWhiskersParams, 0, 0,
               &make_fig20_family<Fig20::kBacklashGainNoWhiskers>},
    FamilyInfo{"backlash_attenuation", "backlash with attenuation (Люфт с Ослаблением)", "2020:47",
               "Fig. 20в", kAttenuationParams, 0, 0,
               &make_fig20_family<Fig20::kBacklashAttenuation>},
    FamilyInfo{"backlash_attenuation_no_whiskers",
               "backlash with attenuation without whiskers (Люфт с Ослаблением без Усов)",
               "2020:47", "Fig. 20г", kAttenuationNoWhiskersParams, 0, 0,
               &make_fig20_family<Fig20::kBacklashAttenuationNoWhiskers>},
    FamilyInfo{"backlash", "backlash (Люфт)", "2020:50–51", "Fig. 20д", kBacklashParams, 0, 0,
               &make_fig20_family<Fig20::kBacklash>},
    FamilyInfo{"backlash_no_whiskers", "backlash without whiskers (Люфт без Усов)", "2020:50–51",
               "Fig. 20е", kNoWhiskersParams, 0, 0, &make_fig20_family<Fig20::kBacklashNoWhiskers>},
    FamilyInfo{"relay_gain", "non-ideal relay with gain (Неидеальное Реле с Усилением)", "2020:52",
               "Fig. 20ё", kRelayGainParams, 0, 0, &make_fig20_family<Fig20::kRelayGain>},
    FamilyInfo{"relay_gain_no_whiskers",
               "non-ideal relay with gain without whiskers (Неидеальное Реле с Усилением без Усов)",
               "2020:52", "Fig. 20ж", kRelayGainNoWhiskersParams, 0, 0,
               &make_fig20_family<Fig20::kRelayGainNoWhiskers>},
    FamilyInfo{"relay_attenuation",
               "non-ideal relay with attenuation (Неидеальное Реле с "
               "Ослаблением)",
               "2020:52", "Fig. 20з", kRelayAttenuationParams, 0, 0,
               &make_fig20_family<Fig20::kRelayAttenuation>},
    FamilyInfo{"relay_attenuation_no_whiskers",
               "non-ideal relay with attenuation without whiskers (Неидеальное Реле с Ослаблением "
               "без Усов)",
               "2020:52", "Fig. 20и", kRelayAttenuationNoWhiskersParams, 0, 0,
               &make_fig20_family<Fig20::kRelayAttenuationNoWhiskers>},
    FamilyInfo{"relay", "non-ideal relay, Schmitt trigger (Неидеальное Реле, триггер Шмидта)",
               "2020:53", "Fig. 20й", kRelayParams, 0, 0, &make_fig20_family<Fig20::kRelay>},
    FamilyInfo{"relay_no_whiskers",
               "non-ideal relay without whiskers, rectangular loop (Неидеальное Реле без Усов)",
               "2020:53", "Fig. 20к", kRelayNoWhiskersParams, 0, 0,
               &make_fig20_family<Fig20::kRelayNoWhiskers>},
    FamilyInfo{"threshold", "backlash with gain through a threshold element H_r", "2020:54–56",
               "Fig. 23", kUniversalParams, 0, 0, &ThresholdFamily::make},
};

}  // namespace

std::span<const FamilyInfo> triangle_families() {
  return kTriangle;
}

}  // namespace spmscan
