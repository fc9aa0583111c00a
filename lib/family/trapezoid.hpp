// trapezoid.hpp: loops on trapezoid pulses with phase shifts (2020:31–33) — the family "trapezoid".
#pragma once

#include "family/trapezoid_frame.hpp"
#include "model/jet.hpp"

namespace spmscan {

/// x(α) = â·trp_c^m(α + Δα1) + b̂x·trp_s^n(α + Δα2), y(α) = by·trp_s(α + Δα3) (2020:32) on pulses
/// of upper base d; with zero shifts and D = 3d it is (2020:31) with â = a, b̂x = bx − a.
struct TrapezoidShape {
  double a_hat;    ///< corrected split â (2020:33)
  double bx_hat;   ///< corrected saturation b̂x (2020:33)
  double by;       ///< saturation point, y
  int m;           ///< curvature power of trp_c
  int n;           ///< type power of trp_s: 1 Leaf (Backlash), even Crescent, odd ≥ 3 Classical
  double dalpha1;  ///< phase shift Δα1 of trp_c, rad
  double dalpha2;  ///< phase shift Δα2 of trp_s in x, rad
  double dalpha3;  ///< phase shift Δα3 of y, rad
  double d;        ///< upper base of the pulses (T = 2π)

  /// x(α), y(α) for double or Jet.
  template <class V>
  CurvePoint<V> at(V alpha) const {
    return {a_hat * ipow(trp_c<V>(alpha + dalpha1, d), m) +
                bx_hat * ipow(trp_s<V>(alpha + dalpha2, d), n),
            by * trp_s<V>(alpha + dalpha3, d)};
  }
  /// Every α where a pulse of x or y has a corner.
  std::vector<double> corner_candidates() const;
  /// ψ_b = α_b + Δα3 where y first reaches by: (D − d)/4, T/8 for D = 3d.
  double psi_b() const { return (kPulsePeriod - 2.0 * d) / 4.0; }
};

/// The inputs of (2020:33): the split point, the saturation point and the pulses.
struct TrapezoidInputs {
  double a;        ///< split point: x = a where y = 0 on the ascending branch
  double bx;       ///< saturation point, x: x = bx where y first reaches by
  double by;       ///< saturation point, y
  int m;           ///< power of trp_c
  int n;           ///< power of trp_s
  double dalpha1;  ///< Δα1, rad
  double dalpha2;  ///< Δα2, rad
  double dalpha3;  ///< Δα3, rad
  double d;        ///< upper base of the pulses
};

/// Solves (2020:33) for â, b̂x: x = a at α = −Δα3 (y = 0, ascending) and x = bx at
/// α_b = ψ_b − Δα3 (y first reaches by). Errors name dalpha1_rad when the system is singular.
Result<TrapezoidShape> trapezoid_shape(const TrapezoidInputs& in);

/// The family "trapezoid": (2020:32) with the corrected parameters (2020:33); keys a, bx, by,
/// m, n, dalpha1_rad, dalpha2_rad, dalpha3_rad, d_over_T.
class TrapezoidFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx < a and singular phase shifts are errors naming the key.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return shape_.at(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return shape_.at(Jet::variable(alpha)); }
  bool piecewise_linear() const override;
  /// (2020:88) S = 4a·by for zero shifts and D = 3d (any m, n: translational symmetry).
  std::optional<FamilyArea> area_closed() const override;
  /// â, b̂x and α_b.
  std::vector<DerivedValue> derived() const override;
  /// The pulse loop.
  const TrapezoidShape& shape() const { return shape_; }

 private:
  TrapezoidFamily(const FamilyInfo& info, FamilySpec spec, TrapezoidShape shape);
  TrapezoidShape shape_;
};

}  // namespace spmscan
