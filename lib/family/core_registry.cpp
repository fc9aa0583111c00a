// core_registry.cpp: the registry entries of the smooth loop (2020:13) and the sum (2020:27).
#include <array>
#include <numbers>

#include "family/family.hpp"
#include "family/smooth.hpp"
#include "family/sum.hpp"

namespace spmscan {

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

// The loop parameter object of a smooth loop; LoopParams' own validation checks the rest.
constexpr std::array kSmoothParams{
    FamilyParam{"a", 0.2, 0.0, 1e12, ParamKind::kReal, "split point a (coercivity)"},
    FamilyParam{"bx", 0.6, 0.0, 1e12, ParamKind::kReal, "saturation point, x", true},
    FamilyParam{"by", 0.8, 0.0, 1e12, ParamKind::kReal, "saturation point, y", true},
    FamilyParam{"m", 3, 1, 99, ParamKind::kOddInteger, "curvature power m"},
    FamilyParam{"n", 3, 1, 99, ParamKind::kInteger, "type power n: 1 Leaf, even Crescent"},
    FamilyParam{"dalpha1_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα1"},
    FamilyParam{"dalpha2_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα2"},
    FamilyParam{"dalpha3_rad", 0, -10, 10, ParamKind::kReal, "phase shift Δα3"},
    FamilyParam{"rotation_theta_rad", 0, -kHalfPi, kHalfPi, ParamKind::kReal,
                "tilt by rotation θ (2020:14)", true, true},
    FamilyParam{"skew_theta_rad", 0, -kHalfPi, kHalfPi, ParamKind::kReal,
                "tilt by skew θ (2020:29)", true, true},
    FamilyParam{"skew_kappa_rad", 0, -kHalfPi, kHalfPi, ParamKind::kReal,
                "curvature by skew κ (2020:30)", true, true},
    FamilyParam{"x0", 0, -1e12, 1e12, ParamKind::kReal, "shift along x (1995:5)"},
    FamilyParam{"y0", 0, -1e12, 1e12, ParamKind::kReal, "shift along y (1995:5)"},
    FamilyParam{"y_power", 1, 1, 99, ParamKind::kInteger, "k of y = by·sin^k (2020:26)"},
    FamilyParam{"y_abs", 0, 0, 1, ParamKind::kBoolean, "y = |by·sin α| (1995 Bat loop)"},
};

constexpr std::array<FamilyParam, 0> kNoParams{};

constexpr std::array kCore{
    FamilyInfo{"smooth", "smooth loop: Leaf, Crescent, Classical and their derived forms",
               "2020:13–30", "Figs. 1–9", kSmoothParams, 0, 0, &SmoothFamily::make},
    FamilyInfo{"sum", "sum of loops", "2020:27", "Figs. 21–22", kNoParams, 2, 8, &SumFamily::make},
};

}  // namespace

std::span<const FamilyInfo> core_families() {
  return kCore;
}

}  // namespace spmscan
