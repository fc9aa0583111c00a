// data_check.hpp: the checks every fitter makes of measured points before it starts.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "model/result.hpp"

namespace spmscan {

/// Fewer points than this cannot pin down a loop's parameters and its two branches.
inline constexpr std::size_t kMinFitPoints = 20;

/// "1 point", "20 points": a count of points in an error message.
std::string fit_points_text(std::size_t n);

/// Checks measured points: as many y as x, at least kMinFitPoints, every value finite, neither
/// column constant. The error names "x" or "y" (and the index of a non-finite value).
Result<bool> check_fit_data(std::span<const double> x, std::span<const double> y);

}  // namespace spmscan
