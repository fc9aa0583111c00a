// trapezoid_rotation.hpp: gain given by rotation to Backlash without whiskers (2020:35).
#pragma once

#include "family/trapezoid_frame.hpp"

namespace spmscan {

/// The family "trapezoid_rotation" (2020:35, Fig. 15): m = n = 1, zero shifts, D = 3d,
///   x̄ = [a·tanβ·trp_c + (by − bx·tanγ)·trp_s]/(tanβ − tanγ),  ȳ = tanβ·(x̄ − a·trp_c),
/// with tanβ = by/(bx − a). It keeps the split point (a, 0), the saturation point (bx, by) and
/// the slope β of the sides, and tilts the top and bottom by γ: Backlash (γ = 0), Backlash with
/// gain (γ > 0) or attenuation (γ < 0); keys a, bx, by, gamma_deg.
class TrapezoidRotationFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx ≤ a names bx, γ ≥ β names gamma_deg.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  bool piecewise_linear() const override { return true; }
  /// The parallelogram's area (2020:87).
  std::optional<FamilyArea> area_closed() const override;
  /// β = atan(by/(bx − a)) in degrees.
  std::vector<DerivedValue> derived() const override;

 private:
  TrapezoidRotationFamily(const FamilyInfo& info, FamilySpec spec);
  template <class V>
  CurvePoint<V> eval(V alpha) const;
  double a_, bx_, by_, gamma_, beta_, tan_beta_, tan_gamma_;
};

}  // namespace spmscan
