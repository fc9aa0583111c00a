// sum.hpp: the sum of loops (2020:27 with unit weights and powers) as the family "sum".
#pragma once

#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// x̄(α) = Σ x_i(α), ȳ(α) = Σ y_i(α) over the parts (2020:27, A = B = k = l = 1): how the 2020
/// paper adds two piecewise-linear loops into Backlash-Backlash-Backlash, shifted, three-level
/// and piecewise double and triple loops (Figs. 21–25, 30, 35), and what a decomposition
/// (Figs. 21–22) must add back up to.
class SumFamily final : public FamilyCurve {
 public:
  /// Builds every part; errors name the part by its path "/parts/i/…".
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);
  /// The sum of already-built curves, for code that composes loops (decompositions, shifted).
  static std::shared_ptr<const FamilyCurve> of(
      std::vector<std::shared_ptr<const FamilyCurve>> parts, FamilySpec spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  /// The branches of the first part.
  double branch_start(Branch b) const override { return parts_.front()->branch_start(b); }
  double y_scale() const override { return y_scale_; }
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override;
  SaturationPoints saturation() const override;

  /// The parts, built.
  const std::vector<std::shared_ptr<const FamilyCurve>>& parts() const { return parts_; }

 private:
  SumFamily(const FamilyInfo& info, FamilySpec spec,
            std::vector<std::shared_ptr<const FamilyCurve>> parts);
  std::vector<std::shared_ptr<const FamilyCurve>> parts_;
  double y_scale_ = 1.0;
};

}  // namespace spmscan
