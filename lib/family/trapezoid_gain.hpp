// trapezoid_gain.hpp: gain/attenuation γ on loops on trapezoid pulses (2020:34, 2020:36).
#pragma once

#include "family/trapezoid.hpp"

namespace spmscan {

/// The family "trapezoid_gain" (2020:34, Fig. 14): the loop (2020:32–33) with m = n = 1, D = 3d,
/// plus the gain term ȳ = y + tanγ·[x − bx·trp_s(α + Δα3)]; keys a, bx, by, dalpha1_rad,
/// dalpha2_rad, dalpha3_rad, gamma_deg. γ > 0 gain, γ < 0 attenuation.
class TrapezoidGainFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx < a and singular phase shifts are errors naming the key.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  bool piecewise_linear() const override { return true; }
  /// (2020:88) S = 4a·by for γ = 0 and zero shifts.
  std::optional<FamilyArea> area_closed() const override;
  /// â, b̂x of (2020:33).
  std::vector<DerivedValue> derived() const override;

 private:
  TrapezoidGainFamily(const FamilyInfo& info, FamilySpec spec, TrapezoidShape shape);
  template <class V>
  CurvePoint<V> eval(V alpha) const {
    const CurvePoint<V> p = shape_.at(alpha);
    return {p.x, p.y + tan_gamma_ * (p.x - bx_ * trp_s<V>(alpha + shape_.dalpha3, shape_.d))};
  }
  TrapezoidShape shape_;
  double bx_;
  double tan_gamma_;
};

/// The family "backlash_backlash_gain" (2020:36, Fig. 16): Backlash-Backlash with gain, without
/// whiskers — (2020:31) with m = n = 1, D = 3d, zero shifts and
/// ȳ = y + a·tanγ·(trp_c·|trp_s| − trp_s); keys a, bx, by, gamma_deg.
class BacklashBacklashGainFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx < a is an error naming bx.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  bool piecewise_linear() const override { return true; }

 private:
  BacklashBacklashGainFamily(const FamilyInfo& info, FamilySpec spec);
  template <class V>
  CurvePoint<V> eval(V alpha) const;
  double a_, bx_, by_, tan_gamma_;
};

}  // namespace spmscan
