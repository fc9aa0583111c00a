// units.hpp: the angle conversions, one pair of named constants for every file.
#pragma once

#include <numbers>

namespace spmscan {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;  ///< degrees × this = radians
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;  ///< radians × this = degrees

}  // namespace spmscan
