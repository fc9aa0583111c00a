// hybrid.cpp: the families "hybrid" (2020:37) and "hybrid_general" (2020:38) and their areas.
#include "family/hybrid.hpp"

#include <cmath>
#include <numbers>

#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

std::optional<ParamError> check_bx(double a, double bx) {
  if (bx >= a) return std::nullopt;
  return check::bad("bx", bx, "bx ≥ a = " + check::num(a), "bx must not be below a");
}

DerivedValue beta_of(double theta_deg) {
  return {"beta_deg", 90.0 - theta_deg, "slope β = 90° − θ at the split point (2020:37)"};
}

}  // namespace

HybridFamily::HybridFamily(const FamilyInfo& info, FamilySpec spec)
    : FramedCurve(info, std::move(spec)),
      a_(this->spec().get("a")),
      bx_(this->spec().get("bx")),
      by_(this->spec().get("by")),
      tan_theta_(std::tan(this->spec().get("theta_deg") * kRadPerDeg)),
      n_(this->spec().get_int("n")) {
  set_frame(trp_s_corners(0.0, kThreeToOneBase));
}

Result<std::shared_ptr<const FamilyCurve>> HybridFamily::make(const FamilySpec& spec) {
  if (auto e = check_bx(spec.get("a"), spec.get("bx"))) return *e;
  return std::shared_ptr<const FamilyCurve>(new HybridFamily(*family_by_name("hybrid"), spec));
}

template <class V>
CurvePoint<V> HybridFamily::eval(V alpha) const {
  const V s = trp_s<V>(alpha, kThreeToOneBase), c = trp_c<V>(alpha, kThreeToOneBase);
  const V sn = ipow(s, n_);
  return {a_ * c + (bx_ - a_) * sn + by_ * tan_theta_ * (s - sn), by_ * s};  // (2020:31, 37)
}

CurvePoint<double> HybridFamily::at(double alpha) const {
  return eval(alpha);
}

CurvePoint<Jet> HybridFamily::jet_at(double alpha) const {
  return eval(Jet::variable(alpha));
}

std::optional<FamilyArea> HybridFamily::area_closed() const {
  return FamilyArea{4.0 * a_ * by_, "2020:88"};
}

std::vector<DerivedValue> HybridFamily::derived() const {
  return {beta_of(spec().get("theta_deg"))};
}

HybridGeneralFamily::HybridGeneralFamily(const FamilyInfo& info, FamilySpec spec)
    : FramedCurve(info, std::move(spec)),
      a_(this->spec().get("a")),
      bx_(this->spec().get("bx")),
      by_(this->spec().get("by")),
      tan_theta_(std::tan(this->spec().get("theta_deg") * kRadPerDeg)),
      tan_gamma_(std::tan(this->spec().get("gamma_deg") * kRadPerDeg)),
      tan_kappa_(std::tan(this->spec().get("kappa_deg") * kRadPerDeg)),
      n_(this->spec().get_int("n")),
      k_(this->spec().get_int("k")) {
  set_frame(trp_s_corners(0.0, kThreeToOneBase));
}

Result<std::shared_ptr<const FamilyCurve>> HybridGeneralFamily::make(const FamilySpec& spec) {
  if (auto e = check_bx(spec.get("a"), spec.get("bx"))) return *e;
  if (spec.get_int("k") % 2 != 0) {
    return check::bad("k", spec.get("k"), "an even integer 2 … 98",
                      "k is the even power of trp_s in the gain term (2020:38)");
  }
  return std::shared_ptr<const FamilyCurve>(
      new HybridGeneralFamily(*family_by_name("hybrid_general"), spec));
}

template <class V>
CurvePoint<V> HybridGeneralFamily::eval(V alpha) const {
  const V s = trp_s<V>(alpha, kThreeToOneBase), c = trp_c<V>(alpha, kThreeToOneBase);
  const V sn = ipow(s, n_);
  const double k = (bx_ - a_) * tan_kappa_ - bx_ * tan_gamma_;
  const V x = a_ * c + (bx_ - a_) * sn;  // (2020:31), m = 1
  return {x + tan_theta_ * (k + by_) * (s - sn),
          by_ * s + k * (s - sn) + a_ * tan_gamma_ * (c * ipow(s, k_) - sn)};  // (2020:38)
}

CurvePoint<double> HybridGeneralFamily::at(double alpha) const {
  return eval(alpha);
}

CurvePoint<Jet> HybridGeneralFamily::jet_at(double alpha) const {
  return eval(Jet::variable(alpha));
}

std::optional<FamilyArea> HybridGeneralFamily::area_closed() const {
  // (2020:89) as printed puts "+ by" inside the bracket it multiplies by [R·tanθ·tanγ + 1]; the
  // contour integral (2020:78) over the four pieces gives the whole sum K + by multiplied:
  //   S = 4a{(K + by)[R·tanθ·tanγ + 1] + (bx − a)(k/(n + k)·tanγ − tanκ)},
  //   R = k(n − 1)/((k + 1)(n + k)). Both agree when θ = 0 or γ = 0.
  const double n = n_, k = k_;
  const double kk = (bx_ - a_) * tan_kappa_ - bx_ * tan_gamma_;
  const double r = k * (n - 1.0) / ((k + 1.0) * (n + k));
  const double s = 4.0 * a_ *
                   ((kk + by_) * (r * tan_theta_ * tan_gamma_ + 1.0) +
                    (bx_ - a_) * (k / (n + k) * tan_gamma_ - tan_kappa_));
  return FamilyArea{s, "2020:89 (brackets corrected)"};
}

std::vector<DerivedValue> HybridGeneralFamily::derived() const {
  return {beta_of(spec().get("theta_deg"))};
}

}  // namespace spmscan
