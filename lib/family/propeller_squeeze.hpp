// propeller_squeeze.hpp: the Propeller squeezed at the origin by odd powers (2020:27, 69–71).
#pragma once

#include <memory>
#include <vector>

#include "family/family.hpp"
#include "model/loop.hpp"

namespace spmscan {

/// x̄ = A·x^k, ȳ = B·y^l of a smooth loop (2020:27, one term) with A = bx^(1−k), B = by^(1−l),
/// so that the saturation point stays at (bx, by); odd k, l squeeze the loop at the origin.
class PowerLoop final : public FamilyCurve {
 public:
  /// The powered loop under the family `info`.
  static std::shared_ptr<const FamilyCurve> of(const FamilyInfo& info, FamilySpec spec, Loop loop,
                                               int k, int l, std::vector<DerivedValue> derived);

  CurvePoint<double> at(double alpha) const override { return eval(loop_.at(alpha)); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(loop_.jet_at(alpha)); }
  double branch_start(Branch b) const override { return loop_.branch_start(b); }
  double y_scale() const override { return loop_.params().by; }
  /// Those of the loop: odd powers keep the order of x and of y.
  SaturationPoints saturation() const override;
  std::vector<DerivedValue> derived() const override { return derived_; }
  int sub_loops() const override { return 2; }

  /// A and B of (2020:27).
  double scale_x() const { return A_; }
  /// B of (2020:27).
  double scale_y() const { return B_; }

 private:
  PowerLoop(const FamilyInfo& info, FamilySpec spec, Loop loop, int k, int l,
            std::vector<DerivedValue> derived);
  template <class T>
  CurvePoint<T> eval(CurvePoint<T> p) const {
    return {A_ * ipow(p.x, k_), B_ * ipow(p.y, l_)};
  }
  Loop loop_;
  int k_, l_;
  double A_, B_;
  std::vector<DerivedValue> derived_;
};

/// α_d of (2020:69): ȳ(α_d) = by/2, i.e. sin α_d = (2·B·by^(l−1))^(−1/l) = 2^(−1/l).
double squeeze_alpha_d(int l);

/// The split a of (2020:71), the closed-form root of (2020:70) for k = 3.
double squeeze_split_k3(double ad, double A, double bx, int m, int n, double alpha_d);

/// "propeller_squeeze": a solved from (2020:70) so that the split at half height is a_d.
Result<std::shared_ptr<const FamilyCurve>> make_propeller_squeeze(const FamilySpec& spec);

}  // namespace spmscan
