// guess.hpp: a starting point for the fit read off the data — extremes, centre, y = y0 crossings.
#pragma once

#include <span>

#include "fit/branches.hpp"
#include "fit/residuals.hpp"
#include "model/result.hpp"

namespace spmscan::fit_detail {

/// How far the data reach, in the units of the data.
struct Extent {
  double x_top = 0, x_bottom = 0;        ///< largest and smallest turning value of x
  double y_top = 0, y_bottom = 0;        ///< mean turning value of y at maxima, minima
  double se_x_top = 0, se_x_bottom = 0;  ///< standard errors of x_top, x_bottom
  double se_y_top = 0, se_y_bottom = 0;  ///< standard errors of y_top, y_bottom
  double noise_y = 0;                    ///< σ of y about the parabolas at its turns
};

/// The extent of the data from their turns (the extremes of the signal where a kind of turn
/// is missing). The value at a turn is the vertex of a parabola fitted to the raw samples of the
/// smoothing window around it.
Extent data_extent(std::span<const double> x, std::span<const double> y, const Directions& xd,
                   const Directions& yd);

/// Initial 1995 parameters (1995:1, 1995:5) for type power n, in the units of the data, phase
/// shifts and skew 0: y0 ± by from the y extent; a and a first x0 from the median x where each
/// branch of the smoothed y crosses y0 (the split points x0 ± a, 1995 §II.F item 4); for odd n,
/// x0 ± bx from the x extent (the saturation points are the x extremes), for even n (both
/// saturation points at x0 + bx) bx from the mean x at the turns of y. Fails with field "a" when
/// the loop runs clockwise (the branch rising in y crosses y0 left of the falling one).
Result<Theta> initial_guess(std::span<const double> x, std::span<const double> y,
                            const Directions& xd, const Directions& yd, int n);

}  // namespace spmscan::fit_detail
