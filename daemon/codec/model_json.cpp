// model_json.cpp: the model profile's JSON — loops of every invertible form, minor-loop laws.
#include "codec/model_json.hpp"

#include "codec/fields.hpp"
#include "hce/axis.hpp"
#include "hce/creep.hpp"
#include "model/loop.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::api {

using config::Fields;
using config::refuse;
using nlohmann::json;

namespace {

constexpr const char* kAxes[2] = {"x", "y"};
constexpr const char* kLawNames[3] = {"scaled", "congruent", "table"};  // MinorLoopLaw order
constexpr const char* kCreepLawNames[1] = {"log"};             // engine::CreepLaw order

// A family loop: validated, built, and inverted once by the HCE (which refuses double and
// triple loops and branches that are not one-to-one); its linear equivalent spans the range.
AxisLoop read_family_loop(const json& j, const std::string& path) {
  auto spec = family_spec_from_json(j, path);
  if (!spec) throw config::FieldError{spec.error()};
  auto curve = make_family(spec.value(), path);
  if (!curve) throw config::FieldError{curve.error()};
  auto axis = HceAxis::make(*curve.value());
  if (!axis) {
    const ParamError& e = axis.error();
    const std::string at = config::child_path(path, e.field.empty() ? "family" : e.field);
    throw config::FieldError{
        ParamError{at, e.value, "a loop the HCE can invert: " + e.allowed, e.reason}};
  }
  const SaturationPoints sat = curve.value()->saturation();
  AxisLoop out;
  out.family = spec.value();
  out.loop.a = 0.0;
  out.loop.x0 = 0.5 * (sat.upper.x + sat.lower.x);
  out.loop.bx = 0.5 * std::abs(sat.upper.x - sat.lower.x);
  out.loop.y0 = 0.5 * (axis->y_max() + axis->y_min());
  out.loop.by = 0.5 * (axis->y_max() - axis->y_min());
  return out;
}

}  // namespace

AxisLoop read_loop(const json& j, const std::string& path) {
  if (j.is_object() && j.contains("family")) return read_family_loop(j, path);
  auto p = loop_params_from_json(j, path);
  if (!p) throw config::FieldError{p.error()};
  // The HCE inverts the loop in closed form: refuse what it cannot invert here, by path.
  auto loop = Loop::make(p.value());
  if (!loop)
    throw config::FieldError{ParamError{path, j.dump(), "a valid loop", loop.error().message()}};
  if (auto ok = HceAxis::invertible(loop.value()); !ok) {
    throw config::FieldError{ParamError{
        path, j.dump(), "a loop the HCE can invert (harmonic y, odd n)", ok.error().message()}};
  }
  return {p.value(), std::nullopt};
}

json loop_json(const LoopParams& loop, const std::optional<FamilySpec>& family) {
  return family ? to_json(*family) : to_json(loop);
}

namespace {

// The table law's {"amplitude": [r…], "ratio": [q…]} (lib/hce/minor_law.hpp MinorSplitTable).
void read_split_table(const json& j, const std::string& path, MinorSplitTable& out) {
  if (!j.is_object()) refuse(path, j, "an object {amplitude, ratio}", "wrong type");
  Fields f(j, path);
  MinorSplitTable t;
  const char* names[2] = {"amplitude", "ratio"};
  std::array<double, MinorSplitTable::kMaxKnots>* dest[2] = {&t.amplitude, &t.ratio};
  for (int m = 0; m < 2; ++m) {
    const json& a = config::required(f, names[m], "an array of 1 … 8 numbers");
    const std::string at = f.path(names[m]);
    if (!a.is_array() || a.empty() || a.size() > MinorSplitTable::kMaxKnots) {
      refuse(at, a, "an array of 1 … 8 numbers", "wrong type or length");
    }
    if (m == 1 && static_cast<int>(a.size()) != t.knots) {
      refuse(at, a, "as many ratios as amplitudes", "length differs");
    }
    t.knots = static_cast<int>(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!a[k].is_number()) refuse(at + "/" + std::to_string(k), a[k], "a number", "wrong type");
      (*dest[m])[k] = a[k].get<double>();
    }
  }
  f.finish();
  if (auto ok = check_table(t, path, true); !ok) throw config::FieldError{ok.error()};
  out = t;
}

json split_table_json(const MinorSplitTable& t) {
  json a = json::array(), r = json::array();
  for (int k = 0; k < t.knots; ++k) {
    a.push_back(t.amplitude[static_cast<std::size_t>(k)]);
    r.push_back(t.ratio[static_cast<std::size_t>(k)]);
  }
  return {{"amplitude", a}, {"ratio", r}};
}

}  // namespace

void read_minor_loop(const json& j, const std::string& path, HceOptions& out) {
  if (!j.is_object()) refuse(path, j, "an object {law, p, table}", "wrong type");
  Fields f(j, path);
  std::string law = kLawNames[static_cast<int>(out.minor_loops)];
  f.string("law", law, {kLawNames[0], kLawNames[1], kLawNames[2]});
  out.minor_loops = law == kLawNames[1]   ? MinorLoopLaw::kCongruent
                    : law == kLawNames[2] ? MinorLoopLaw::kTable
                                          : MinorLoopLaw::kScaled;
  f.number("p", out.minor_split_exponent, kMinSplitExponent, kMaxSplitExponent);
  if (const json* t = f.get("table"); t != nullptr && !t->is_null()) {
    read_split_table(*t, f.path("table"), out.split_table);
  }
  if (out.minor_loops == MinorLoopLaw::kTable && out.split_table.knots == 0) {
    refuse(f.path("table"), j.value("table", json()), "a table {amplitude, ratio}",
           "the table law needs its table");
  }
  f.finish();
}

json minor_loop_json(const HceOptions& o) {
  json j{{"law", kLawNames[static_cast<int>(o.minor_loops)]}, {"p", o.minor_split_exponent}};
  if (o.split_table.knots > 0) j["table"] = split_table_json(o.split_table);  // when there is one
  return j;
}

void read_creep_axis(const json& j, const std::string& path,
                     std::optional<engine::CreepSettings>& out) {
  if (j.is_null()) {
    out.reset();
    return;
  }
  if (!j.is_object())
    refuse(path, j, "null (off) or an object {law, gamma_per_decade, t0_s, horizon_s}",
           "wrong type");
  engine::CreepSettings c = out.value_or(engine::CreepSettings{});
  Fields f(j, path);
  std::string law = kCreepLawNames[static_cast<int>(c.law)];
  f.string("law", law, {kCreepLawNames[0]});
  c.law = engine::CreepLaw::kLog;
  f.number("gamma_per_decade", c.gamma_per_decade, kMinCreepGamma, kMaxCreepGamma);
  f.number("t0_s", c.t0_s, kMinCreepT0, kMaxCreepT0, "s");
  f.number("horizon_s", c.horizon_s, kMinCreepHorizon, kMaxCreepHorizon, "s");
  f.finish();
  // The cross-field rule and anything else CreepModel refuses, at its member's path.
  CreepParams p;
  p.gamma_per_decade = c.gamma_per_decade;
  p.t0_s = c.t0_s;
  p.horizon_s = c.horizon_s;
  if (auto m = CreepModel::make(p); !m) {
    ParamError e = m.error();
    e.field = config::child_path(path, e.field);
    throw config::FieldError{e};
  }
  out = c;
}

json creep_axis_json(const std::optional<engine::CreepSettings>& c) {
  if (!c) return nullptr;
  return {{"law", kCreepLawNames[static_cast<int>(c->law)]},
          {"gamma_per_decade", c->gamma_per_decade},
          {"t0_s", c->t0_s},
          {"horizon_s", c->horizon_s}};
}

namespace {

// The members a profile and the model share: x, y, minor_split_exponent, minor_loops, creep.
void read_axes(Fields& f, std::array<LoopParams, 2>& loops,
               std::array<std::optional<FamilySpec>, 2>& families, std::array<HceOptions, 2>& hce,
               std::array<std::optional<engine::CreepSettings>, 2>& creep) {
  for (int i = 0; i < 2; ++i) {
    if (const json* v = f.get(kAxes[i])) {
      AxisLoop a = read_loop(*v, f.path(kAxes[i]));
      loops[i] = a.loop;
      families[i] = a.family;
    }
  }
  if (f.has("minor_split_exponent")) {  // p of both axes (the form before minor_loops)
    double p = hce[0].minor_split_exponent;
    f.number("minor_split_exponent", p, kMinSplitExponent, kMaxSplitExponent);
    hce[0].minor_split_exponent = hce[1].minor_split_exponent = p;
  }
  if (const json* m = f.object("minor_loops")) {
    Fields mf(*m, f.path("minor_loops"));
    for (int i = 0; i < 2; ++i) {
      if (const json* v = mf.get(kAxes[i])) read_minor_loop(*v, mf.path(kAxes[i]), hce[i]);
    }
    mf.finish();
  }
  if (const json* c = f.get("creep")) {  // null: both axes off; else per axis, absent unchanged
    if (c->is_null()) {
      creep = {};
    } else {
      if (!c->is_object()) refuse(f.path("creep"), *c, "null or an object {x, y}", "wrong type");
      Fields cf(*c, f.path("creep"));
      for (int i = 0; i < 2; ++i) {
        if (const json* v = cf.get(kAxes[i])) read_creep_axis(*v, cf.path(kAxes[i]), creep[i]);
      }
      cf.finish();
    }
  }
}

json axes_json(const std::array<LoopParams, 2>& loops,
               const std::array<std::optional<FamilySpec>, 2>& families,
               const std::array<HceOptions, 2>& hce,
               const std::array<std::optional<engine::CreepSettings>, 2>& creep) {
  return {{"x", loop_json(loops[0], families[0])},
          {"y", loop_json(loops[1], families[1])},
          {"minor_loops", {{"x", minor_loop_json(hce[0])}, {"y", minor_loop_json(hce[1])}}},
          {"minor_split_exponent", hce[0].minor_split_exponent},
          {"creep", {{"x", creep_axis_json(creep[0])}, {"y", creep_axis_json(creep[1])}}}};
}

}  // namespace

void read_profile(const json& j, const std::string& path, config::ModelProfile& out) {
  Fields f(j, path);
  read_axes(f, out.loops, out.families, out.hce, out.creep);
  f.string("description", out.description);
  f.finish();
}

json profile_json(const config::ModelProfile& p) {
  json j = axes_json(p.loops, p.families, p.hce, p.creep);
  j["description"] = p.description;
  return j;
}

void read_model(const json& j, const std::string& path, engine::Settings& out) {
  Fields f(j, path);
  read_axes(f, out.loops, out.families, out.hce, out.creep);
  f.boolean("hce_enabled", out.hce_enabled);
  f.finish();
}

json model_patch(const engine::Settings& s) {
  return axes_json(s.loops, s.families, s.hce, s.creep);
}

json model_json(const engine::Settings& s) {
  json j = axes_json(s.loops, s.families, s.hce, s.creep);
  j["hce_enabled"] = s.hce_enabled;
  j["profile"] = s.profile;
  return j;
}

}  // namespace spmscan::api
