// trapezoid.cpp: the corrected parameters (2020:33) and the family "trapezoid" (2020:31–33).
#include "family/trapezoid.hpp"

#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

std::vector<double> TrapezoidShape::corner_candidates() const {
  std::vector<double> c = trp_c_corners(dalpha1, d);
  for (double s : {dalpha2, dalpha3})
    for (double a : trp_s_corners(s, d))
      c.push_back(a);
  return c;
}

Result<TrapezoidShape> trapezoid_shape(const TrapezoidInputs& in) {
  TrapezoidShape s{in.a, in.bx, in.by, in.m, in.n, in.dalpha1, in.dalpha2, in.dalpha3, in.d};
  // (2020:33) is Cramer's rule for the two conditions, written in ψ = α + Δα3.
  const double psi_b = s.psi_b();
  const double c0 = ipow(trp_c(in.dalpha1 - in.dalpha3, in.d), in.m);
  const double s0 = ipow(trp_s(in.dalpha2 - in.dalpha3, in.d), in.n);
  const double cb = ipow(trp_c(psi_b + in.dalpha1 - in.dalpha3, in.d), in.m);
  const double sb = ipow(trp_s(psi_b + in.dalpha2 - in.dalpha3, in.d), in.n);
  const double det = c0 * sb - cb * s0;
  if (!(std::abs(det) > 1e-9)) {
    return check::bad("dalpha1_rad", in.dalpha1, "phase shifts for which (2020:33) is solvable",
                      "with Δα1 = " + check::num(in.dalpha1) + ", Δα2 = " + check::num(in.dalpha2) +
                          ", Δα3 = " + check::num(in.dalpha3) +
                          " the split point and the saturation point fix no â, b̂x");
  }
  s.a_hat = (in.a * sb - in.bx * s0) / det;
  s.bx_hat = (in.bx * c0 - in.a * cb) / det;
  return s;
}

TrapezoidFamily::TrapezoidFamily(const FamilyInfo& info, FamilySpec spec, TrapezoidShape shape)
    : FramedCurve(info, std::move(spec)), shape_(shape) {
  set_frame(shape_.corner_candidates());
}

Result<std::shared_ptr<const FamilyCurve>> TrapezoidFamily::make(const FamilySpec& spec) {
  const double a = spec.get("a"), bx = spec.get("bx");
  if (bx < a) {
    return check::bad("bx", bx, "bx ≥ a = " + check::num(a),
                      "bx must not be below a; bx = a is the rectangular loop");
  }
  auto shape = trapezoid_shape({a, bx, spec.get("by"), spec.get_int("m"), spec.get_int("n"),
                                spec.get("dalpha1_rad"), spec.get("dalpha2_rad"),
                                spec.get("dalpha3_rad"), spec.get("d_over_T") * kPulsePeriod});
  if (!shape) return shape.error();
  return std::shared_ptr<const FamilyCurve>(
      new TrapezoidFamily(*family_by_name("trapezoid"), spec, shape.value()));
}

bool TrapezoidFamily::piecewise_linear() const {
  // Straight pieces need n = 1 and a straight trp_c^m wherever the other pulses move: m = 1,
  // or zero shifts with d ≥ T/4 (trp_c is flat while y rises, y is flat while trp_c moves).
  const bool unshifted = shape_.dalpha1 == 0.0 && shape_.dalpha2 == 0.0 && shape_.dalpha3 == 0.0;
  return shape_.n == 1 && (shape_.m == 1 || (unshifted && shape_.d >= kThreeToOneBase));
}

std::optional<FamilyArea> TrapezoidFamily::area_closed() const {
  const FamilySpec& s = spec();
  const bool unshifted =
      s.get("dalpha1_rad") == 0.0 && s.get("dalpha2_rad") == 0.0 && s.get("dalpha3_rad") == 0.0;
  if (!unshifted || s.get("d_over_T") != 0.25) return std::nullopt;
  return FamilyArea{4.0 * s.get("a") * s.get("by"), "2020:88"};
}

std::vector<DerivedValue> TrapezoidFamily::derived() const {
  return {{"a_hat", shape_.a_hat, "corrected split â (2020:33)"},
          {"bx_hat", shape_.bx_hat, "corrected saturation b̂x (2020:33)"},
          {"alpha_b_rad", shape_.psi_b() - shape_.dalpha3,
           "α_b where y first reaches by and x = bx (2020:33): (D − d)/4 − Δα3"}};
}

}  // namespace spmscan
