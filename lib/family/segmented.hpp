// segmented.hpp: the smooth loop sampled at k equal steps of α and joined by straight lines.
#pragma once

#include <memory>
#include <vector>

#include "family/trapezoid_frame.hpp"

namespace spmscan {

/// The family "segmented" (2020 §II.B, Fig. 10): the loop of its one part (the smooth loop
/// (2020:13)) taken at α_j = j·T/k, j = 0 … k − 1, and joined by straight segments, linear in α
/// between the samples; k even ≥ 4 (k = 12: a six-segment loop per branch).
class SegmentedFamily final : public FramedCurve {
 public:
  /// Builds the part (errors name "/parts/0/…") and samples it; an odd k names k.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  bool piecewise_linear() const override { return true; }
  /// The sampled loop.
  const FamilyCurve& part() const { return *part_; }

 private:
  SegmentedFamily(const FamilyInfo& info, FamilySpec spec, std::shared_ptr<const FamilyCurve> part);
  // The segment α lies on and the fraction of it covered.
  std::pair<std::size_t, double> locate(double alpha) const;
  std::shared_ptr<const FamilyCurve> part_;
  std::vector<CurvePoint<double>> vertices_;
  double step_;
};

}  // namespace spmscan
