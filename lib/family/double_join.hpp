// double_join.hpp: loops joined end to end in α — the double and triple loops (2020:62–66, 73).
#pragma once

#include <memory>
#include <vector>

#include "family/family.hpp"

namespace spmscan {

/// One stretch of a joined loop: over α ∈ [from, to) it traces part(k·α + phase) + shift.
struct JoinPiece {
  double from;   ///< first α of the stretch
  double to;     ///< end of the stretch (exclusive)
  int part;      ///< index into the parts
  double k;      ///< speed: ±2 for a double loop, ±3 for a triple (the sign: direction)
  double phase;  ///< the part's α at α = 0 of this stretch's line k·α + phase
  double sx;     ///< shift along x
  double sy;     ///< shift along y
};

/// Sub-loops traced one after another over α ∈ [0, 2π) and translated so that each begins
/// where the previous one ends: the curve is continuous, drawn "without lifting the pencil"
/// (2020 §II.C.1). Built by the double and triple families.
class JoinedLoop final : public FamilyCurve {
 public:
  /// Everything a joined loop is made of; `upper`, `lower` are the α of its saturation points.
  struct Layout {
    std::vector<std::shared_ptr<const FamilyCurve>> parts;  ///< the loops joined
    std::vector<JoinPiece> pieces;                          ///< in α order, covering [0, 2π)
    double upper;                                           ///< α of the highest point
    double lower;                                           ///< α of the lowest point
    int sub_loops;                                          ///< 2 double, 3 triple
    std::vector<DerivedValue> derived;                      ///< e.g. α_max (2020:64)
  };
  /// The joined loop of `layout` under the family `info`.
  static std::shared_ptr<const FamilyCurve> of(const FamilyInfo& info, FamilySpec spec,
                                               Layout layout);

  CurvePoint<double> at(double alpha) const override;
  CurvePoint<Jet> jet_at(double alpha) const override;
  /// Ascending from the lowest point, descending from the highest.
  double branch_start(Branch b) const override;
  double y_scale() const override { return y_scale_; }
  /// The joins and the parts' corners, in α order from branch_start(kAscending).
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override;
  SaturationPoints saturation() const override;
  std::vector<DerivedValue> derived() const override { return layout_.derived; }
  int sub_loops() const override { return layout_.sub_loops; }

  /// The α of every join (the stretches' ends), in [0, 2π).
  std::vector<double> joins() const;

 private:
  JoinedLoop(const FamilyInfo& info, FamilySpec spec, Layout layout);
  const JoinPiece& piece(double alpha) const;
  Layout layout_;
  double y_scale_;
};

/// The parts of a spec, built; errors name them by "/parts/i/…".
Result<std::vector<std::shared_ptr<const FamilyCurve>>> build_parts(const FamilySpec& spec);

/// "double_saturation": one loop joined to itself at its saturation point (2020:62 "0", 2020:63
/// "8").
Result<std::shared_ptr<const FamilyCurve>> make_double_saturation(const FamilySpec& spec);
/// "double_xmax": one loop joined to itself where x is largest (2020:64–66).
Result<std::shared_ptr<const FamilyCurve>> make_double_xmax(const FamilySpec& spec);

}  // namespace spmscan
