// threshold.cpp: the threshold-element loop (2020:54–56) and its corners (Fig. 23).
#include "family/threshold.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "family/triangle_corners.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

namespace {

constexpr double kT = kPulsePeriod;

}  // namespace

ThresholdFamily::ThresholdFamily(const FamilySpec& spec, BacklashShape s)
    : FamilyCurve(*family_by_name("threshold"), spec), s_(s) {
  const double g = s.tan_gamma;
  if (s.relay()) {
    // β → 90°: the tanβ terms of (2020:54) dominate numerator and denominator.
    k_ = s.a / (s.a - s.bx), offset_ = 0.0, tf_ = 0.0;
  } else {
    const double q = (s.a - s.bx) * s.tan_beta + s.bx * g;  // denominator of (2020:54, 56)
    k_ = s.a * s.tan_beta / q;
    offset_ = (s.bx * g - s.by) / q;
    tf_ = 2.0 * (s.bx * g - s.by) / q;  // (2020:56)
  }
}

Result<std::shared_ptr<const FamilyCurve>> ThresholdFamily::make(const FamilySpec& spec) {
  const double beta = spec.get("beta_deg");
  BacklashShape s{
      spec.get("a"), spec.get("bx"), spec.get("by"),
      beta == 90.0 ? std::numeric_limits<double>::infinity() : std::tan(beta * kRadPerDeg),
      std::tan(spec.get("gamma_deg") * kRadPerDeg)};
  if (!(s.a < s.bx)) {
    return check::bad("a", s.a, "a < bx = " + check::num(s.bx),
                      "the denominator (a − bx)·tanβ + bx·tanγ of (2020:54) must stay < 0");
  }
  auto checked = check_backlash_shape(s, "beta_deg", "gamma_deg");
  if (!checked) return checked.error();
  return std::shared_ptr<const FamilyCurve>(new ThresholdFamily(spec, checked.value()));
}

double ThresholdFamily::branch_start(Branch b) const {
  return b == Branch::kAscending ? -kT / 4.0 : kT / 4.0;
}

bool ThresholdFamily::reproduces_47() const {
  // The step starts at x = (a·tanβ − c)/(tanβ − tanγ) of (47); u's kink is at x = 0.
  return s_.relay() ? s_.a >= 0.0 : s_.a * s_.tan_beta >= s_.amplitude();
}

std::vector<AlphaPoint> ThresholdFamily::corners() const {
  const double c = s_.amplitude(), g = s_.tan_gamma;
  std::vector<AlphaPoint> pts;
  auto emit = [&](double al, double h) {
    const double x = s_.bx * tri_s(al);
    pts.push_back({al, x, 2.0 * c * (h - 0.5) + g * x});
  };
  // u is linear on the quarters between its kinks −T/4, 0, T/4, T/2 (x turns at ±T/4).
  for (int k = 0; k < 4; ++k) {
    const double a0 = -kT / 4.0 + k * kT / 4.0, a1 = a0 + kT / 4.0;
    const double u0 = u_at(a0), u1 = u_at(a1);
    if (k % 2 == 0 || (u0 > 0.0 && u0 < tf_))
      emit(a0, tf_ > 0.0 ? std::clamp(u0 / tf_, 0.0, 1.0) : (u0 > 0.0 ? 1.0 : 0.0));
    if (u0 == u1) continue;
    // The step's ends in the order α meets them; at t_f = 0 both are the jump's limits.
    using Ends = std::array<std::pair<double, double>, 2>;
    const Ends rising{{{0.0, 0.0}, {tf_, 1.0}}}, falling{{{tf_, 1.0}, {0.0, 0.0}}};
    for (const auto& [target, h] : u1 > u0 ? rising : falling)
      if ((target - u0) * (target - u1) <= 0.0) emit(a0 + (target - u0) / (u1 - u0) * (a1 - a0), h);
  }
  return tidy_corners(std::move(pts));
}

SaturationPoints ThresholdFamily::saturation() const {
  return {{kT / 4.0, s_.bx, s_.by}, {3.0 * kT / 4.0, -s_.bx, -s_.by}};
}

std::optional<FamilyArea> ThresholdFamily::area_closed() const {
  if (!reproduces_47()) return std::nullopt;
  return backlash_area(s_);
}

std::vector<DerivedValue> ThresholdFamily::derived() const {
  return {{"t_f", tf_, "front of the real step H_r (2020:56); 0 at β = 90°"},
          {"fig23_kinks", reproduces_47() ? 0.0 : 1.0,
           "1: the step straddles x = 0 and adds the kinks of Fig. 23 (backlash-backlash)"}};
}

}  // namespace spmscan
