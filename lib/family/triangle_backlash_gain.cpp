// triangle_backlash_gain.cpp: (2020:46) as a loop of (2020:47) evaluated by its own equation.
#include "family/triangle_backlash_gain.hpp"

#include <cmath>
#include <numbers>

#include "family/backlash.hpp"
#include "model/units.hpp"

namespace spmscan {

Result<std::shared_ptr<const FamilyCurve>> make_triangle_backlash_gain(const FamilySpec& spec) {
  BacklashShape s{spec.get("a"),
                  spec.get("bx"),
                  spec.get("by"),
                  std::tan(spec.get("beta_deg") * kRadPerDeg),
                  0.0,
                  BacklashForm::kTriangle46};
  s.tan_gamma = 2.0 * s.by / s.bx - s.tan_beta;  // 2by/bx = tanβ + tanγ (after 2020:46)
  auto checked = check_backlash_shape(s, "beta_deg", "beta_deg");
  if (!checked) return checked.error();
  return BacklashFamily::of(*family_by_name("triangle_backlash_gain"), spec, checked.value(),
                            {{"gamma_deg", std::atan(s.tan_gamma) / kRadPerDeg,
                              "γ from 2by/bx = tanβ + tanγ (2020:46)"}});
}

}  // namespace spmscan
