// decompose.cpp: the parameter formulas printed with Figs. 21 and 22.
#include "family/decompose.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "family/backlash.hpp"
#include "family/pulse.hpp"
#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan {

using check::bad;
using check::num;

namespace {

// The loops of Fig. 20: all of them split by (a, bx, by) proportionally.
const std::set<std::string> kFig20{"backlash_gain",
                                   "backlash_gain_no_whiskers",
                                   "backlash_attenuation",
                                   "backlash_attenuation_no_whiskers",
                                   "backlash",
                                   "backlash_no_whiskers",
                                   "relay_gain",
                                   "relay_gain_no_whiskers",
                                   "relay_attenuation",
                                   "relay_attenuation_no_whiskers",
                                   "relay",
                                   "relay_no_whiskers"};

ParamError wrong_family(const FamilySpec& loop, const std::string& allowed) {
  return {"/family", "\"" + loop.family + "\"", allowed, "no decomposition formula for it"};
}

// Both parts must be loops in their own right (the whisker and gain rules of 2020:47).
Result<std::array<FamilySpec, 2>> checked(std::array<FamilySpec, 2> parts) {
  for (int i = 0; i < 2; ++i) {
    auto made = make_family(parts[static_cast<std::size_t>(i)], "/parts/" + std::to_string(i));
    if (!made) return made.error();
  }
  return parts;
}

// The loop validated, and a1 inside (0, a).
Result<FamilySpec> split_loop(const FamilySpec& loop, double a1) {
  auto v = validate_family(loop);
  if (!v) return v.error();
  const double a = v->get("a");
  if (!(a1 > 0.0 && a1 < a)) return bad("a1", a1, "0 < a1 < a = " + num(a), "split of a");
  return v;
}

void set_if(FamilySpec& s, const char* key, double v) {
  if (s.values.count(key)) s.values[key] = v;
}

}  // namespace

Result<std::array<FamilySpec, 2>> decompose(const FamilySpec& loop, double a1) {
  if (!kFig20.count(loop.family)) return wrong_family(loop, "a loop of Fig. 20");
  auto v = split_loop(loop, a1);
  if (!v) return v.error();
  const double k = a1 / v->get("a");
  std::array<FamilySpec, 2> parts{v.value(), v.value()};
  for (const char* key : {"a", "bx", "by"}) {
    set_if(parts[0], key, k * v->get(key));
    set_if(parts[1], key, v->get(key) - k * v->get(key));
  }
  return checked(std::move(parts));
}

Result<std::array<FamilySpec, 2>> decompose(const FamilySpec& loop, double a1, double b1y) {
  const bool backlash = loop.family == "backlash";
  if (!backlash && loop.family != "relay_gain" && loop.family != "relay_attenuation" &&
      loop.family != "relay") {
    return wrong_family(loop, "backlash, relay_gain, relay_attenuation or relay");
  }
  auto v = split_loop(loop, a1);
  if (!v) return v.error();
  const double a = v->get("a"), bx = v->get("bx"), by = v->get("by");
  if (!(b1y > 0.0 && b1y < by)) return bad("b1y", b1y, "0 < b1y < by = " + num(by));
  const double b1x = a1 * bx / a;
  std::array<FamilySpec, 2> parts{v.value(), v.value()};
  parts[0].values["a"] = a1, parts[0].values["bx"] = b1x, parts[0].values["by"] = b1y;
  parts[1].values["a"] = a - a1, parts[1].values["bx"] = bx - b1x, parts[1].values["by"] = by - b1y;
  if (backlash) {
    const double T = kPulsePeriod, tb = std::tan(v->get("beta_deg") / kDegPerRad);
    const double d = T * (bx * tb - by) / (2.0 * bx * tb);  // (2020:51)
    for (FamilySpec& p : parts) {
      const double t = T * p.get("by") / ((T - 2.0 * d) * p.get("bx"));  // Fig. 21б
      p.values["beta_deg"] = std::atan(t) * kDegPerRad;
    }
  }
  return checked(std::move(parts));
}

Result<std::array<FamilySpec, 2>> backlash_backlash_backlash(const FamilySpec& loop, double a1,
                                                             double p) {
  const bool gain = loop.family == "backlash_gain" || loop.family == "backlash_attenuation";
  if (!gain && loop.family != "backlash") {
    return wrong_family(loop, "backlash_gain, backlash_attenuation or backlash");
  }
  auto v = split_loop(loop, a1);
  if (!v) return v.error();
  if (!(p > 1.0)) return bad("p", p, "p > 1", "b1x = bx/p must leave a second loop");
  const double a = v->get("a"), bx = v->get("bx"), by = v->get("by");
  FamilySpec first{gain ? "backlash_gain" : "backlash", {}, {}};
  first.values = {{"a", a1}, {"bx", bx / p}, {"by", by / p}, {"beta_deg", v->get("beta_deg")}};
  if (gain) first.values["gamma_deg"] = v->get("gamma_deg");
  FamilySpec second = first;
  second.values["a"] = a - a1, second.values["bx"] = bx - bx / p, second.values["by"] = by - by / p;
  return checked({first, second});
}

}  // namespace spmscan
