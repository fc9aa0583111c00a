// hybrid.hpp: hybrid loops on trapezoid pulses — straight and curved parts (2020:37–38).
#pragma once

#include "family/trapezoid_frame.hpp"

namespace spmscan {

/// The family "hybrid" (2020:37, Fig. 17): the hybrid Classical loop (2020:31) with m = 1,
/// zero shifts, D = 3d, tilted at the split point to β = 90° − θ by skew,
///   x̄ = x + by·tanθ·(trp_s − trp_s^n),  ȳ = y.
/// The paper prints sinθ; tanθ is what makes the slope at the split point β = 90° − θ and what
/// (2020:38) reduces to at γ = κ = 0. Keys a, bx, by, n, theta_deg.
class HybridFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx < a is an error naming bx.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  bool piecewise_linear() const override { return n_ == 1; }
  /// (2020:88) S = 4a·by: both branches are one curve shifted by 2a, whatever θ and n.
  std::optional<FamilyArea> area_closed() const override;
  /// β = 90° − θ.
  std::vector<DerivedValue> derived() const override;

 private:
  HybridFamily(const FamilyInfo& info, FamilySpec spec);
  template <class V>
  CurvePoint<V> eval(V alpha) const;
  double a_, bx_, by_, tan_theta_;
  int n_;
};

/// The family "hybrid_general" (2020:38, Fig. 18): hybrid Classical loops without whiskers with
/// a given slope β = 90° − θ at the split point, gain γ of the straight parts and curvature κ of
/// the curved ones (m = 1, zero shifts, D = 3d), with K = (bx − a)·tanκ − bx·tanγ:
///   x̄ = x + tanθ·(K + by)·(trp_s − trp_s^n),
///   ȳ = y + K·(trp_s − trp_s^n) + a·tanγ·(trp_c·trp_s^k − trp_s^n).
/// Keys a, bx, by, n (odd), k (even), theta_deg, gamma_deg, kappa_deg.
class HybridGeneralFamily final : public FramedCurve {
 public:
  /// Builds the loop; bx < a names bx, an odd k names k.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  bool piecewise_linear() const override { return n_ == 1 && tan_gamma_ == 0.0; }
  /// (2020:89) with its brackets corrected (see hybrid.cpp).
  std::optional<FamilyArea> area_closed() const override;
  /// β = 90° − θ.
  std::vector<DerivedValue> derived() const override;

 private:
  HybridGeneralFamily(const FamilyInfo& info, FamilySpec spec);
  template <class V>
  CurvePoint<V> eval(V alpha) const;
  double a_, bx_, by_, tan_theta_, tan_gamma_, tan_kappa_;
  int n_, k_;
};

}  // namespace spmscan
