// triangle_inverse.cpp: the inverse Leaf on triangle pulses (2020:43–45).
#include "family/triangle_inverse.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

constexpr double kT = kPulsePeriod;
// Denominators of (2020:43–44) closer to 0 than this make â or b̂y useless.
constexpr double kMinDenominator = 1e-9;

ParamError singular(const FamilySpec& s, const char* what, double den) {
  return check::bad("dalpha1_rad", s.get("dalpha1_rad"),
                    "phase shifts and a, bx with a non-zero " + std::string(what),
                    "it is " + check::num(den) +
                        " with dalpha2_rad = " + check::num(s.get("dalpha2_rad")) +
                        ", dalpha3_rad = " + check::num(s.get("dalpha3_rad")));
}

}  // namespace

TriangleInverseFamily::TriangleInverseFamily(const FamilySpec& spec, double a_hat, double by_hat)
    : FamilyCurve(*family_by_name("triangle_inverse"), spec),
      a_(spec.get("a")),
      bx_(spec.get("bx")),
      by_(spec.get("by")),
      d1_(spec.get("dalpha1_rad")),
      d2_(spec.get("dalpha2_rad")),
      d3_(spec.get("dalpha3_rad")),
      a_hat_(a_hat),
      by_hat_(by_hat),
      k_(a_hat / (a_hat - bx_)) {}

Result<std::shared_ptr<const FamilyCurve>> TriangleInverseFamily::make(const FamilySpec& spec) {
  const double a = spec.get("a"), bx = spec.get("bx"), by = spec.get("by");
  if (!(a < bx)) return check::bad("a", a, "a < bx = " + check::num(bx), "split inside the range");
  const double d1 = spec.get("dalpha1_rad"), d2 = spec.get("dalpha2_rad");
  const double d3 = spec.get("dalpha3_rad");
  const double aa = a * kT / (4.0 * bx);  // α_a (2020:44)
  const double c1 = tri_c(aa + d1 - d3), s2 = tri_s(aa + d2 - d3);
  const double den_a = c1 + s2;
  if (!(std::abs(den_a) >= kMinDenominator)) return singular(spec, "denominator of â", den_a);
  const double den_b = c1 * tri_c(d2 - d3) + s2 * tri_s(d1 - d3);
  if (!(std::abs(den_b) >= kMinDenominator)) return singular(spec, "denominator of b̂y", den_b);
  const double a_hat = bx * s2 / den_a, by_hat = by * c1 / den_b;  // (2020:44)
  if (!(std::abs(a_hat - bx) >= kMinDenominator * bx)) {
    return singular(spec, "â − bx of (2020:43)", a_hat - bx);
  }
  return std::shared_ptr<const FamilyCurve>(new TriangleInverseFamily(spec, a_hat, by_hat));
}

std::vector<AlphaPoint> TriangleInverseFamily::corners() const {
  return triangle_pulse_corners(*this, branch_start(Branch::kAscending), d1_, d2_, d3_);
}

double TriangleInverseFamily::branch_start(Branch b) const {
  const double start = -kT / 4.0 - d3_;  // x = bx·tri_s(α + Δα3) at −bx
  return b == Branch::kAscending ? start : start + kT / 2.0;
}

SaturationPoints TriangleInverseFamily::saturation() const {
  // (2020:44) puts (bx, by) where x turns; the loop is odd: (α, x, y) → (α + T/2, −x, −y).
  const double up = branch_start(Branch::kDescending);
  return {{up, bx_, by_}, {up + kT / 2.0, -bx_, -by_}};
}

std::optional<FamilyArea> TriangleInverseFamily::area_closed() const {
  if (d1_ != 0.0 || d2_ != 0.0 || d3_ != 0.0) return std::nullopt;
  const double tb = by_hat_ / (bx_ - a_hat_);                                 // (2020:45)
  const double tg = by_hat_ * (bx_ - 2.0 * a_hat_) / (bx_ * (bx_ - a_hat_));  // (2020:45)
  if (tg == 0.0) return FamilyArea{4.0 * a_ * by_, "2020:88"};
  const double beta = std::atan(tb), gamma = std::atan(tg);
  const double S = 4.0 * a_ *
                   (((a_ - bx_) * tg + by_) / (tb - tg) * tb -
                    a_ * std::sin(beta) * std::sin(gamma) / std::sin(beta - gamma));  // (2020:87)
  return FamilyArea{S, "2020:87"};
}

std::vector<DerivedValue> TriangleInverseFamily::derived() const {
  return {
      {"alpha_a_rad", a_ * kT / (4.0 * bx_), "α_a = aT/(4bx), where x reaches a (2020:44)"},
      {"a_hat", a_hat_, "corrected â (2020:44)"},
      {"by_hat", by_hat_, "corrected b̂y (2020:44)"},
      {"beta_deg", std::atan2(by_hat_, bx_ - a_hat_) * kDegPerRad, "tanβ = b̂y/(bx − â) (2020:45)"},
      {"gamma_deg", std::atan2(by_hat_ * (bx_ - 2.0 * a_hat_), bx_ * (bx_ - a_hat_)) * kDegPerRad,
       "tanγ = b̂y·(bx − 2â)/(bx·(bx − â)) (2020:45)"}};
}

}  // namespace spmscan
