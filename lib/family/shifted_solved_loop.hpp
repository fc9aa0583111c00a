// shifted_solved_loop.hpp: a compound family's curve built from another curve plus solved values.
#pragma once

#include <memory>
#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// A loop that is another family's curve (a sum of (2020:47) loops, a smooth loop) whose
/// parameters a compound family has solved from the paper's geometric conditions: it traces
/// that curve and reports the solved values and its number of sub-loops.
class SolvedLoop final : public FamilyCurve {
 public:
  /// The curve `inner` under the compound family `info` with its spec, solved values and
  /// sub-loop count.
  static std::shared_ptr<const FamilyCurve> of(const FamilyInfo& info, FamilySpec spec,
                                               std::shared_ptr<const FamilyCurve> inner,
                                               std::vector<DerivedValue> derived, int sub_loops);

  CurvePoint<double> at(double alpha) const override { return inner_->at(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return inner_->jet_at(alpha); }
  double branch_start(Branch b) const override { return inner_->branch_start(b); }
  double y_scale() const override { return inner_->y_scale(); }
  std::vector<AlphaPoint> corners() const override { return inner_->corners(); }
  bool piecewise_linear() const override { return inner_->piecewise_linear(); }
  SaturationPoints saturation() const override { return inner_->saturation(); }
  std::optional<FamilyArea> area_closed() const override { return inner_->area_closed(); }
  std::vector<DerivedValue> derived() const override { return derived_; }
  int sub_loops() const override { return sub_loops_; }
  const Loop* smooth_loop() const override { return inner_->smooth_loop(); }

  /// The curve it traces (e.g. the "sum" of the two (2020:47) loops).
  const FamilyCurve& inner() const { return *inner_; }

 private:
  SolvedLoop(const FamilyInfo& info, FamilySpec spec, std::shared_ptr<const FamilyCurve> inner,
             std::vector<DerivedValue> derived, int sub_loops)
      : FamilyCurve(info, std::move(spec)),
        inner_(std::move(inner)),
        derived_(std::move(derived)),
        sub_loops_(sub_loops) {}
  std::shared_ptr<const FamilyCurve> inner_;
  std::vector<DerivedValue> derived_;
  int sub_loops_;
};

}  // namespace spmscan
