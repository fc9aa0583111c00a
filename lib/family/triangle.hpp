// triangle.hpp: the loop on triangle pulses (2020:40) with the corrected â, b̂x of (2020:23).
#pragma once

#include "family/family.hpp"
#include "family/pulse.hpp"
#include "model/loop_params.hpp"

namespace spmscan {

/// The corrected â, b̂x of (2020:23) with sin, cos replaced by tri_s, tri_c (text after 2020:40):
/// they keep the split point (x = a where y = 0, ascending) and the saturation point (bx, by).
/// The error names dalpha1_rad when the common denominator vanishes.
Result<CorrectedParams> triangle_corrected(double a, double bx, int m, int n, double dalpha1,
                                           double dalpha2, double dalpha3);

/// x = â·tri_c^m(α + Δα1) + b̂x·tri_s^n(α + Δα2), y = by·tri_s(α + Δα3) (2020:40).
class TriangleFamily final : public FamilyCurve {
 public:
  /// Builds the loop of a validated "triangle" spec.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  /// Ascending from y = −by at α = −T/4 − Δα3.
  double branch_start(Branch b) const override;
  double y_scale() const override { return by_; }
  /// The kinks of the three pulses: tri_c^m at ±1, tri_s^n at ±1, tri_s of y at ±1.
  std::vector<AlphaPoint> corners() const override;
  /// m = n = 1: straight between the kinks.
  bool piecewise_linear() const override { return m_ == 1 && n_ == 1; }
  /// (±bx, ±by) at α = ±T/4 − Δα3, exactly by the correction.
  SaturationPoints saturation() const override;
  /// (2020:87) with β, γ of (2020:41) when the loop is a parallelogram with the split point on
  /// its side of slope β: m = n = 1, Δα2 = Δα3, 0 ≤ Δα1 − Δα3 < T/4.
  std::optional<FamilyArea> area_closed() const override;
  /// â, b̂x; for m = n = 1 also β, γ of (2020:41).
  std::vector<DerivedValue> derived() const override;

  /// x(α), y(α) of (2020:40).
  template <class V>
  CurvePoint<V> eval(V alpha) const {
    return {a_hat_ * ipow(tri_c<V>(alpha + d1_), m_) + bx_hat_ * ipow(tri_s<V>(alpha + d2_), n_),
            by_ * tri_s<V>(alpha + d3_)};
  }

 private:
  TriangleFamily(const FamilySpec& spec, CorrectedParams c);
  double by_;
  int m_, n_;
  double d1_, d2_, d3_;
  double a_hat_, bx_hat_;
};

}  // namespace spmscan
