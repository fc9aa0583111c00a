// triangle_inverse.hpp: the Leaf on triangle pulses built as the inverse of (2020:40):
// (2020:43–45).
#pragma once

#include "family/family.hpp"
#include "family/pulse.hpp"

namespace spmscan {

/// x = bx·tri_s(α + Δα3), y = b̂y·[â/(â − bx)·tri_c(α + Δα1) + tri_s(α + Δα2)] (2020:43) with â,
/// b̂y of (2020:44) at α_a = aT/(4bx): y = 0 at x = a on the ascending branch and y = by at
/// x = bx. Zero shifts: gain for bx > 2a, attenuation for bx < 2a, no gain (backlash without
/// whiskers) at bx = 2a.
class TriangleInverseFamily final : public FamilyCurve {
 public:
  /// Builds the loop of a validated "triangle_inverse" spec; needs a < bx and non-vanishing
  /// denominators of (2020:43–44).
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  /// Ascending from α = −T/4 − Δα3, where x turns at −bx.
  double branch_start(Branch b) const override;
  double y_scale() const override { return by_; }
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override { return true; }
  /// (±bx, ±by) where x turns, exactly by (2020:44); y may overshoot ±by elsewhere (with Δα2,
  /// Δα3, and at the corner x = 0 with attenuation, bx < 2a).
  SaturationPoints saturation() const override;
  /// (2020:87) with β, γ of (2020:45) at zero shifts (then a parallelogram).
  std::optional<FamilyArea> area_closed() const override;
  /// α_a, â, b̂y (2020:44), and β, γ of (2020:45).
  std::vector<DerivedValue> derived() const override;

  /// x(α), y(α) of (2020:43).
  template <class V>
  CurvePoint<V> eval(V alpha) const {
    return {bx_ * tri_s<V>(alpha + d3_),
            by_hat_ * (k_ * tri_c<V>(alpha + d1_) + tri_s<V>(alpha + d2_))};
  }

 private:
  TriangleInverseFamily(const FamilySpec& spec, double a_hat, double by_hat);
  double a_, bx_, by_, d1_, d2_, d3_;
  double a_hat_, by_hat_, k_;  // â, b̂y and â/(â − bx)
};

}  // namespace spmscan
