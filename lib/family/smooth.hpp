// smooth.hpp: the smooth loop (2020:13) as the family "smooth" — the base of compound loops.
#pragma once

#include "family/family.hpp"
#include "model/loop.hpp"

namespace spmscan {

/// The parameters of the "smooth" family: every key of the loop parameter object (LoopParams).
LoopParams smooth_params(const FamilySpec& spec);
/// The "smooth" spec of p.
FamilySpec smooth_spec(const LoopParams& p);

/// A smooth loop of the improved model and its derived forms (2020:13–30), as a family curve.
class SmoothFamily final : public FamilyCurve {
 public:
  /// Builds the loop; errors name the field as Loop::make does.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return loop_.at(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return loop_.jet_at(alpha); }
  double branch_start(Branch b) const override { return loop_.branch_start(b); }
  double y_scale() const override { return loop_.y_scale(); }
  SaturationPoints saturation() const override;
  std::optional<FamilyArea> area_closed() const override;
  const Loop* smooth_loop() const override { return &loop_; }

 private:
  SmoothFamily(const FamilyInfo& info, FamilySpec spec, Loop loop)
      : FamilyCurve(info, std::move(spec)), loop_(std::move(loop)) {}
  Loop loop_;
};

}  // namespace spmscan
