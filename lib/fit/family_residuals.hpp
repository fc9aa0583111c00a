// family_residuals.hpp: residuals in y of a family loop whose drive is x = bx·tri_s α (2020:47).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "family/family.hpp"

namespace spmscan::fit_detail {

/// The α of a point on its branch of x = bx·tri_s α: rising (ascending) α = (x/bx)·T/4 in
/// [−T/4, T/4], falling α = T/2 − (x/bx)·T/4 in [T/4, 3T/4]; x/bx is clamped to [−1, 1] (a point
/// beyond the loop's x range takes the saturation point's α).
double drive_alpha(double x, double bx, int dir);

/// Where the fitted loop's bx is tied to the data: the half-range of x's turning values, as a
/// pseudo-observation weight·(bx − bx_data) among the residuals in y. Without it the data do
/// not fix bx: along a whisker (bx, by) → (bx + δ, by + δ·tan γ) leaves the loop over the
/// data's x range unchanged, so the least squares would be free to move the saturation point
/// beyond the data.
struct BxAnchor {
  double bx_data = 1;  ///< half the distance between the mean maximum and minimum of x
  double weight = 0;   ///< y units per x unit; 0: no anchor residual
};

/// Residuals r_i = y_model(α_i) − y_i of the family's curve, α_i by drive_alpha on the branch
/// given by the direction of x at the point, then the anchor on bx. The parameters are the
/// values of `keys` (the other keys of `base` held); the Jacobian is by central differences in
/// each key (the family knows its y(α) but not its partials in the parameters), one-sided where
/// a step leaves the family's valid region.
class FamilyResiduals {
 public:
  /// The points in data units and the direction of x; the spans must outlive this object.
  /// `steps` are the difference steps of the keys (their units).
  FamilyResiduals(FamilySpec base, std::vector<std::string> keys, std::vector<double> steps,
                  std::span<const double> x, std::span<const double> y,
                  std::span<const std::int8_t> dir, BxAnchor anchor);

  /// The spec with the keys set to v.
  FamilySpec spec(const Eigen::VectorXd& v) const;
  /// r (the points, then the anchor if any); false when v gives no valid loop.
  bool eval(const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> r) const;
  /// The size() × keys Jacobian at v; false when v gives no valid loop.
  bool jacobian(const Eigen::VectorXd& v, Eigen::MatrixXd& jac) const;

  std::size_t points() const { return x_.size(); }  ///< measured points
  /// Residuals: the points and the anchor.
  std::size_t size() const { return x_.size() + (anchor_.weight > 0 ? 1 : 0); }
  const std::vector<std::string>& keys() const { return keys_; }  ///< the fitted keys, in order

 private:
  FamilySpec base_;
  std::vector<std::string> keys_;
  std::vector<double> steps_;
  std::span<const double> x_, y_;
  std::span<const std::int8_t> dir_;
  BxAnchor anchor_;
};

}  // namespace spmscan::fit_detail
