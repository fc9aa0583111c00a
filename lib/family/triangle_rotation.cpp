// triangle_rotation.cpp: the loop (2020:42) — gain set by rotating the coordinate system.
#include "family/triangle_rotation.hpp"

#include <cmath>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

constexpr double kT = kPulsePeriod;

}  // namespace

TriangleRotationFamily::TriangleRotationFamily(const FamilySpec& spec)
    : FamilyCurve(*family_by_name("triangle_rotation"), spec),
      a_(spec.get("a")),
      bx_(spec.get("bx")),
      by_(spec.get("by")),
      tan_gamma_(std::tan(spec.get("gamma_deg") * kRadPerDeg)) {
  const double ratio = by_ / (by_ - (bx_ - a_) * tan_gamma_);  // tanβ/(tanβ − tanγ)
  cx_ = 2.0 * a_ * ratio - bx_;
  cy_ = ((a_ + bx_) * tan_gamma_ - by_) * ratio;
}

Result<std::shared_ptr<const FamilyCurve>> TriangleRotationFamily::make(const FamilySpec& spec) {
  const double a = spec.get("a"), bx = spec.get("bx"), by = spec.get("by");
  const double g = spec.get("gamma_deg");
  if (!(a <= bx)) {
    return check::bad("a", a, "a ≤ bx = " + check::num(bx), "tanβ = by/(bx − a) must be > 0");
  }
  if (!(by > bx * std::tan(g * kRadPerDeg))) {
    return check::bad(
        "gamma_deg", g,
        "gamma_deg < atan(by/bx) = " + check::num(std::atan(by / bx) / kRadPerDeg) + "°",
        "the sides of slope γ must pass below the saturation point");
  }
  return std::shared_ptr<const FamilyCurve>(new TriangleRotationFamily(spec));
}

double TriangleRotationFamily::branch_start(Branch b) const {
  return b == Branch::kAscending ? -kT / 4.0 : kT / 4.0;
}

std::vector<AlphaPoint> TriangleRotationFamily::corners() const {
  std::vector<AlphaPoint> pts;
  for (int k = 0; k < 4; ++k) {
    const double al = -kT / 4.0 + k * kT / 4.0;
    const CurvePoint<double> p = at(al);
    pts.push_back({al, p.x, p.y});
  }
  return tidy_corners(std::move(pts));
}

SaturationPoints TriangleRotationFamily::saturation() const {
  return {{kT / 4.0, bx_, by_}, {3.0 * kT / 4.0, -bx_, -by_}};
}

std::optional<FamilyArea> TriangleRotationFamily::area_closed() const {
  const double S = 4.0 * a_ * (by_ - bx_ * tan_gamma_) * by_ / (by_ - (bx_ - a_) * tan_gamma_);
  return FamilyArea{S, tan_gamma_ == 0.0 ? "2020:88" : "2020:87"};
}

std::vector<DerivedValue> TriangleRotationFamily::derived() const {
  return {
      {"beta_deg", std::atan2(by_, bx_ - a_) / kRadPerDeg, "β from tanβ = by/(bx − a) (2020:42)"}};
}

}  // namespace spmscan
