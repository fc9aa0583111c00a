// backlash.cpp: the loop of (2020:47) — geometry, cross-field rules, corners, the area (2020:87).
#include "family/backlash.hpp"

#include <cmath>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

using check::bad;
using check::num;

namespace {

constexpr double kT = kPulsePeriod;
// Relative slack of the whisker rule, so that β computed from tanβ = by/(bx − a) and printed in
// degrees still counts as "no whiskers" rather than "negative whiskers".
constexpr double kWhiskerSlack = 1e-12;

}  // namespace

double BacklashShape::shift() const {
  if (relay()) return alpha_a();
  return alpha_a() * tan_beta / (tan_beta - tan_gamma);
}

double BacklashShape::d() const {
  if (relay()) return kT / 2.0;
  return kT * (bx * tan_beta - by) / (2.0 * bx * (tan_beta - tan_gamma));  // (2020:48)
}

std::pair<double, double> BacklashShape::rise() const {
  const double half = (kT - 2.0 * d()) / 4.0;  // half the rise (D − d)/2 of trp_s
  return {shift() - half, shift() + half};
}

Result<BacklashShape> check_backlash_shape(const BacklashShape& s, const char* beta_key,
                                           const char* gamma_key) {
  if (s.relay() && !(s.a <= s.bx)) {
    return bad("a", s.a, "a ≤ bx = " + num(s.bx),
               "the relay jumps at x = a inside the input range (whiskers of length bx − a)");
  }
  if (!s.relay()) {
    if (!(s.a < s.bx)) {
      return bad("a", s.a, "a < bx = " + num(s.bx), "the side of slope β crosses y = 0 at x = a");
    }
    const double need = s.by / (s.bx - s.a);  // tanβ of the loop without whiskers
    if (!(s.tan_beta >= need * (1.0 - kWhiskerSlack))) {
      const bool by_beta = *beta_key != '\0';
      return bad(by_beta ? beta_key : "a", by_beta ? std::atan(s.tan_beta) * kDegPerRad : s.a,
                 by_beta
                     ? "beta_deg ≥ atan(by/(bx − a)) = " + num(std::atan(need) * kDegPerRad) + "°"
                     : "a ≤ bx − by/tanβ = " + num(s.bx - s.by / s.tan_beta),
                 "whiskers of length ≥ 0 need (bx − a)·tanβ ≥ by, i.e. the trp_s shift of "
                 "(2020:47) at most d/2 of (2020:48)");
    }
  }
  if (!(s.amplitude() > 0.0)) {
    // The whisker lines y = x·tanγ ± (by − bx·tanγ) would cross: no loop.
    return bad(gamma_key, std::atan(s.tan_gamma) * kDegPerRad,
               "gamma_deg < atan(by/bx) = " + num(std::atan(s.by / s.bx) * kDegPerRad) + "°",
               "the whiskers of slope γ must pass below the saturation point (by > bx·tanγ)");
  }
  return s;
}

BacklashFamily::BacklashFamily(const FamilyInfo& info, FamilySpec spec, BacklashShape shape,
                               std::vector<DerivedValue> extra)
    : FamilyCurve(info, std::move(spec)),
      shape_(shape),
      shift_(shape.shift()),
      d_(shape.form == BacklashForm::kBacklash50
             ? kT * (shape.bx * shape.tan_beta - shape.by) / (2.0 * shape.bx * shape.tan_beta)
             : shape.d()),  // (2020:51) as printed for (50); (2020:48) otherwise
      extra_(std::move(extra)) {}

std::shared_ptr<const FamilyCurve> BacklashFamily::of(const FamilyInfo& info, FamilySpec spec,
                                                      BacklashShape shape,
                                                      std::vector<DerivedValue> extra) {
  return std::shared_ptr<const FamilyCurve>(
      new BacklashFamily(info, std::move(spec), shape, std::move(extra)));
}

double BacklashFamily::branch_start(Branch b) const {
  return b == Branch::kAscending ? -kT / 4.0 : kT / 4.0;
}

std::vector<AlphaPoint> BacklashFamily::corners() const {
  const BacklashShape& s = shape_;
  const double c = s.amplitude(), g = s.tan_gamma;
  const auto [r0, r1] = s.rise();
  const double x0 = s.bx * tri_s(r0), x1 = s.bx * tri_s(r1);
  // The ascending branch; the descending one is its image under (α, x, y) → (α + T/2, −x, −y).
  const AlphaPoint up[] = {{-kT / 4.0, -s.bx, -s.by},
                           {r0, x0, x0 * g - c},
                           {r1, x1, x1 * g + c},
                           {kT / 4.0, s.bx, s.by}};
  std::vector<AlphaPoint> all;
  for (const AlphaPoint& p : up)
    all.push_back(p);
  for (const AlphaPoint& p : up)
    all.push_back({p.alpha + kT / 2.0, -p.x, -p.y});
  return tidy_corners(std::move(all));
}

SaturationPoints BacklashFamily::saturation() const {
  return {{kT / 4.0, shape_.bx, shape_.by}, {3.0 * kT / 4.0, -shape_.bx, -shape_.by}};
}

FamilyArea backlash_area(const BacklashShape& s) {
  if (s.tan_gamma == 0.0) return {4.0 * s.a * s.by, "2020:88"};
  if (s.relay()) {
    // (2020:87) at β = 90°: tanβ/(tanβ − tanγ) → 1, sinβ·sinγ/sin(β − γ) → tanγ.
    return {4.0 * s.a * ((s.a - s.bx) * s.tan_gamma + s.by - s.a * s.tan_gamma), "2020:87"};
  }
  const double beta = std::atan(s.tan_beta), gamma = std::atan(s.tan_gamma);
  return {4.0 * s.a *
              (((s.a - s.bx) * s.tan_gamma + s.by) / (s.tan_beta - s.tan_gamma) * s.tan_beta -
               s.a * std::sin(beta) * std::sin(gamma) / std::sin(beta - gamma)),
          "2020:87"};
}

std::optional<FamilyArea> BacklashFamily::area_closed() const {
  return backlash_area(shape_);
}

std::vector<DerivedValue> BacklashFamily::derived() const {
  std::vector<DerivedValue> out{
      {"d", d_, "upper base d of the trp_s pulse (2020:48); T/2 for a relay"},
      {"alpha_a_rad", shape_.alpha_a(), "α_a = aT/(4bx), where x reaches a (2020:44)"},
      {"trp_shift_rad", shift_, "argument shift α_a·tanβ/(tanβ − tanγ) of trp_s (2020:47)"}};
  out.insert(out.end(), extra_.begin(), extra_.end());
  return out;
}

}  // namespace spmscan
