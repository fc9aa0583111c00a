// trapezoid_frame.hpp: corners, saturation points and branches of loops whose kinks are known.
#pragma once

#include <vector>

#include "family/family.hpp"
#include "family/pulse.hpp"

namespace spmscan {

/// What a loop on pulses (or a polygon) knows exactly once its kinks are found: the corners in
/// α order from the lower saturation point, both saturation points, the branch starts.
struct CornerFrame {
  std::vector<AlphaPoint> corners;  ///< one period from branch_start(kAscending)
  SaturationPoints saturation;      ///< upper in [ascending, ascending + 2π), lower at + 2π
  double ascending_start = 0.0;     ///< α of the lower saturation point
  double descending_start = 0.0;    ///< α of the upper saturation point
  double y_scale = 1.0;             ///< the largest |y| of the loop
};

/// The α where trp_s(α + shift) (d = upper base) has its four corners, in [0, 2π).
std::vector<double> trp_s_corners(double shift, double d);
/// The α where trp_c(α + shift) has its four corners, in [0, 2π).
std::vector<double> trp_c_corners(double shift, double d);

/// The frame of c, whose kinks all lie among `candidates` (any α, any period offset; extra
/// values where c does not bend are dropped). Between corners y may be curved: its interior
/// extremes are found by bisection on dy/dα, so the saturation points are exact either way.
/// The upper one is the first α where y reaches its highest value coming from below, the lower
/// the first α after it where y reaches its lowest.
CornerFrame corner_frame(const Curve& c, const std::vector<double>& candidates);

/// A family curve whose corners, saturation and branches come from its CornerFrame.
class FramedCurve : public FamilyCurve {
 public:
  double branch_start(Branch b) const override {
    return b == Branch::kAscending ? frame_.ascending_start : frame_.descending_start;
  }
  double y_scale() const override { return frame_.y_scale; }
  std::vector<AlphaPoint> corners() const override { return frame_.corners; }
  SaturationPoints saturation() const override { return frame_.saturation; }

 protected:
  using FamilyCurve::FamilyCurve;
  /// Finds the frame from the candidate kinks; call once the curve can be evaluated.
  void set_frame(const std::vector<double>& candidates) {
    frame_ = corner_frame(*this, candidates);
  }

 private:
  CornerFrame frame_;
};

/// The loop on trapezoid pulses with D = 3d (d = T/4), the case the 2020 paper builds its gain,
/// rotation and hybrid loops on (2020:31): corners at odd multiples of T/8.
inline constexpr double kThreeToOneBase = kPulsePeriod / 4.0;

}  // namespace spmscan
