// shifted.cpp: (2020:58–60) solved for the two (2020:47) loops, and the four shifted families.
#include "family/shifted.hpp"

#include <cmath>
#include <numbers>

#include "family/backlash.hpp"
#include "family/pulse.hpp"
#include "family/shifted_solve.hpp"
#include "family/shifted_solved_loop.hpp"
#include "family/sum.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

using check::num;

namespace {

constexpr double kT = kPulsePeriod;

// (2020:59): loop 1 reaches its upper base at the left end (a_h − w/2, h − w·tanγ/2) of the
// shifted segment; on loop 1's own x = x̄/2 its side of slope β1 passes (a1, 0) there.
double split_a1(const ShiftedGeometry& g, double b1y, double beta1) {
  const double t1 = std::tan(beta1), tg = std::tan(g.gamma);
  return ((g.a_h - g.w / 2.0) * (t1 - tg) + g.bx * tg - 2.0 * b1y) / (2.0 * t1);
}

// The trp_s pulse of a (2020:47) loop with x-saturation bx/2: its shift and upper base (2020:48).
struct Pulse {
  double shift, d;
};
Pulse part_pulse(double a, double bxp, double byp, double t1, double tg) {
  return {a * kT / (4.0 * bxp) * t1 / (t1 - tg), kT * (bxp * t1 - byp) / (2.0 * bxp * (t1 - tg))};
}

// Loop i of the sum as a "backlash_gain" curve. Built from its shape rather than by make_family:
// the parts of shifted loops often split left of the origin (a1 or a2 < 0, always for
// three-level loops), which (2020:47) allows but the backlash_gain table (a ≥ 0) does not.
Result<std::shared_ptr<const FamilyCurve>> shifted_loop(const FamilySpec& part, int i) {
  const BacklashShape shape{part.get("a"), part.get("bx"), part.get("by"),
                            std::tan(part.get("beta_deg") / kDegPerRad),
                            std::tan(part.get("gamma_deg") / kDegPerRad)};
  auto checked = check_backlash_shape(shape, "beta_deg", "gamma_deg");
  if (!checked) {
    ParamError e = checked.error();
    e.field = "/parts/" + std::to_string(i) + "/" + e.field;
    return e;
  }
  return BacklashFamily::of(*family_by_name("backlash_gain"), part, checked.value());
}

Result<std::shared_ptr<const FamilyCurve>> shifted_sum(const ShiftedGeometry& g,
                                                       const ShiftedSolution& s) {
  std::vector<std::shared_ptr<const FamilyCurve>> parts;
  FamilySpec sum{"sum", {}, {shifted_part(g, s, 1), shifted_part(g, s, 2)}};
  for (int i = 0; i < 2; ++i) {
    auto p = shifted_loop(sum.parts[static_cast<std::size_t>(i)], i);
    if (!p) return p.error();
    parts.push_back(p.value());
  }
  return SumFamily::of(std::move(parts), std::move(sum));
}

}  // namespace

FamilySpec shifted_part(const ShiftedGeometry& g, const ShiftedSolution& s, int i) {
  return {"backlash_gain",
          {{"a", i == 1 ? s.a1 : s.a2},
           {"bx", g.bx / 2.0},
           {"by", i == 1 ? s.b1y : g.by - s.b1y},
           {"beta_deg", s.beta1 * kDegPerRad},
           {"gamma_deg", g.gamma * kDegPerRad}},
          {}};
}

ShiftedPoints shifted_points(const ShiftedGeometry& g, const ShiftedSolution& s) {
  const double t1 = std::tan(s.beta1), tg = std::tan(g.gamma), bxp = g.bx / 2.0;
  const Pulse p1 = part_pulse(s.a1, bxp, s.b1y, t1, tg);
  const Pulse p2 = part_pulse(s.a2, bxp, g.by - s.b1y, t1, tg);
  // trp_s(α − shift) rises over shift ± (T − 2d)/4; its upper base lasts d.
  const double r1 = (kT - 2.0 * p1.d) / 4.0, r2 = (kT - 2.0 * p2.d) / 4.0;
  return {p1.shift + r1, p2.shift - r2, p2.shift + r2, g.a_h * kT / (4.0 * g.bx)};
}

Result<std::array<double, 3>> shifted_residuals(const ShiftedGeometry& g,
                                                const ShiftedSolution& s) {
  auto sum = shifted_sum(g, s);
  if (!sum) return sum.error();
  const FamilyCurve& c = *sum.value();
  const ShiftedPoints p = shifted_points(g, s);
  const CurvePoint<double> d1 = c.at(p.d1), e2 = c.at(p.e2_low), d2 = c.at(p.d2);
  return std::array<double, 3>{e2.x - d1.x - g.w, c.at(p.a_h).y - g.h,
                               (d2.y - e2.y) / (d2.x - e2.x) - std::tan(g.beta)};
}

Result<ShiftedSolution> solve_shifted(const ShiftedGeometry& g, const std::string& field) {
  const double tb = std::tan(g.beta), tg = std::tan(g.gamma);
  ShiftedSolution s{};
  s.a = g.a_h - g.h / tb + g.w / 2.0 * (tg / tb - 1.0);  // (2020:58)
  // The start: with separate sides each adds half its slope, tanβ = (tanβ1 + tanγ)/2; at a_h
  // loop 1 is on its upper whisker and loop 2 on its lower one; loop 2 leaves it at a_h + w/2.
  s.beta1 = std::atan(2.0 * tb - tg);
  s.b1y = (g.h + g.by - g.a_h * tg) / 2.0;
  const double x2 = (g.a_h + g.w / 2.0) / 2.0, b2y = g.by - s.b1y;
  s.a2 = x2 - (x2 * tg - b2y + g.bx / 2.0 * tg) / (2.0 * tb - tg);
  const auto with = [&](const Eigen::VectorXd& v) {
    ShiftedSolution t = s;
    t.a2 = v[0], t.b1y = v[1], t.beta1 = v[2];
    t.a1 = split_a1(g, t.b1y, t.beta1);
    return t;
  };
  ParamError last{field, num(g.w), "a geometry two (2020:47) loops can form", ""};
  const Equations eq = [&](const Eigen::VectorXd& v, Eigen::VectorXd& f) {
    const auto r = shifted_residuals(g, with(v));
    if (!r) {
      last.reason = "(2020:60): " + r.error().message();
      return false;
    }
    for (int i = 0; i < 3; ++i)
      f[i] = (*r)[static_cast<std::size_t>(i)];
    return true;
  };
  const double scale = std::max(g.bx, g.by);
  const auto v = solve_roots(eq, Eigen::Vector3d(s.a2, s.b1y, s.beta1), 1e-11 * scale);
  if (!v) {
    if (last.reason.empty()) last.reason = "(2020:60) has no solution near the start";
    return last;
  }
  return with(*v);
}

namespace {

ShiftedGeometry geometry(const FamilySpec& spec) {
  return {spec.get("w"),
          spec.get("h"),
          spec.get("beta_deg") / kDegPerRad,
          spec.get("gamma_deg") / kDegPerRad,
          spec.get("bx"),
          spec.get("by"),
          spec.get("a_h")};
}

// The solved sum under its family, with the solved values and what the family fixed.
Result<std::shared_ptr<const FamilyCurve>> build(const char* family, const FamilySpec& spec,
                                                 const ShiftedGeometry& g, int sub_loops,
                                                 const std::string& field,
                                                 std::vector<DerivedValue> fixed = {}) {
  if (!(std::tan(g.gamma) < std::tan(g.beta))) {
    return check::bad("gamma_deg", g.gamma * kDegPerRad, "gamma_deg < beta_deg",
                      "the whiskers must be flatter than the sides");
  }
  auto s = solve_shifted(g, field);
  if (!s) return s.error();
  auto sum = shifted_sum(g, s.value());
  if (!sum) return sum.error();
  std::vector<DerivedValue> derived{
      {"a", s->a, "split a of the sum (2020:58)"},
      {"a1", s->a1, "split a1 of loop 1 (2020:59)"},
      {"a2", s->a2, "split a2 of loop 2, solved from (2020:60)"},
      {"b1y", s->b1y, "saturation y of loop 1, solved from (2020:60)"},
      {"b2y", g.by - s->b1y, "saturation y of loop 2: by − b1y"},
      {"beta1_deg", s->beta1 * kDegPerRad,
       "slope β1 = β2 of the two loops, solved from (2020:60)"}};
  derived.insert(derived.end(), fixed.begin(), fixed.end());
  return SolvedLoop::of(*family_by_name(family), spec, sum.value(), std::move(derived), sub_loops);
}

// w of (2020:61): the shifted segments of both branches on one line through the origin.
double three_level_w(double a, double tb, double tg) {
  return 2.0 * a * tb / (tg - tb);
}

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_shifted(const FamilySpec& spec) {
  return build("shifted", spec, geometry(spec), 1, "w");
}

Result<std::shared_ptr<const FamilyCurve>> make_three_level(const FamilySpec& spec) {
  ShiftedGeometry g = geometry(spec);
  g.w = three_level_w(spec.get("a"), std::tan(g.beta), std::tan(g.gamma));
  // (2020:58) with (2020:61) leaves a_h − h/tanβ = 0: the first side of the ascending branch and
  // the second side of the descending one lie on one line (so do the other two), and only the
  // middle level, between the shifted segments at ±h, keeps a hysteresis.
  g.a_h = g.h / std::tan(g.beta);
  return build("three_level", spec, g, 1, "a",
               {{"w", g.w, "width w of the shifted segments (2020:61)"},
                {"a_h", g.a_h, "middle a_h = h/tanβ of the shifted segment: (2020:58) with (61)"}});
}

Result<std::shared_ptr<const FamilyCurve>> make_double_shifted(const FamilySpec& spec) {
  ShiftedGeometry g = geometry(spec);
  const double tb = std::tan(g.beta), tg = std::tan(g.gamma);
  const double joint = g.w * tg / 2.0;  // the shifted segment starts at the origin
  if (spec.get("bridge") == 0.0) {
    g.h = joint;
  } else if (!(g.h > joint)) {
    return check::bad("h", g.h, "h > w·tanγ/2 = " + num(joint),
                      "a bridge needs the shifted segment above the origin");
  }
  g.a_h = g.h / tb - g.w / 2.0 * (tg / tb - 1.0);  // (2020:58) with a = 0
  return build("double_shifted", spec, g, 2, "w",
               {{"h", g.h, "height of the shifted segment's middle"},
                {"a_h", g.a_h, "middle a_h of the shifted segment: (2020:58) with a = 0"}});
}

Result<std::shared_ptr<const FamilyCurve>> make_triple_shifted(const FamilySpec& spec) {
  ShiftedGeometry g = geometry(spec);
  const double a = spec.get("a"), tb = std::tan(g.beta), tg = std::tan(g.gamma);
  const double w61 = three_level_w(a, tb, tg);
  if (!(g.w > w61)) {
    return check::bad("w", g.w, "w > 2a·tanβ/(tanγ − tanβ) = " + num(w61),
                      "beyond (2020:61) the sides of the three-level loop open into outer loops");
  }
  if (!(g.h > 0.0)) {
    return check::bad("h", g.h, "h > 0",
                      "the middle loop must run clockwise against the outer ones to cross them");
  }
  g.a_h = a + g.h / tb - g.w / 2.0 * (tg / tb - 1.0);  // (2020:58) solved for a_h
  return build("triple_shifted", spec, g, 3, "w",
               {{"a_h", g.a_h, "middle a_h of the shifted segment from (2020:58)"}});
}

}  // namespace spmscan
