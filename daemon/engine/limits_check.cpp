// limits_check.cpp: the one rule for output limits — coherent, and never wider than the hard ones.
#include "engine/limits_check.hpp"

#include "model/param_check.hpp"
#include "model/units.hpp"

namespace spmscan::engine {
namespace {

using check::bad;
using check::num;

constexpr const char* kChannelNames[3] = {"x", "y", "z"};
constexpr const char* kNarrowOnly = "the limits may only narrow the configured hard limits";

// A drive bound inside the hard range; the allowed text names the side it left.
Result<bool> check_volts(double v, const ChannelLimits& h, const std::string& field) {
  if (v > h.max_V)
    return ParamError{field, num(v), "≤ " + num(h.max_V) + " V (the hard limit)", kNarrowOnly};
  if (!(v >= h.min_V))
    return ParamError{field, num(v), "≥ " + num(h.min_V) + " V (the hard limit)", kNarrowOnly};
  return true;
}

Result<bool> check_rate(double v, double hard, const std::string& field, const char* unit) {
  if (!(v > 0.0 && v <= hard)) {
    return ParamError{field, num(v),
                      "0 < " + field.substr(field.rfind('.') + 1) + " ≤ " + num(hard) + " " + unit +
                          " (the hard limit)",
                      kNarrowOnly};
  }
  return true;
}

}  // namespace

Result<bool> check_channel_limits(const ChannelLimits& c, const ChannelLimits& h,
                                  const std::string& at) {
  if (auto r = check_volts(c.min_V, h, at + ".min_V"); !r) return r;
  if (auto r = check_volts(c.max_V, h, at + ".max_V"); !r) return r;
  if (!(c.max_V > c.min_V)) return bad(at + ".max_V", c.max_V, "> min_V = " + num(c.min_V) + " V");
  if (auto r = check_rate(c.slew_V_per_s, h.slew_V_per_s, at + ".slew_V_per_s", "V/s"); !r)
    return r;
  if (!(c.park_V >= c.min_V && c.park_V <= c.max_V)) {
    return bad(at + ".park_V", c.park_V, "[" + num(c.min_V) + ", " + num(c.max_V) + "] V",
               "the park value lies inside the limits");
  }
  return true;
}

Result<bool> check_limits(const Limits& l, const Limits& hard) {
  for (int c = 0; c < 3; ++c) {
    auto r = check_channel_limits(l.channel[c], hard.channel[c],
                                  std::string("limits.") + kChannelNames[c]);
    if (!r) return r;
  }
  if (auto r =
          check_rate(l.centre_slew_nm_s, hard.centre_slew_nm_s, "limits.centre_slew_nm_s", "nm/s");
      !r)
    return r;
  if (auto r = check_rate(l.size_slew_nm_s, hard.size_slew_nm_s, "limits.size_slew_nm_s", "nm/s");
      !r)
    return r;
  return check_rate(l.rotation_slew_rad_s * kDegPerRad, hard.rotation_slew_rad_s * kDegPerRad,
                    "limits.rotation_slew_deg_s", "°/s");
}

}  // namespace spmscan::engine
