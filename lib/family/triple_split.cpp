// triple_split.cpp: the coefficients of (2020:77) and the family "triple_split".
#include "family/triple_split.hpp"

#include <cmath>

#include "family/triple_crossings.hpp"
#include "model/param_check.hpp"

namespace spmscan {

SplitCoefficients triple_split_coefficients(double a, double bx, double by, int n, double aa) {
  const double s = std::sin(aa), c = std::cos(aa);
  const double q = std::pow(s, n + 1) + std::pow(c, n + 1);
  return {(a * std::pow(c, n) - bx * std::pow(s, n)) / q, (a * s + bx * c) / q, -by * s, by * c, n};
}

Result<std::shared_ptr<const FamilyCurve>> make_triple_split(const FamilySpec& spec) {
  const double aa = spec.get("alpha_a_rad");
  const SplitCoefficients c = triple_split_coefficients(spec.get("a"), spec.get("bx"),
                                                        spec.get("by"), spec.get_int("n"), aa);
  // sinⁿ⁺¹ + cosⁿ⁺¹ is positive for odd n; for even n it vanishes at α_a = −π/4 + kπ.
  if (!std::isfinite(c.ax) || !std::isfinite(c.bx) ||
      std::abs(std::pow(std::sin(aa), c.n + 1) + std::pow(std::cos(aa), c.n + 1)) < 1e-9) {
    return check::bad("alpha_a_rad", aa, "sinⁿ⁺¹ α_a + cosⁿ⁺¹ α_a ≠ 0", "the divisor of (2020:77)");
  }
  std::vector<DerivedValue> derived{{"a_x", c.ax, "horizontal split a_x (2020:77)"},
                                    {"bx_hat", c.bx, "b̂x (2020:77)"},
                                    {"a_y", c.ay, "vertical split a_y = −by·sin α_a (2020:77)"},
                                    {"by_hat", c.by, "b̂y = by·cos α_a (2020:77)"}};
  const FamilyInfo& info = *family_by_name("triple_split");
  const auto probe = SplitLoop::of(info, spec, c, {}, 1);
  return SplitLoop::of(info, spec, c, std::move(derived),
                       1 + static_cast<int>(branch_crossings(*probe).size()));
}

}  // namespace spmscan
