// thermal_json.cpp: reading and writing the thermal constants, errors by JSON path.
#include "codec/thermal_json.hpp"

#include <algorithm>
#include <limits>

#include "codec/fields.hpp"

namespace spmscan::api {

using config::Fields;
using nlohmann::json;

namespace {

constexpr double kBig = std::numeric_limits<double>::max();  // finite; make() checks the range
constexpr const char* kAxes[2] = {"x", "y"};

void read_axis(const json& j, const std::string& path, ThermalAxisConfig& a) {
  Fields f(j, path);
  f.number("joule_per_v_nm", a.joule_per_v_nm, -kBig, kBig, "J/(V·nm)");
  f.number("resistance_k_per_w", a.resistance_k_per_w, -kBig, kBig, "K/W");
  f.number("time_constant_s", a.time_constant_s, -kBig, kBig, "s");
  f.number("beta_per_k", a.beta_per_k, -kBig, kBig, "1/K");
  f.number("length_m", a.length_m, -kBig, kBig, "m");
  f.integer("direction", a.direction, -1, 1);
  f.finish();
}

json axis_json(const ThermalAxisConfig& a) {
  return {{"joule_per_v_nm", a.joule_per_v_nm},
          {"resistance_k_per_w", a.resistance_k_per_w},
          {"time_constant_s", a.time_constant_s},
          {"beta_per_k", a.beta_per_k},
          {"length_m", a.length_m},
          {"direction", a.direction}};
}

}  // namespace

void read_thermal(const json& j, const std::string& path, ThermalConfig& out) {
  ThermalConfig c = out;
  Fields f(j, path);
  f.number("ambient_k", c.ambient_k, -kBig, kBig, "K");
  ThermalAxisConfig* axes[2] = {&c.x, &c.y};
  for (int i = 0; i < 2; ++i) {
    if (const json* v = f.object(kAxes[i])) read_axis(*v, f.path(kAxes[i]), *axes[i]);
  }
  f.finish();
  if (auto m = ThermalModel::make(c); !m) {
    ParamError e = m.error();  // "x.beta_per_k" → "<path>/x/beta_per_k"
    std::string at = path;
    for (std::size_t b = 0; b <= e.field.size();) {
      const std::size_t dot = std::min(e.field.find('.', b), e.field.size());
      at = config::child_path(at, e.field.substr(b, dot - b));
      b = dot + 1;
    }
    e.field = at;
    throw config::FieldError{e};
  }
  out = c;
}

json thermal_json(const ThermalConfig& c) {
  return {{"ambient_k", c.ambient_k}, {"x", axis_json(c.x)}, {"y", axis_json(c.y)}};
}

}  // namespace spmscan::api
