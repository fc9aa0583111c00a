// trapezoid_rotation.cpp: the family "trapezoid_rotation" (2020:35) and its area (2020:87).
#include "family/trapezoid_rotation.hpp"

#include <cmath>
#include <numbers>

#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {}  // namespace

TrapezoidRotationFamily::TrapezoidRotationFamily(const FamilyInfo& info, FamilySpec spec)
    : FramedCurve(info, std::move(spec)),
      a_(this->spec().get("a")),
      bx_(this->spec().get("bx")),
      by_(this->spec().get("by")),
      gamma_(this->spec().get("gamma_deg") * kRadPerDeg),
      beta_(std::atan2(by_, bx_ - a_)),
      tan_beta_(by_ / (bx_ - a_)),
      tan_gamma_(std::tan(gamma_)) {
  set_frame(trp_s_corners(0.0, kThreeToOneBase));
}

Result<std::shared_ptr<const FamilyCurve>> TrapezoidRotationFamily::make(const FamilySpec& spec) {
  const double a = spec.get("a"), bx = spec.get("bx"), by = spec.get("by");
  if (!(bx > a)) {
    return check::bad("bx", bx, "bx > a = " + check::num(a),
                      "bx must exceed a: tanβ = by/(bx − a) (2020:35)");
  }
  const double beta_deg = std::atan2(by, bx - a) / kRadPerDeg;
  if (!(spec.get("gamma_deg") < beta_deg)) {
    return check::bad("gamma_deg", spec.get("gamma_deg"), "gamma_deg < β = " + check::num(beta_deg),
                      "the gain γ must stay below the slope β = atan(by/(bx − a)) of the sides");
  }
  return std::shared_ptr<const FamilyCurve>(
      new TrapezoidRotationFamily(*family_by_name("trapezoid_rotation"), spec));
}

template <class V>
CurvePoint<V> TrapezoidRotationFamily::eval(V alpha) const {
  const V s = trp_s<V>(alpha, kThreeToOneBase), c = trp_c<V>(alpha, kThreeToOneBase);
  const V x =
      (a_ * tan_beta_ * c + (by_ - bx_ * tan_gamma_) * s) * (1.0 / (tan_beta_ - tan_gamma_));
  return {x, tan_beta_ * (x - a_ * c)};  // (2020:35)
}

CurvePoint<double> TrapezoidRotationFamily::at(double alpha) const {
  return eval(alpha);
}

CurvePoint<Jet> TrapezoidRotationFamily::jet_at(double alpha) const {
  return eval(Jet::variable(alpha));
}

std::optional<FamilyArea> TrapezoidRotationFamily::area_closed() const {
  const double s = 4.0 * a_ *
                   (((a_ - bx_) * tan_gamma_ + by_) / (tan_beta_ - tan_gamma_) * tan_beta_ -
                    a_ * std::sin(beta_) * std::sin(gamma_) / std::sin(beta_ - gamma_));
  return FamilyArea{s, "2020:87"};
}

std::vector<DerivedValue> TrapezoidRotationFamily::derived() const {
  return {{"beta_deg", beta_ / kRadPerDeg, "slope β of the sides, tanβ = by/(bx − a) (2020:35)"}};
}

}  // namespace spmscan
