// residuals.hpp: the loop in fit coordinates — parameter vector, x(α) with partials, residuals.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "model/loop_params.hpp"

namespace spmscan::fit_detail {

/// Index of each fitted parameter in a parameter vector. In fit coordinates x and y are scaled
/// to about ±1, Δα3 is fixed at 0 (only Δα1 − Δα3 and Δα2 − Δα3 shape the loop: a shift of Δα3
/// only moves the origin of α) and the skew (2020:29) enters as its coefficient t = by·tan θ,
/// so that the model is x(α) = â·cos^m(α+Δα1) + b̂x·sin^n(α+Δα2) + t·(sin α − sinⁿ α) + x0,
/// y(α) = by·sin α + y0, α ∈ [−π/2, π/2] ascending, [π/2, 3π/2] descending.
enum Param : int { kA, kBx, kBy, kD1, kD2, kT, kX0, kY0, kParamCount };

/// A full parameter vector in fit coordinates.
using Theta = std::array<double, kParamCount>;

/// Coefficients of x(α) for one parameter vector, with the derivatives of â, b̂x (2020:23).
struct LoopCoeffs {
  int m = 1, n = 1;                                  ///< the powers
  double a_hat = 0, bx_hat = 0;                      ///< â, b̂x (2020:23)
  double t = 0, x0 = 0, by = 1, y0 = 0;              ///< skew coefficient, shift, by
  double c1 = 1, s1 = 0, c2 = 1, s2 = 0;             ///< cos, sin of Δα1 and Δα2
  double ah_a = 0, ah_bx = 0, ah_d1 = 0, ah_d2 = 0;  ///< ∂â/∂(a, bx, Δα1, Δα2)
  double bh_a = 0, bh_bx = 0, bh_d1 = 0, bh_d2 = 0;  ///< ∂b̂x/∂(a, bx, Δα1, Δα2)
  bool ok = false;                                   ///< false when (2020:23) is singular

  /// The coefficients of p; ok is false when the corrected parameters do not exist.
  static LoopCoeffs make(const Theta& p, int m, int n);

  /// x(α) and dx/dα, given s = sin α and c = cos α.
  void x_dx(double s, double c, double& x, double& dx) const;
  /// x(α) and dx/dα.
  void x_dx(double alpha, double& x, double& dx) const {
    x_dx(std::sin(alpha), std::cos(alpha), x, dx);
  }

  /// ∂x/∂p at fixed α (given s = sin α, c = cos α), for every parameter (zero for by and y0).
  void x_partials(double s, double c, double* dx_dp) const;

  /// d²x/dα² and ∂(dx/dα)/∂p at fixed α (given s = sin α, c = cos α): how an extremum of x(α)
  /// moves with p, dα_e/dp = −∂(dx/dα)/∂p / (d²x/dα²).
  double slope_partials(double s, double c, double* dslope_dp) const;
};

/// The loop parameter object of a parameter vector given in the units of the data, with
/// Δα3 = 0 and skew_theta_rad = atan(t/by).
LoopParams to_loop_params(const Theta& p, int m, int n);

/// A parameter vector (data units) of a loop parameter object: Δα1 − Δα3, Δα2 − Δα3, t = by·tan θ.
Theta from_loop_params(const LoopParams& lp);

/// The extent the loop must have: a limit cycle turns at its saturation points (1995 §II.F), so
/// the model's extremes in y (y0 ± by) and in x (the extremes of x(α) over the cycle) are tied
/// to the data's turning values by four extra residuals weight·(model − data) — pseudo-
/// observations, each weighted as σ_y/σ_turn so that it counts as a measurement of its own
/// precision among residuals of noise σ_y. Without them a least-squares fit is free to place
/// the saturation points beyond the data and use only the middle of a much larger loop (on the
/// real piezo loop: by = 75 µm for data of ±19.7 µm).
struct Anchors {
  double x_top = 1, x_bottom = -1;  ///< extreme x at the maxima, minima of x (fit coordinates)
  double y_top = 1, y_bottom = -1;  ///< mean y at the maxima, minima of y (fit coordinates)
  std::array<double, 4> weight{};   ///< weights of x_top, x_bottom, y_top, y_bottom residuals
  bool enabled = false;             ///< false: no anchor residuals
  /// Number of anchor residuals.
  std::size_t size() const { return enabled ? 4 : 0; }
};

/// Residuals in y, y_m(x_i) − y_e(x_i) of (2020:90): y_model is the model's y at the point's x
/// on the part of the loop where x moves the way it moves at the point (dir: the direction of
/// x, +1 rising, −1 falling) — the arcs between the extremes of x(α), so y_model is a function
/// of x on each arc, also where the tips are rounded by phase shifts. Where several arcs of that
/// direction pass the same x (m = 1 near saturation, Crescent loops) the root nearest the
/// measured y is taken. A piece of the other direction that spans less than `hook` in x counts
/// too: the data's direction comes from reversals larger than a threshold, and a smaller turn of
/// x(α) (the hook of a Classical loop near its split point) is invisible in it; and the end of
/// such an inner turn competes when x overshoots it by less than `hook`, so that y_model does
/// not jump when the turn moves past a point. Beyond the loop's x range, the y of its nearest x
/// extreme (there the Jacobian ignores the motion of that extreme). The Jacobian follows from the
/// implicit function theorem: dα/dp = −(∂x/∂p)/(dx/dα).
class YResiduals {
 public:
  /// The points (fit coordinates) and the direction of x; the spans must outlive this object.
  YResiduals(std::span<const double> x, std::span<const double> y, std::span<const std::int8_t> dir,
             int m, int n, const Anchors& anchors = {}, double hook = 0.0);

  /// r (N points, then the anchors) and, if jac is not null, the full size() × kParamCount
  /// Jacobian; false when the parameters give no loop (then r is left unspecified).
  bool eval(const Theta& p, Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* jac) const;

  std::size_t size() const { return x_.size() + anchors_.size(); }  ///< number of residuals
  /// How many points fell beyond the loop's x range at the last eval.
  std::size_t clamped() const { return clamped_; }

 private:
  std::span<const double> x_, y_;
  std::span<const std::int8_t> dir_;
  int m_, n_;
  Anchors anchors_;
  double hook_;
  mutable std::size_t clamped_ = 0;
  // The roots of the last evaluation, reused when the Jacobian is asked for at the same p.
  mutable bool cached_ = false;
  mutable Theta cached_p_{};
  mutable std::vector<double> alpha_;
  mutable std::vector<std::uint8_t> match_;
};

/// Residuals in x by the closed-form inverse (1995:8 generalized, as in HceInverse::drive):
/// r = x_model(y) − x on the point's branch, for the points listed in `use`, with s = (y − y0)/by
/// clamped to [−1, 1] and cos α = ±√(1 − s²) by branch. No root solve and an analytic Jacobian;
/// but dx/dy of a phase-shifted loop is unbounded at the saturation points: keep them out of
/// `use`. Unlike HceInverse it accepts any parameters (a < 0 on a trial step), so that the
/// residual has no cliff at the edge of the valid region.
class XResiduals {
 public:
  /// The points (fit coordinates), their branches and the indices to use; spans must outlive it.
  XResiduals(std::span<const double> x, std::span<const double> y, std::span<const std::int8_t> dir,
             std::span<const std::size_t> use, int m, int n, const Anchors& anchors = {});

  /// r (the used points, then the anchors) and, if jac is not null, the full size() ×
  /// kParamCount Jacobian; false when the parameters give no loop.
  bool eval(const Theta& p, Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* jac) const;

  std::size_t size() const { return use_.size() + anchors_.size(); }  ///< number of residuals

 private:
  std::span<const double> x_, y_;
  std::span<const std::int8_t> dir_;
  std::span<const std::size_t> use_;
  int m_, n_;
  Anchors anchors_;
};

}  // namespace spmscan::fit_detail
