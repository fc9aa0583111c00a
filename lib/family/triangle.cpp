// triangle.cpp: the loop on triangle pulses (2020:40–41).
#include "family/triangle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/jet.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

constexpr double kT = kPulsePeriod;
// Below this |denominator| of (2020:23) â, b̂x blow up past any useful range (as for the smooth
// loop).
constexpr double kMinDenominator = 1e-9;

}  // namespace

Result<CorrectedParams> triangle_corrected(double a, double bx, int m, int n, double dalpha1,
                                           double dalpha2, double dalpha3) {
  const double d13 = dalpha1 - dalpha3, d23 = dalpha2 - dalpha3;
  const double s1 = ipow(tri_s(d13), m), c1 = ipow(tri_c(d13), m);
  const double s2 = ipow(tri_s(d23), n), c2 = ipow(tri_c(d23), n);
  const double den = s1 * s2 + c1 * c2;  // (2020:23) common denominator
  if (!(std::abs(den) >= kMinDenominator)) {
    return check::bad("dalpha1_rad", dalpha1,
                      "phase shifts with |tri_s^m(Δα1−Δα3)·tri_s^n(Δα2−Δα3) + "
                      "tri_c^m(Δα1−Δα3)·tri_c^n(Δα2−Δα3)| ≥ 1e-9",
                      "the (2020:23) denominator is " + check::num(den) + " with dalpha2_rad = " +
                          check::num(dalpha2) + ", dalpha3_rad = " + check::num(dalpha3));
  }
  return CorrectedParams{(a * c2 - bx * s2) / den, (a * s1 + bx * c1) / den};
}

TriangleFamily::TriangleFamily(const FamilySpec& spec, CorrectedParams c)
    : FamilyCurve(*family_by_name("triangle"), spec),
      by_(spec.get("by")),
      m_(spec.get_int("m")),
      n_(spec.get_int("n")),
      d1_(spec.get("dalpha1_rad")),
      d2_(spec.get("dalpha2_rad")),
      d3_(spec.get("dalpha3_rad")),
      a_hat_(c.a_hat),
      bx_hat_(c.bx_hat) {}

Result<std::shared_ptr<const FamilyCurve>> TriangleFamily::make(const FamilySpec& spec) {
  auto c =
      triangle_corrected(spec.get("a"), spec.get("bx"), spec.get_int("m"), spec.get_int("n"),
                         spec.get("dalpha1_rad"), spec.get("dalpha2_rad"), spec.get("dalpha3_rad"));
  if (!c) return c.error();
  return std::shared_ptr<const FamilyCurve>(new TriangleFamily(spec, c.value()));
}

double TriangleFamily::branch_start(Branch b) const {
  const double start = -kT / 4.0 - d3_;
  return b == Branch::kAscending ? start : start + kT / 2.0;
}

std::vector<AlphaPoint> TriangleFamily::corners() const {
  return triangle_pulse_corners(*this, branch_start(Branch::kAscending), d1_, d2_, d3_);
}

SaturationPoints TriangleFamily::saturation() const {
  const double up = branch_start(Branch::kDescending);
  const double down = branch_start(Branch::kAscending) + kT;
  const CurvePoint<double> u = at(up), d = at(down);
  return {{up, u.x, u.y}, {down, d.x, d.y}};
}

std::optional<FamilyArea> TriangleFamily::area_closed() const {
  // A parallelogram whose side of slope β holds the split point (a, 0).
  const double d13 = d1_ - d3_;
  if (!piecewise_linear() || d2_ != d3_ || !(d13 >= 0.0 && d13 < kT / 4.0)) return std::nullopt;
  const double a = spec().get("a"), bx = spec().get("bx");
  const double tb = by_ / (bx_hat_ - a_hat_), tg = by_ / (bx_hat_ + a_hat_);  // (2020:41)
  const double beta = std::atan(tb), gamma = std::atan(tg);
  const double S = 4.0 * a *
                   (((a - bx) * tg + by_) / (tb - tg) * tb -
                    a * std::sin(beta) * std::sin(gamma) / std::sin(beta - gamma));  // (2020:87)
  return FamilyArea{S, "2020:87"};
}

std::vector<DerivedValue> TriangleFamily::derived() const {
  std::vector<DerivedValue> out{{"a_hat", a_hat_, "corrected â (2020:23 on tri pulses)"},
                                {"bx_hat", bx_hat_, "corrected b̂x (2020:23 on tri pulses)"}};
  if (piecewise_linear()) {
    out.push_back({"beta_deg", std::atan2(by_, bx_hat_ - a_hat_) * kDegPerRad,
                   "slope β of the side ending at (bx, by): tanβ = by/(b̂x − â) (2020:41)"});
    out.push_back({"gamma_deg", std::atan2(by_, bx_hat_ + a_hat_) * kDegPerRad,
                   "gain γ of the side leaving (−bx, −by): tanγ = by/(b̂x + â) (2020:41)"});
  }
  return out;
}

}  // namespace spmscan
