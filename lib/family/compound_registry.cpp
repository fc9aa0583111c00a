// compound_registry.cpp: the registry entries of the compound families.
#include <array>
#include <numbers>

#include "family/double_join.hpp"
#include "family/family.hpp"
#include "family/propeller_shift.hpp"
#include "family/propeller_split.hpp"
#include "family/propeller_squeeze.hpp"
#include "family/shifted.hpp"
#include "family/triple_saturation.hpp"
#include "family/triple_split.hpp"
#include "family/triple_squeeze.hpp"

namespace spmscan {

namespace {

constexpr double kBig = 1e12;
constexpr double kHalfPi = std::numbers::pi / 2;
using K = ParamKind;

// The sum's saturation point and angles, shared by the shifted families.
constexpr FamilyParam kBx{"bx", 1.0, 0.0, kBig, K::kReal, "saturation point, x", true};
constexpr FamilyParam kBy{"by", 1.0, 0.0, kBig, K::kReal, "saturation point, y", true};
constexpr FamilyParam kBeta{"beta_deg", 80,  0, 90, K::kReal, "slope β of the sides, degrees",
                            true,       true};
constexpr FamilyParam kGamma{
    "gamma_deg", 10,  -90, 90, K::kReal, "gain γ of the whiskers and the shifted segment, degrees",
    true,        true};
constexpr FamilyParam kSelf{"self_intersecting",
                            0,
                            0,
                            1,
                            K::kBoolean,
                            "true: the loop crosses itself at the joins (\"8\")"};

constexpr std::array kShifted{
    FamilyParam{"w", 0.3, 0.0, kBig, K::kReal, "width w of the shifted segment", true},
    FamilyParam{"h", 0.2, -kBig, kBig, K::kReal, "height h of the shifted segment at a_h"},
    kBeta,
    kGamma,
    kBx,
    kBy,
    FamilyParam{"a_h", 0.2, -kBig, kBig, K::kReal, "x of the middle a_h of the shifted segment"},
};
constexpr std::array kThreeLevel{
    FamilyParam{"a", -0.1, -kBig, 0.0, K::kReal, "negative split a of the sum", false, true},
    FamilyParam{"h", -0.1, -kBig, kBig, K::kReal,
                "height h of the ascending shifted segment (< 0: counter-clockwise middle)"},
    kBeta,
    kGamma,
    kBx,
    kBy};
constexpr std::array kDoubleShifted{
    FamilyParam{"w", 0.3, 0.0, kBig, K::kReal, "width w of the shifted segment", true},
    FamilyParam{"h", 0.2, -kBig, kBig, K::kReal,
                "height h of the shifted segment's middle (with a bridge)"},
    kBeta,
    kGamma,
    kBx,
    kBy,
    FamilyParam{"bridge", 1, 0, 1, K::kBoolean, "false: h = w·tanγ/2, no bridge (Fig. 30b)"},
};
constexpr std::array kTripleShifted{
    FamilyParam{"a", -0.1, -kBig, 0.0, K::kReal, "negative split a of the sum", false, true},
    FamilyParam{"w", 0.6, 0.0, kBig, K::kReal, "width w, beyond (2020:61)", true},
    FamilyParam{"h", 0.1, 0.0, kBig, K::kReal, "height h of the ascending shifted segment", true},
    kBeta,
    kGamma,
    kBx,
    kBy};
constexpr std::array kJoined{kSelf};
constexpr std::array kPropellerSplit{
    FamilyParam{"a", 0.0, 0.0, kBig, K::kReal, "horizontal split a (0: vertical split only)"},
    FamilyParam{"a_d", 0.1, 0.0, kBig, K::kReal, "split a_d at half height by/2", true},
    FamilyParam{"bx", 0.6, 0.0, kBig, K::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, kBig, K::kReal, "saturation point, y", true},
    FamilyParam{"n", 3, 1, 99, K::kInteger, "type power n"},
};
constexpr std::array kPropellerSqueeze{
    FamilyParam{"a_d", 0.05, 0.0, kBig, K::kReal, "split a_d at half height by/2", true},
    FamilyParam{"bx", 0.6, 0.0, kBig, K::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, kBig, K::kReal, "saturation point, y", true},
    FamilyParam{"m", 1, 1, 99, K::kOddInteger, "curvature power m"},
    FamilyParam{"n", 3, 1, 99, K::kInteger, "type power n"},
    FamilyParam{"k", 3, 1, 99, K::kOddInteger, "power k of x (2020:27)"},
    FamilyParam{"l", 3, 1, 99, K::kOddInteger, "power l of y (2020:27)"},
};
// Odd n only: for even n (Crescent) the descending branch misses the origin and crosses the
// ascending one instead of touching it.
constexpr std::array kPropellerShift{
    FamilyParam{"a_d", 0.05, 0.0, kBig, K::kReal, "split a_d at half height by/2", true},
    FamilyParam{"bx", 0.6, 0.0, kBig, K::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, kBig, K::kReal, "saturation point, y", true},
    FamilyParam{"m", 3, 1, 99, K::kOddInteger, "curvature power m"},
    FamilyParam{"n", 3, 1, 99, K::kOddInteger, "type power n (odd: Leaf, Classical)"},
};
constexpr std::array kTripleSplit{
    FamilyParam{"a", 0.2, 0.0, kBig, K::kReal, "split point a"},
    FamilyParam{"bx", 0.6, 0.0, kBig, K::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, kBig, K::kReal, "saturation point, y", true},
    FamilyParam{"n", 3, 1, 99, K::kInteger, "type power n"},
    FamilyParam{"alpha_a_rad", -0.3, -kHalfPi, kHalfPi, K::kReal,
                "α_a at the split point; negative: overlap", true, true},
};
constexpr std::array kTripleSqueeze{
    FamilyParam{"a", 0.2, 0.0, kBig, K::kReal, "split point a"},
    FamilyParam{"bx", 0.6, 0.0, kBig, K::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, kBig, K::kReal, "saturation point, y", true},
    FamilyParam{"m", 3, 1, 99, K::kOddInteger, "curvature power m"},
    FamilyParam{"n", 3, 1, 99, K::kInteger, "type power n"},
    FamilyParam{"dalpha2_rad", -0.6, -kHalfPi, 0.0, K::kReal,
                "negative phase shift Δα2 that squeezes the loop", true, true},
};

constexpr std::array kCompound{
    FamilyInfo{"shifted", "shifted backlash with gain (Сдвинутый Люфт с Усилением)", "2020:58–60",
               "Fig. 24", kShifted, 0, 0, &make_shifted},
    FamilyInfo{"three_level", "three-level loop (Трёхуровневая петля)", "2020:61", "Fig. 25",
               kThreeLevel, 0, 0, &make_three_level},
    FamilyInfo{"double_saturation", "double loop joined at the saturation point", "2020:62–63",
               "Fig. 26", kJoined, 1, 1, &make_double_saturation},
    FamilyInfo{"double_xmax", "double loop joined at x_max", "2020:64–66", "Fig. 27", kJoined, 1, 1,
               &make_double_xmax},
    FamilyInfo{"propeller_split", "Propeller by a vertical split (Пропеллер)", "2020:67–68",
               "Fig. 28", kPropellerSplit, 0, 0, &make_propeller_split},
    FamilyInfo{"propeller_squeeze", "Propeller squeezed by odd powers", "2020:27, 69–71",
               "Fig. 29a", kPropellerSqueeze, 0, 0, &make_propeller_squeeze},
    FamilyInfo{"propeller_shift", "Propeller squeezed by a = 0 and Δα2", "2020:72", "Fig. 29b",
               kPropellerShift, 0, 0, &make_propeller_shift},
    FamilyInfo{"double_shifted", "double backlash with gain from the shifted loop, a = 0",
               "2020:58–60 (§II.C.5)", "Fig. 30", kDoubleShifted, 0, 0, &make_double_shifted},
    FamilyInfo{"triple_saturation", "triple loop joined at the saturation points", "2020:73–75",
               "Figs. 31–32", kJoined, 2, 2, &make_triple_saturation},
    FamilyInfo{"triple_split", "triple loop by an added vertical split", "2020:76–77", "Fig. 33",
               kTripleSplit, 0, 0, &make_triple_split},
    FamilyInfo{"triple_squeeze", "triple loop squeezed with overlap (перехлёст) by Δα2",
               "2020:13 (§II.D.4)", "Fig. 34", kTripleSqueeze, 0, 0, &make_triple_squeeze},
    FamilyInfo{"triple_shifted", "triple backlash with gain from the shifted loop, a < 0",
               "2020:58–61 (§II.D.5)", "Fig. 35", kTripleShifted, 0, 0, &make_triple_shifted},
};

}  // namespace

std::span<const FamilyInfo> compound_families() {
  return kCompound;
}

}  // namespace spmscan
