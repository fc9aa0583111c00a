// triangle_corners.hpp: corner lists and polygon areas of piecewise-linear loops.
#pragma once

#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// The corners `pts` (given in α order over [start, start + 2π]) with consecutive coincident
/// points merged and a last point dropped when it closes onto the first. Both limits of a jump
/// share an α but differ in y, so they stay.
std::vector<AlphaPoint> tidy_corners(std::vector<AlphaPoint> pts);

/// The shoelace area of the polygon through the corners (positive when counter-clockwise): the
/// loop's area when it is piecewise linear (2020 §II.E.2, last paragraph).
double polygon_area(const std::vector<AlphaPoint>& corners);

/// α reduced into [start, start + 2π).
double alpha_in_period(double alpha, double start);

/// The corners of a loop of triangle pulses tri_c(α + Δα1), tri_s(α + Δα2), tri_s(α + Δα3)
/// (2020:40, 43): where each pulse turns, in α order from start, evaluated on c and tidied.
std::vector<AlphaPoint> triangle_pulse_corners(const FamilyCurve& c, double start, double d1,
                                               double d2, double d3);

}  // namespace spmscan
