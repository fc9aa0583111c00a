// trapezoid_registry.cpp: the registry entries of the trapezoid families (2020:31–39).
#include <array>

#include "family/family.hpp"
#include "family/hybrid.hpp"
#include "family/segmented.hpp"
#include "family/trapezoid.hpp"
#include "family/trapezoid_gain.hpp"
#include "family/trapezoid_rotation.hpp"

namespace spmscan {

namespace {

constexpr FamilyParam kA{"a", 0.2, 0.0, 1e12, ParamKind::kReal, "split point a (coercivity)"};
constexpr FamilyParam kBx{"bx", 0.6, 0.0, 1e12, ParamKind::kReal, "saturation point, x", true};
constexpr FamilyParam kBy{"by", 0.8, 0.0, 1e12, ParamKind::kReal, "saturation point, y", true};
constexpr FamilyParam kM{"m", 1, 1, 99, ParamKind::kOddInteger, "power m of trp_c"};
constexpr FamilyParam kN{"n",
                         1,
                         1,
                         99,
                         ParamKind::kInteger,
                         "power n of trp_s: 1 Leaf (Backlash), even Crescent, odd Classical"};
constexpr FamilyParam kNHybrid{
    "n", 3, 1, 99, ParamKind::kInteger, "power n of trp_s: 3, 5, … hybrid Classical"};
constexpr FamilyParam kNOdd{
    "n", 3, 1, 99, ParamKind::kOddInteger, "odd power n of trp_s: hybrid Classical"};
constexpr FamilyParam kKEven{
    "k", 2, 2, 98, ParamKind::kInteger, "even power k of trp_s in the gain term"};
constexpr FamilyParam kShift1{"dalpha1_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα1"};
constexpr FamilyParam kShift2{"dalpha2_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα2"};
constexpr FamilyParam kShift3{"dalpha3_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα3"};
constexpr FamilyParam kGamma{
    "gamma_deg", 0,   -90, 90, ParamKind::kReal, "gain (γ > 0) or attenuation (γ < 0) angle γ",
    true,        true};
constexpr FamilyParam kTheta{
    "theta_deg", 0,   -90, 90, ParamKind::kReal, "tilt θ at the split point: slope β = 90° − θ",
    true,        true};
constexpr FamilyParam kKappa{
    "kappa_deg", 0, -90, 90, ParamKind::kReal, "curvature κ of the curved parts", true, true};

constexpr std::array kSegmentedParams{
    FamilyParam{"k", 12, 4, 4096, ParamKind::kInteger, "even number k of α steps per period"}};
constexpr std::array kTrapezoidParams{
    kA,
    kBx,
    kBy,
    kM,
    kN,
    kShift1,
    kShift2,
    kShift3,
    FamilyParam{"d_over_T", 0.25, 0, 0.5, ParamKind::kReal,
                "upper base d of the pulses over the period T (0.25: D = 3d)", true, true}};
constexpr std::array kGainParams{kA, kBx, kBy, kShift1, kShift2, kShift3, kGamma};
constexpr std::array kRotationParams{kA, kBx, kBy, kGamma};
constexpr std::array kHybridParams{kA, kBx, kBy, kNHybrid, kTheta};
constexpr std::array kHybridGeneralParams{kA, kBx, kBy, kNOdd, kKEven, kTheta, kGamma, kKappa};

constexpr std::array kTrapezoid{
    FamilyInfo{"segmented", "piecewise-linear loop: the smooth loop sampled at k steps of α",
               "2020 §II.B", "Fig. 10", kSegmentedParams, 1, 1, &SegmentedFamily::make},
    FamilyInfo{"trapezoid",
               "loop on trapezoid pulses: Leaf (Backlash without whiskers), hybrid Crescent and "
               "Classical, with phase shifts",
               "2020:31–33", "Figs. 11–13", kTrapezoidParams, 0, 0, &TrapezoidFamily::make},
    FamilyInfo{"trapezoid_gain",
               "piecewise-linear loop on trapezoid pulses with gain/attenuation γ "
               "(Backlash-Relay-Backlash, Backlash-Backlash, Backlash-Relay)",
               "2020:34", "Fig. 14", kGainParams, 0, 0, &TrapezoidGainFamily::make},
    FamilyInfo{"trapezoid_rotation",
               "Backlash without whiskers with gain/attenuation γ by rotation (parallelogram loop)",
               "2020:35, 87", "Fig. 15", kRotationParams, 0, 0, &TrapezoidRotationFamily::make},
    FamilyInfo{"backlash_backlash_gain", "Backlash-Backlash with gain, without whiskers", "2020:36",
               "Fig. 16", kRotationParams, 0, 0, &BacklashBacklashGainFamily::make},
    FamilyInfo{"hybrid", "hybrid Classical loop without whiskers tilted at the split point",
               "2020:37, 88", "Fig. 17", kHybridParams, 0, 0, &HybridFamily::make},
    FamilyInfo{"hybrid_general",
               "hybrid Classical loop without whiskers with tilt β, gain γ and curvature κ",
               "2020:38, 89", "Fig. 18", kHybridGeneralParams, 0, 0, &HybridGeneralFamily::make},
};

}  // namespace

std::span<const FamilyInfo> trapezoid_families() {
  return kTrapezoid;
}

}  // namespace spmscan
