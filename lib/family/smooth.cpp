// smooth.cpp: the "smooth" family — LoopParams by key, built into a Loop.
#include "family/smooth.hpp"

#include <numbers>

#include "model/properties.hpp"

namespace spmscan {

LoopParams smooth_params(const FamilySpec& s) {
  LoopParams p;
  p.a = s.get("a");
  p.bx = s.get("bx");
  p.by = s.get("by");
  p.m = s.get_int("m");
  p.n = s.get_int("n");
  p.dalpha1_rad = s.get("dalpha1_rad");
  p.dalpha2_rad = s.get("dalpha2_rad");
  p.dalpha3_rad = s.get("dalpha3_rad");
  p.rotation_theta_rad = s.get("rotation_theta_rad");
  p.skew_theta_rad = s.get("skew_theta_rad");
  p.skew_kappa_rad = s.get("skew_kappa_rad");
  p.x0 = s.get("x0");
  p.y0 = s.get("y0");
  p.y_power = s.get_int("y_power");
  p.y_abs = s.get("y_abs") != 0.0;
  return p;
}

FamilySpec smooth_spec(const LoopParams& p) {
  return {"smooth",
          {{"a", p.a},
           {"bx", p.bx},
           {"by", p.by},
           {"m", p.m},
           {"n", p.n},
           {"dalpha1_rad", p.dalpha1_rad},
           {"dalpha2_rad", p.dalpha2_rad},
           {"dalpha3_rad", p.dalpha3_rad},
           {"rotation_theta_rad", p.rotation_theta_rad},
           {"skew_theta_rad", p.skew_theta_rad},
           {"skew_kappa_rad", p.skew_kappa_rad},
           {"x0", p.x0},
           {"y0", p.y0},
           {"y_power", p.y_power},
           {"y_abs", p.y_abs ? 1.0 : 0.0}},
          {}};
}

Result<std::shared_ptr<const FamilyCurve>> SmoothFamily::make(const FamilySpec& spec) {
  auto loop = Loop::make(smooth_params(spec));
  if (!loop) return loop.error();
  return std::shared_ptr<const FamilyCurve>(
      new SmoothFamily(*family_by_name("smooth"), spec, loop.value()));
}

SaturationPoints SmoothFamily::saturation() const {
  // y = by·sin(α + Δα3) is highest at α = π/2 − Δα3 (the ascending branch's end).
  const double up = loop_.branch_start(Branch::kDescending);
  const double down = loop_.branch_start(Branch::kAscending) + 2.0 * std::numbers::pi;
  const CurvePoint<double> u = loop_.at(up), d = loop_.at(down);
  return {{up, u.x, u.y}, {down, d.x, d.y}};
}

std::optional<FamilyArea> SmoothFamily::area_closed() const {
  const auto a = spmscan::area_closed(loop_.params());
  if (!a) return std::nullopt;
  return FamilyArea{a->value, area_formula_name(a->formula)};
}

}  // namespace spmscan
