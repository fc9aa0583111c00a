// loop_props.cpp: `spmscan loop props` — the properties of a loop as one JSON object.
#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <numbers>

#include "commands.hpp"
#include "family/properties.hpp"
#include "model/composite.hpp"
#include "model/fourier.hpp"
#include "model/loop.hpp"
#include "model/properties.hpp"
#include "model/units.hpp"

namespace spmscan::cli {
namespace {

using ojson = nlohmann::ordered_json;

struct PropsOptions {
  std::string out = "-";
  bool compact = false;
};

ojson list(const Intercepts& s) {
  ojson v = ojson::array();
  for (int i = 0; i < s.count; ++i)
    v.push_back(s.value[i]);
  return v;
}

// A point of the loop, with rounding residue such as sin π ≈ 1.2e-16 (relative to the loop's
// size) printed as the exact 0 it stands for.
ojson point(const CurvePoint<double>& p, double scale) {
  auto clean = [scale](double v) { return std::abs(v) < 1e-12 * scale ? 0.0 : v; };
  return ojson::array({clean(p.x), clean(p.y)});
}

ojson spectrum(const FourierSeries& s, const char* method) {
  ojson a = ojson::array(), b = ojson::array();
  for (int k = 0; k <= s.order; ++k) {
    a.push_back(s.A[k]);
    b.push_back(s.B[k]);
  }
  return {{"A", a}, {"B", b}, {"order", s.order}, {"method", method}};
}

// Enough harmonics for x(α) exactly: a trigonometric polynomial of this degree.
int x_degree(const LoopParams& p) {
  return std::max(p.m, p.n);
}
int x_degree(const std::vector<CompositeTerm>& terms) {
  int d = 1;
  for (const auto& t : terms)
    d = std::max(d, t.x_power * x_degree(t.loop));
  return std::min(d, kMaxHarmonic);
}
FourierSeries numeric_spectrum(const Curve& c, int order) {
  // The DFT is exact below half the sample count; four samples per harmonic leave a margin.
  return fourier_numeric(c, order,
                         static_cast<int>(std::bit_ceil(unsigned(4 * order + 4) | 1024u)));
}

// The properties every curve has, found numerically; `by` normalizes H_y.
void numeric_props(const Curve& c, double by, ojson& j, ojson& methods) {
  j["x_intercepts"] = list(x_intercepts(c));
  j["y_intercepts"] = list(y_intercepts(c));
  j["coercivity"] = coercivity(c);
  methods["coercivity"] = "numeric: half the spread of the y = 0 crossings";
  j["remanence"] = remanence(c);
  methods["remanence"] = "numeric: half the spread of the x = 0 crossings";
  j["Hy_percent"] = hysteresis_percent(j["remanence"].get<double>(), by);
  const double s = area_contour(c);
  j["area"] = s;
  j["area_contour"] = s;
  j["area_formula"] = "numeric: contour integral ∮ x dy (2020:78)";
}

void linearization(const HarmonicLinearization& h, const char* method, ojson& j, ojson& methods) {
  j["q_by"] = h.q_by;
  j["qhat_by"] = h.qhat_by;
  j["q_bx"] = h.q_bx;
  j["qhat_bx"] = h.qhat_bx;
  j["amplitude"] = h.amplitude;
  j["phase_deg"] = h.phase_rad * kDegPerRad;
  methods["harmonic_linearization"] = method;
}

ojson plain_props(const LoopParams& p, ojson j) {
  const Loop loop = Loop::make(p).value();
  ojson methods;
  const bool plain_y = loop.harmonic_y();
  const bool untilted =
      p.rotation_theta_rad == 0.0 && p.skew_theta_rad == 0.0 && p.skew_kappa_rad == 0.0;
  const bool unshifted = p.dalpha1_rad == 0.0 && p.dalpha2_rad == 0.0 && p.dalpha3_rad == 0.0;

  j["type"] = loop_type_name(loop_type(p.n));
  j["corrected"] = {{"a", loop.corrected().a_hat}, {"bx", loop.corrected().bx_hat}};
  methods["corrected"] = "closed form (2020:23)";
  // σ = sin(α + Δα3) is 0 at the split points and ±1 at the saturation points; every tilt
  // kernel vanishes there, so the curve passes them exactly (Loop, 2020:23).
  const double d3 = p.dalpha3_rad, pi = std::numbers::pi;
  const double size = std::max({p.a, p.bx, p.by, std::abs(p.x0), std::abs(p.y0)});
  j["split_points"] = {point(loop.at(pi - d3), size), point(loop.at(-d3), size)};
  j["saturation_points"] = {point(loop.at(-pi / 2 - d3), size), point(loop.at(pi / 2 - d3), size)};
  methods["split_points"] = "by construction: α + Δα3 = π (−a) and 0 (+a)";
  methods["saturation_points"] = "by construction: α + Δα3 = −π/2 and π/2";

  numeric_props(loop, p.by, j, methods);
  if (p.y0 == 0.0 && plain_y) {
    j["coercivity"] = p.a;
    methods["coercivity"] = "closed form: the split point a (2020:23)";
  }
  const auto rc = remanence_closed(p);
  if (rc && untilted && plain_y && p.x0 == 0.0 && p.y0 == 0.0) {
    j["remanence_closed"] = *rc;
    j["remanence"] = *rc;
    j["Hy_percent"] = hysteresis_percent(*rc, p.by);
    methods["remanence"] = "closed form (1995:11), m = n";
  }
  methods["Hy_percent"] = "c/by·100 % (1995:12)";
  j["spontaneous_polarization"] = spontaneous_polarization(p);
  methods["spontaneous_polarization"] = "closed form by(1 − 1/n) (1995:14)";
  if (loop_type(p.n) == LoopType::kLeaf) {
    j["beta_deg"] = leaf_beta(p) * kDegPerRad;
    methods["beta_deg"] = "atan(by/bx) (1995 Table I)";
  }
  if (const auto s = area_closed(p)) {
    j["area"] = s->value;
    j["area_formula"] = area_formula_name(s->formula);
  }
  methods["area"] = j["area_formula"];

  const auto hc = harmonic_linearization_closed(p);
  if (hc && untilted && plain_y) {
    linearization(*hc, "closed form (1995:32, 37–39)", j, methods);
  } else {
    linearization(harmonic_linearization(loop), "quadrature (1995:31)", j, methods);
  }
  if (p.rotation_theta_rad == 0.0 && p.skew_theta_rad == 0.0) {
    j["fourier"] =
        spectrum(fourier_closed(p), unshifted ? "closed form (2020:6)" : "closed form (2020:25)");
  } else {
    j["fourier"] = spectrum(numeric_spectrum(loop, x_degree(p)), "numeric: DFT of x(α)");
  }
  methods["fourier"] = j["fourier"]["method"];
  j["methods"] = methods;
  return j;
}

ojson composite_props(const std::vector<CompositeTerm>& terms, ojson j) {
  const CompositeLoop c = CompositeLoop::make(terms).value();
  ojson methods;
  j["y_scale"] = c.y_scale();
  methods["y_scale"] = "max |ȳ(α)|, sampled: the by that normalizes H_y";
  numeric_props(c, c.y_scale(), j, methods);
  methods["Hy_percent"] = "c/y_scale·100 % (1995:12)";
  methods["area"] = j["area_formula"];
  linearization(harmonic_linearization(c), "quadrature (1995:31)", j, methods);
  j["fourier"] = spectrum(numeric_spectrum(c, x_degree(terms)), "numeric: DFT of x̄(α)");
  methods["fourier"] = j["fourier"]["method"];
  j["methods"] = methods;
  return j;
}

ojson alpha_point(const AlphaPoint& p) {
  return {{"alpha_rad", p.alpha}, {"x", p.x}, {"y", p.y}};
}

ojson alpha_points(const std::vector<AlphaPoint>& pts) {
  ojson v = ojson::array();
  for (const AlphaPoint& p : pts)
    v.push_back(alpha_point(p));
  return v;
}

// A half spread with no crossings is NaN, which JSON cannot hold: null.
ojson finite(double v) {
  return std::isfinite(v) ? ojson(v) : ojson(nullptr);
}

ojson family_props(const FamilyCurve& c, ojson j) {
  const FamilyProperties p = family_properties(c);
  const FamilyInfo& info = c.info();
  j["family"] = {{"name", info.name},
                 {"title", info.title},
                 {"equations", info.equations},
                 {"figure", info.figure}};
  j["sub_loops"] = p.sub_loops;
  ojson area;
  if (p.area_closed) {
    area["closed"] = {{"value", p.area_closed->value}, {"equation", p.area_closed->equation}};
  } else {
    area["closed"] = nullptr;
  }
  area["polygon"] = {
      {"value", p.area_polygon}, {"exact", p.polygon_exact}, {"vertices", p.polygon_vertices}};
  area["contour"] = {{"value", p.area_contour}, {"equation", "2020:78"}};
  j["area"] = std::move(area);
  j["corners"] = alpha_points(p.corners);
  j["split_points"] = alpha_points(p.split_points);
  j["saturation_points"] = {{"upper", alpha_point(p.saturation.upper)},
                            {"lower", alpha_point(p.saturation.lower)}};
  j["remanence_points"] = alpha_points(p.remanence_points);
  j["coercivity"] = finite(p.coercivity);
  j["remanence"] = finite(p.remanence);
  j["y_scale"] = c.y_scale();
  j["Hy_percent"] = finite(p.hysteresis_percent);
  ojson derived = ojson::array();
  for (const DerivedValue& d : p.derived)
    derived.push_back({{"key", d.key}, {"value", d.value}, {"meaning", d.meaning}});
  j["derived"] = std::move(derived);
  j["methods"] = {{"area",
                   "closed: the family's closed form; polygon: shoelace over the corners (exact "
                   "when piecewise linear) or over 65536 points with the corners inserted; "
                   "contour: ∮ x dy (2020:78) by the midpoint rule between corners, jumps as "
                   "straight segments"},
                  {"split_points", "crossings of y = 0, jumps crossing on their straight segment"},
                  {"remanence_points", "crossings of x = 0"},
                  {"coercivity", "half the spread of the split points' x"},
                  {"remanence", "half the spread of the remanence points' y"},
                  {"Hy_percent", "remanence/y_scale·100 % (1995:12)"},
                  {"saturation_points", "the family's own (exact or by search)"}};
  return j;
}

}  // namespace

void add_loop_props(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<PropsOptions>();
  CLI::App* sub = loop.add_subcommand("props", "the loop's properties, as one JSON object");
  sub->fallthrough();
  sub->footer(
      "Keys: params (echoed), type, corrected {a, bx} (2020:23), split_points, saturation_points,\n"
      "x_intercepts, y_intercepts, coercivity, remanence, remanence_closed (where 1995:11 holds),\n"
      "Hy_percent, spontaneous_polarization, beta_deg (Leaf), area, area_contour, area_formula,\n"
      "q_by, qhat_by, q_bx, qhat_bx, amplitude, phase_deg (harmonic linearization, 1995:29-39),\n"
      "fourier {A, B, order, method} with A[k], B[k] from k = 0 (x = A0/2 + Σ A_k cos kα + B_k\n"
      "sin kα), and methods: for each property, the closed form used or how it was computed.\n"
      "Closed forms are used where they exist, numeric methods otherwise. Composite loops\n"
      "(2020:27) get the numeric properties only, Hy normalized by max |ȳ| (y_scale).\n"
      "A family loop (--family NAME, or a \"family\" object) gets: family {name, title,\n"
      "equations, figure}, sub_loops, area {closed {value, equation} or null, polygon {value,\n"
      "exact, vertices}, contour {value, equation}}, corners, split_points, remanence_points\n"
      "[{alpha_rad, x, y}], saturation_points {upper, lower}, coercivity, remanence, y_scale,\n"
      "Hy_percent, derived [{key, value, meaning}] and methods.");
  sub->add_option("--out,-o", o->out, "output file, '-' for stdout [default -]")->type_name("FILE");
  sub->add_flag("--compact", o->compact, "print the JSON on one line instead of indented");
  sub->callback([o, &args] {
    const GivenLoop g = args.one_loop("props");
    ojson j;
    j["params"] = to_json(g.spec);
    if (const auto* p = std::get_if<LoopParams>(&g.spec)) {
      j = plain_props(*p, std::move(j));
    } else if (std::holds_alternative<FamilySpec>(g.spec)) {
      const auto c = std::dynamic_pointer_cast<const FamilyCurve>(make_curve(g.spec));
      j = family_props(*c, std::move(j));
    } else {
      j = composite_props(std::get<std::vector<CompositeTerm>>(g.spec), std::move(j));
    }
    write_output(o->out, j.dump(o->compact ? -1 : 2) + "\n");
  });
}

}  // namespace spmscan::cli
