// family_guess.hpp: a start for the family fit — saturation and split read off the data, slopes
// by a coarse grid.
#pragma once

#include <Eigen/Core>
#include <span>

#include "fit/branches.hpp"
#include "fit/family_residuals.hpp"
#include "model/result.hpp"

namespace spmscan::fit_detail {

/// What the data say about a loop x = bx·tri_s α, in the units of the data.
struct FamilyData {
  double bx = 0;       ///< half the distance between the mean maximum and minimum of x
  double bx_se = 0;    ///< standard error of bx (0 for an exactly repeated drive)
  double by = 0;       ///< half the difference of the mean y at the maxima and minima of x
  double a = 0;        ///< half the distance between the y = 0 crossings of the two branches
  double noise_y = 0;  ///< σ of y from its second differences (robust to the straight parts)
};

/// Reads FamilyData off the points (x in time order with its reversals xd): the corner of x at
/// each turn (where the lines of its two sides meet; a parabola would cut it), the mean y
/// around them (y = ±by at x = ±bx), the median x where the smoothed y of each branch crosses 0
/// (the split points ±a of the steep parts, 2020:47). Fails naming "x" without a maximum and a
/// minimum of x.
Result<FamilyData> read_family_data(std::span<const double> x, std::span<const double> y,
                                    const Directions& xd);

/// The start of the Levenberg–Marquardt: the keys a, bx, by from `data` where the family has
/// them, the others at the values of `base`; then, where the family has them, beta_deg and
/// gamma_deg by the least sum of squares over a coarse grid of slopes relative to the data —
/// tan γ from −0.8 to 0.9 of by/bx (whiskers of attenuation to gain), tan β from 1.02 to 10
/// times by/(bx − a) (the slope at which the whiskers vanish, 2020 text after (53)). The grid
/// steps over the kinks of the residual that a local solver cannot. Fails naming "family" when
/// no point of the grid gives a valid loop.
Result<Eigen::VectorXd> family_start(const FamilyResiduals& res, const FamilySpec& base,
                                     const FamilyData& data);

}  // namespace spmscan::fit_detail
