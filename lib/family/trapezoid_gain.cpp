// trapezoid_gain.cpp: the families "trapezoid_gain" (2020:34) and "backlash_backlash_gain"
// (2020:36).
#include "family/trapezoid_gain.hpp"

#include <cmath>
#include <numbers>

#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

// |v| with the right-hand slope at v = 0 (the side the pulse moves to).
double abs_right(double v) {
  return std::abs(v);
}
Jet abs_right(Jet v) {
  return v.v < 0.0 || (v.v == 0.0 && v.d < 0.0) ? -v : v;
}

std::optional<ParamError> check_bx(double a, double bx) {
  if (bx >= a) return std::nullopt;
  return check::bad("bx", bx, "bx ≥ a = " + check::num(a), "bx must not be below a");
}

}  // namespace

TrapezoidGainFamily::TrapezoidGainFamily(const FamilyInfo& info, FamilySpec spec,
                                         TrapezoidShape shape)
    : FramedCurve(info, std::move(spec)),
      shape_(shape),
      bx_(this->spec().get("bx")),
      tan_gamma_(std::tan(this->spec().get("gamma_deg") * kRadPerDeg)) {
  set_frame(shape_.corner_candidates());
}

Result<std::shared_ptr<const FamilyCurve>> TrapezoidGainFamily::make(const FamilySpec& spec) {
  const double a = spec.get("a"), bx = spec.get("bx");
  if (auto e = check_bx(a, bx)) return *e;
  auto shape = trapezoid_shape({a, bx, spec.get("by"), 1, 1, spec.get("dalpha1_rad"),
                                spec.get("dalpha2_rad"), spec.get("dalpha3_rad"), kThreeToOneBase});
  if (!shape) return shape.error();
  return std::shared_ptr<const FamilyCurve>(
      new TrapezoidGainFamily(*family_by_name("trapezoid_gain"), spec, shape.value()));
}

std::optional<FamilyArea> TrapezoidGainFamily::area_closed() const {
  const FamilySpec& s = spec();
  if (s.get("gamma_deg") != 0.0 || s.get("dalpha1_rad") != 0.0 || s.get("dalpha2_rad") != 0.0 ||
      s.get("dalpha3_rad") != 0.0)
    return std::nullopt;
  return FamilyArea{4.0 * s.get("a") * s.get("by"), "2020:88"};
}

std::vector<DerivedValue> TrapezoidGainFamily::derived() const {
  return {{"a_hat", shape_.a_hat, "corrected split â (2020:33)"},
          {"bx_hat", shape_.bx_hat, "corrected saturation b̂x (2020:33)"}};
}

BacklashBacklashGainFamily::BacklashBacklashGainFamily(const FamilyInfo& info, FamilySpec spec)
    : FramedCurve(info, std::move(spec)),
      a_(this->spec().get("a")),
      bx_(this->spec().get("bx")),
      by_(this->spec().get("by")),
      tan_gamma_(std::tan(this->spec().get("gamma_deg") * kRadPerDeg)) {
  // The corners of (2020:31) and the kinks of |trp_s| at its zeros α = 0, T/2.
  std::vector<double> c = trp_s_corners(0.0, kThreeToOneBase);
  c.push_back(0.0);
  c.push_back(kPulsePeriod / 2.0);
  set_frame(c);
}

template <class V>
CurvePoint<V> BacklashBacklashGainFamily::eval(V alpha) const {
  const V s = trp_s<V>(alpha, kThreeToOneBase), c = trp_c<V>(alpha, kThreeToOneBase);
  const V x = a_ * c + (bx_ - a_) * s;                             // (2020:31)
  return {x, by_ * s + a_ * tan_gamma_ * (c * abs_right(s) - s)};  // (2020:36)
}

CurvePoint<double> BacklashBacklashGainFamily::at(double alpha) const {
  return eval(alpha);
}

CurvePoint<Jet> BacklashBacklashGainFamily::jet_at(double alpha) const {
  return eval(Jet::variable(alpha));
}

Result<std::shared_ptr<const FamilyCurve>> BacklashBacklashGainFamily::make(
    const FamilySpec& spec) {
  if (auto e = check_bx(spec.get("a"), spec.get("bx"))) return *e;
  return std::shared_ptr<const FamilyCurve>(
      new BacklashBacklashGainFamily(*family_by_name("backlash_backlash_gain"), spec));
}

}  // namespace spmscan
