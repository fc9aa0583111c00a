// propeller_split.hpp: loops split along y as well as x (2020:67–68, 76–77; Figs. 28, 33).
#pragma once

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// The coefficients of a loop split along both axes, m = 1 (2020:2 with the splitting curve
/// x₂ = a_x·cos α, y₂ = a_y·cos α).
struct SplitCoefficients {
  double ax;  ///< horizontal split a_x
  double bx;  ///< b̂x, the amplitude of sinⁿ α in x
  double ay;  ///< vertical split a_y
  double by;  ///< b̂y, the amplitude of sin α in y
  int n;      ///< type power n
};

/// x(α) = a_x·cos α + b̂x·sinⁿ α, y(α) = a_y·cos α + b̂y·sin α (2020:76 with m = 1): the
/// Propeller of (2020:67–68) (vertical split only) and the triple loop of (2020:76–77).
class SplitLoop final : public FamilyCurve {
 public:
  /// The loop of c under the family `info`, with its solved values and sub-loop count.
  static std::shared_ptr<const FamilyCurve> of(const FamilyInfo& info, FamilySpec spec,
                                               SplitCoefficients c,
                                               std::vector<DerivedValue> derived, int sub_loops);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  /// y = R·sin(α + φ): ascending from α = −π/2 − φ, descending from π/2 − φ.
  double branch_start(Branch b) const override;
  double y_scale() const override { return std::hypot(c_.ay, c_.by); }
  SaturationPoints saturation() const override;
  std::vector<DerivedValue> derived() const override { return derived_; }
  int sub_loops() const override { return sub_loops_; }

  /// The coefficients.
  const SplitCoefficients& coefficients() const { return c_; }

 private:
  SplitLoop(const FamilyInfo& info, FamilySpec spec, SplitCoefficients c,
            std::vector<DerivedValue> derived, int sub_loops)
      : FamilyCurve(info, std::move(spec)),
        c_(c),
        derived_(std::move(derived)),
        sub_loops_(sub_loops) {}
  template <class T>
  CurvePoint<T> eval(T alpha) const {
    using std::cos, std::sin;
    const T c = cos(alpha), s = sin(alpha);
    return {c_.ax * c + c_.bx * ipow(s, c_.n), c_.ay * c + c_.by * s};
  }
  SplitCoefficients c_;
  std::vector<DerivedValue> derived_;
  int sub_loops_;
};

/// The half-height points of (2020:67): α_d1 (ascending, + root) and α_d2 (descending, − root)
/// where a_y·cos α + by·sin α = by/2.
std::pair<double, double> propeller_alpha_d(double ay, double by);

/// "propeller_split": a_y solved from (2020:68) so the split at half height is a_d.
Result<std::shared_ptr<const FamilyCurve>> make_propeller_split(const FamilySpec& spec);

}  // namespace spmscan
