// properties.hpp: properties of a loop (1995 §II.B–D, 2020 §II.E): remanence, area, linearization.
#pragma once

#include <array>
#include <optional>

#include "model/curve.hpp"
#include "model/loop.hpp"

namespace spmscan {

/// Most crossings of one axis reported.
inline constexpr int kMaxIntercepts = 8;

/// Where a curve crosses one axis: the other coordinate and α of each crossing.
struct Intercepts {
  std::array<double, kMaxIntercepts> value{};  ///< the coordinate on the axis, value[0 … count)
  std::array<double, kMaxIntercepts> alpha{};  ///< α of each crossing
  int count = 0;                               ///< how many crossings (sorted by value)
};

/// Crossings of y = 0 (x values: the coercive points ±a for the plain loop).
Intercepts x_intercepts(const Curve& c);
/// Crossings of x = 0 (y values: the remanence points ±c).
Intercepts y_intercepts(const Curve& c);

/// Coercivity: half the spread of the y = 0 crossings, (max − min)/2; a for the plain loop.
double coercivity(const Curve& c);
/// Remanence c: half the spread of the x = 0 crossings, found numerically for any m, n.
double remanence(const Curve& c);
/// Remanence by (1995:11) for m = n and zero phase shifts: by/√(1 + (bx/a)^(2/m)).
std::optional<double> remanence_closed(const LoopParams& p);
/// Value of hysteresis H_y = c/by·100 % (1995:12).
double hysteresis_percent(double remanence, double by);
/// Spontaneous polarization c′ = by(1 − 1/n) (1995:14).
double spontaneous_polarization(const LoopParams& p);
/// Slope angle β of the Leaf loop's unsplit curve, atan(by/bx) (1995 Table I), in radians.
double leaf_beta(const LoopParams& p);

/// Derivatives of y with respect to x at one α (1995:17–18).
struct Derivatives {
  double dy_dx;    ///< dy/dx = ẏ/ẋ (1995:17): induced piezo-coefficient
  double d2y_dx2;  ///< d²y/dx² = (ẋÿ − ẍẏ)/ẋ³ (1995:18)
};
/// dy/dx and d²y/dx² of any curve at α, from exact dα derivatives (infinite where ẋ = 0).
Derivatives derivatives(const Curve& c, double alpha);
/// The same by the 1995 closed forms (1995:23–24), for the plain loop with zero phase shifts.
Derivatives derivatives_1995(const LoopParams& p, double alpha);

/// Which closed form gave an area.
enum class AreaFormula { k2020_79, k2020_82, k2020_83, k2020_85, kNone };
/// Closed-form area with the equation used.
struct ClosedArea {
  double value;         ///< S, in x-unit·y-unit
  AreaFormula formula;  ///< which equation
};
/// Area by the closed forms: (2020:79) with phase shifts, (2020:82) without, (2020:83) for skew
/// with curvature and (2020:85) for rotation (both for odd n and zero phase shifts). Empty where
/// no closed form applies (Bat, Astro, |y|, rotation or curvature with phase shifts).
std::optional<ClosedArea> area_closed(const LoopParams& p);
/// Area S = ∮ x dy (2020:78) by the trapezoidal rule on `samples` points (spectrally accurate
/// for smooth periodic curves). Positive for a counter-clockwise loop.
double area_contour(const Curve& c, int samples = 4096);
/// Equation label of a closed-form area, e.g. "2020:79".
const char* area_formula_name(AreaFormula f);

/// Harmonic linearization of the inverse element (1995:29–34) and of the loop (1995:35–39).
struct HarmonicLinearization {
  double q_by;       ///< q(by) (1995:32): in-phase gain of x against a harmonic y
  double qhat_by;    ///< q̂(by) (1995:32): quadrature gain
  double q_bx;       ///< q(bx) (1995:37)
  double qhat_bx;    ///< q̂(bx) (1995:37)
  double amplitude;  ///< A(bx) = |W(bx)| (1995:38)
  double phase_rad;  ///< φ(bx) = arg W(bx) (1995:39); negative: the output lags
};
/// By the closed forms (1995:32, 37–39) for zero phase shifts and a plain y (any n, with the
/// binomial convention C = 0 for a half-integer index: q(by) = 0 for even n).
std::optional<HarmonicLinearization> harmonic_linearization_closed(const LoopParams& p);
/// By quadrature for any curve: q(by) + j·q̂(by) is the ratio of the first-harmonic phasors of x
/// and y — (1995:31) when y = by·sin(α + Δα3), and its natural extension otherwise.
HarmonicLinearization harmonic_linearization(const Curve& c, int samples = 4096);

}  // namespace spmscan
