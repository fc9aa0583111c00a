// triangle_rotation.hpp: the parallelogram loop on triangle pulses with gain by rotation (2020:42).
#pragma once

#include "family/family.hpp"
#include "family/pulse.hpp"

namespace spmscan {

/// x̄ = bx·tri_s α + (2a·tanβ/(tanβ − tanγ) − bx)·tri_c α,
/// ȳ = by·tri_s α + ((a + bx)·tanγ − by)·tanβ/(tanβ − tanγ)·tri_c α, tanβ = by/(bx − a)
/// (2020:42): the loops of Fig. 20 б, г, е, ж, и, к, traced with corners at α = 0, T/4, T/2, 3T/4.
/// The coefficients are written with tanβ/(tanβ − tanγ) = by/(by − (bx − a)·tanγ), finite at
/// a = bx (β = 90°).
class TriangleRotationFamily final : public FamilyCurve {
 public:
  /// Builds the loop of a validated "triangle_rotation" spec; needs a ≤ bx and by > bx·tanγ.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  double branch_start(Branch b) const override;
  double y_scale() const override { return by_; }
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override { return true; }
  /// (±bx, ±by) at α = ±T/4.
  SaturationPoints saturation() const override;
  /// (2020:87) in the finite form 4a·(by − bx·tanγ)·by/(by − (bx − a)·tanγ).
  std::optional<FamilyArea> area_closed() const override;
  /// β of tanβ = by/(bx − a).
  std::vector<DerivedValue> derived() const override;

  /// x̄(α), ȳ(α) of (2020:42).
  template <class V>
  CurvePoint<V> eval(V alpha) const {
    const V s = tri_s<V>(alpha), c = tri_c<V>(alpha);
    return {bx_ * s + cx_ * c, by_ * s + cy_ * c};
  }

 private:
  TriangleRotationFamily(const FamilySpec& spec);
  double a_, bx_, by_, tan_gamma_;
  double cx_, cy_;  // the tri_c coefficients of x̄ and ȳ
};

}  // namespace spmscan
