// properties.hpp: the properties of a family loop — areas three ways, corners, axis crossings.
#pragma once

#include <optional>
#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// Vertices of the dense polygon of a loop that is not straight between its corners.
inline constexpr int kOutlineSamples = 65536;

/// The properties of a loop of any family (2020 §II.E for the areas, 1995 §II.B for the rest).
struct FamilyProperties {
  std::optional<FamilyArea> area_closed;  ///< the paper's closed form, where one applies
  double area_polygon = 0;                ///< shoelace over the outline (exact when polygon_exact)
  bool polygon_exact = false;             ///< the loop is its corner polygon (piecewise_linear())
  int polygon_vertices = 0;               ///< vertices of that polygon
  double area_contour = 0;                ///< ∮ x dy (2020:78), corners and jumps inserted
  std::vector<AlphaPoint> corners;        ///< kinks and both ends of every jump, with their α
  std::vector<AlphaPoint> split_points;   ///< crossings of y = 0 (x and α), in α order
  std::vector<AlphaPoint> remanence_points;  ///< crossings of x = 0 (y and α), in α order
  SaturationPoints saturation{};             ///< upper and lower saturation points
  double coercivity = 0;              ///< half the spread of the split points' x; NaN if none
  double remanence = 0;               ///< half the spread of the remanence points' y; NaN if none
  double hysteresis_percent = 0;      ///< H_y = remanence / y_scale · 100 % (1995:12)
  int sub_loops = 1;                  ///< sub-loops per period (2020 §II.C–D)
  std::vector<DerivedValue> derived;  ///< the family's values derived from its parameters
};

/// Every property of c; the numbers are those of the functions below.
FamilyProperties family_properties(const FamilyCurve& c);

/// The loop as a closed polygon in α order from branch_start(kAscending): its corners (both ends
/// of a jump in turn) and, unless c is piecewise linear, `samples` points evenly spaced in α.
std::vector<AlphaPoint> loop_outline(const FamilyCurve& c, int samples = kOutlineSamples);

/// Area of the outline by the shoelace formula; positive for a counter-clockwise loop.
double family_area_polygon(const FamilyCurve& c, int samples = kOutlineSamples);

/// S = ∮ x dy (2020:78) by the midpoint rule on every smooth piece between corners (`samples`
/// points over the period), plus the straight segment of each jump; positive counter-clockwise.
double family_area_contour(const FamilyCurve& c, int samples = kOutlineSamples);

/// Crossings of y = 0 (zero_y) or of x = 0: the crossing point with its α, in α order from the
/// ascending start. A jump across the axis crosses it on its straight segment; a stretch lying
/// on the axis reports its two ends. Smooth loops use x_intercepts / y_intercepts, which also
/// find touching zeros (Bat loops).
std::vector<AlphaPoint> axis_crossings(const FamilyCurve& c, bool zero_y);

}  // namespace spmscan
