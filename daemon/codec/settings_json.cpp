// settings_json.cpp: the JSON forms of the tunable sections, read with JSON-path errors.
#include "codec/settings_json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "codec/fields.hpp"
#include "engine/limits_check.hpp"
#include "hce/axis.hpp"
#include "model/loop.hpp"
#include "model/param_check.hpp"
#include "scan/cycloid.hpp"
#include "scan/raster.hpp"
#include "scan/raster_idle.hpp"
#include "scan/spiral.hpp"
#include "scan/window.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::api {

using config::Fields;
using config::refuse;
using nlohmann::json;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

const char* const kAxisNames[3] = {"x", "y", "z"};

// {"x": …, "y": …} in nm or nm/s, each in [−bound, bound].
void read_axis_pair(const json& j, const std::string& path, AxisNm& out, double bound,
                    const std::string& unit) {
  Fields f(j, path);
  f.number("x", out.x, -bound, bound, unit);
  f.number("y", out.y, -bound, bound, unit);
  f.finish();
}

json pair_json(const AxisNm& a) {
  return {{"x", a.x}, {"y", a.y}};
}

// Radians back to degrees, rounded to 12 significant digits so that 60° reads back as 60, not
// 59.99999999999999.
double degrees(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", rad * kDegPerRad);
  return std::strtod(buf, nullptr);
}

}  // namespace

void read_frame(const json& j, const std::string& path, double sample_rate_hz,
                engine::Settings& out) {
  Fields f(j, path);
  WindowConfig& w = out.window;
  RasterConfig& r = out.trajectory.frame;
  f.number("centre_x_nm", w.centre_x_nm, -kMaxNm, kMaxNm, "nm");
  f.number("centre_y_nm", w.centre_y_nm, -kMaxNm, kMaxNm, "nm");
  f.positive("size_x_nm", w.size_x_nm, kMaxNm, "nm");
  f.positive("size_y_nm", w.size_y_nm, kMaxNm, "nm");
  if (f.has("angle_deg")) {  // converted only when given: a partial update keeps the bits
    double angle_deg = 0;
    f.number("angle_deg", angle_deg, -kMaxAngleDeg, kMaxAngleDeg, "°");
    w.rotation_rad = angle_deg / kDegPerRad;
  }
  f.integer("pixels_per_line", r.pixels_per_line, 1, RasterConfig::kMaxCount);
  f.integer("lines", r.lines, 1, RasterConfig::kMaxCount);
  // Exactly one of line rate and tip speed sets the timing: giving one (> 0) clears the other.
  const json* rate = f.get("line_rate_hz");
  const json* speed = f.get("tip_speed_nm_s");
  const bool rate_set = rate != nullptr && !(rate->is_number() && rate->get<double>() == 0);
  const bool speed_set = speed != nullptr && !(speed->is_number() && speed->get<double>() == 0);
  if (rate_set && speed_set) {
    refuse(f.path("tip_speed_nm_s"), *speed, "0 or absent when line_rate_hz is given",
           "line_rate_hz or tip_speed_nm_s sets the timing, not both");
  }
  if (rate_set) {
    f.positive("line_rate_hz", r.line_rate_hz, RasterConfig::kMaxLineRateHz, "Hz");
    r.tip_speed_nm_s = 0;
  } else if (speed_set) {
    f.positive("tip_speed_nm_s", r.tip_speed_nm_s, RasterConfig::kMaxTipSpeedNmS, "nm/s");
    r.line_rate_hz = 0;
  } else if (rate != nullptr || speed != nullptr) {
    const bool only_zeros =
        (rate == nullptr || rate->is_number()) && (speed == nullptr || speed->is_number());
    const std::string at = f.path(rate != nullptr ? "line_rate_hz" : "tip_speed_nm_s");
    refuse(at, rate != nullptr ? *rate : *speed, "a number > 0",
           only_zeros ? "line_rate_hz or tip_speed_nm_s must be > 0" : "not a number");
  }
  f.number("backward_speed_ratio", r.backward_speed_ratio, RasterConfig::kMinBackwardSpeedRatio,
           RasterConfig::kMaxBackwardSpeedRatio);
  f.number("overscan", r.overscan, 0, RasterConfig::kMaxOverscan,
           "(fraction of the line at each end)");
  f.finish();
  r.line_length_nm = r.tip_speed_nm_s > 0 ? w.size_x_nm : 0.0;
  r.sample_rate_hz = sample_rate_hz;
  // The raster's own checks (samples per line, a line rate the sample rate cannot resolve) use
  // the names of the JSON members, so its field maps straight onto a path.
  const auto made = Raster::make(r);
  if (!made) {
    const ParamError& e = made.error();
    const json* given = j.contains(e.field) ? &j.at(e.field) : nullptr;
    throw config::FieldError{ParamError{config::child_path(path, e.field),
                                        given != nullptr ? given->dump() : e.value, e.allowed,
                                        e.reason}};
  }
}

json frame_json(const engine::Settings& s) {
  const WindowConfig& w = s.window;
  const RasterConfig& r = s.trajectory.frame;
  return {{"centre_x_nm", w.centre_x_nm},
          {"centre_y_nm", w.centre_y_nm},
          {"size_x_nm", w.size_x_nm},
          {"size_y_nm", w.size_y_nm},
          {"angle_deg", degrees(w.rotation_rad)},
          {"pixels_per_line", r.pixels_per_line},
          {"lines", r.lines},
          {"line_rate_hz", r.line_rate_hz},
          {"tip_speed_nm_s", r.tip_speed_nm_s},
          {"backward_speed_ratio", r.backward_speed_ratio},
          {"overscan", r.overscan}};
}

void read_mode(const json& j, const std::string& path, TrajectoryConfig& out) {
  Fields f(j, path);
  std::string name = scan_mode_name(out.mode);
  f.string("mode", name, {"raster", "raster_idle", "circle", "spiral", "cycloid"});
  scan_mode_from_name(name.c_str(), &out.mode);
  f.number("idle_speed_ratio", out.idle_speed_ratio, RasterIdle::kMinIdleSpeedRatio,
           RasterIdle::kMaxIdleSpeedRatio);
  f.boolean("spiral_constant_linear_speed", out.spiral_constant_linear_speed);
  f.integer("spiral_turns", out.spiral_turns, 1, Spiral::kMaxTurns);
  const json* r = f.get("cycloid_radius");
  if (r != nullptr) {
    const std::string allowed = "0 < cycloid_radius ≤ 1 (frame units)";
    if (!r->is_number()) refuse(f.path("cycloid_radius"), *r, allowed, "not a number");
    const double v = r->get<double>();
    if (!(v > 0 && v <= Cycloid::kMaxRadius)) refuse(f.path("cycloid_radius"), *r, allowed);
    out.cycloid_radius = v;
  }
  f.finish();
}

json mode_json(const TrajectoryConfig& t) {
  return {{"mode", scan_mode_name(t.mode)},
          {"idle_speed_ratio", t.idle_speed_ratio},
          {"spiral_constant_linear_speed", t.spiral_constant_linear_speed},
          {"spiral_turns", t.spiral_turns},
          {"cycloid_radius", t.cycloid_radius}};
}

void read_window(const json& j, const std::string& path, engine::Settings& s) {
  Fields f(j, path);
  WindowConfig& out = s.window;
  if (const json* c = f.get("calibration")) {
    const std::string allowed = "an array of 4 numbers −10 … 10 (row-major 2×2 matrix)";
    if (!c->is_array() || c->size() != 4) refuse(f.path("calibration"), *c, allowed);
    std::array<double, 4> m{};
    for (std::size_t i = 0; i < 4; ++i) {
      const json& e = (*c)[i];
      if (!e.is_number()) refuse(f.path("calibration") + "/" + std::to_string(i), e, "a number");
      m[i] = e.get<double>();
    }
    // The window's own rule and bounds (WindowConfig); its field names map onto JSON pointers:
    // "calibration[i]" → …/calibration/i, "calibration" → …/calibration.
    if (auto r = Window::check_calibration(m); !r) {
      ParamError e = r.error();
      std::string at = f.path("calibration");
      for (std::size_t i = 0; i < 4; ++i) {
        if (e.field != "calibration[" + std::to_string(i) + "]") continue;
        at += "/" + std::to_string(i);
        e.value = (*c)[i].dump();
      }
      e.field = at;
      throw config::FieldError{e};
    }
    out.calibration = m;
  }
  constexpr double kSlope = WindowConfig::kMaxPlaneSlope;
  f.number("plane_gx", out.plane_gx, -kSlope, kSlope, "nm/nm");
  f.number("plane_gy", out.plane_gy, -kSlope, kSlope, "nm/nm");
  f.number("z_volts_per_nm", s.z_volts_per_nm, -engine::Settings::kMaxZVoltsPerNm,
           engine::Settings::kMaxZVoltsPerNm, "V/nm");
  f.finish();
}

json window_json(const engine::Settings& s) {
  const WindowConfig& w = s.window;
  return {{"calibration", w.calibration},
          {"plane_gx", w.plane_gx},
          {"plane_gy", w.plane_gy},
          {"z_volts_per_nm", s.z_volts_per_nm}};
}

namespace {

void read_sensor_drift(const json& j, const std::string& path, SensorDriftConfig& out) {
  Fields f(j, path);
  f.boolean("enabled", out.enabled);
  f.number("max_step_nm", out.max_step_nm, 0.0, SensorDriftConfig::kMaxStepNm, "nm");
  f.number("max_velocity_nm_s", out.max_velocity_nm_s, 0.0, SensorDriftConfig::kMaxVelocityNmS,
           "nm/s");
  f.finish();
}

}  // namespace

json sensor_drift_json(const SensorDriftConfig& c) {
  return {{"enabled", c.enabled},
          {"max_step_nm", c.max_step_nm},
          {"max_velocity_nm_s", c.max_velocity_nm_s}};
}

json sensor_estimate_json(const SensorDriftReport& r) {
  return {{"on", r.on},
          {"velocity_nm_s", {{"x", r.velocity_nm_s.x}, {"y", r.velocity_nm_s.y}}},
          {"frames", r.frames},
          {"rejected", r.rejected}};
}

void read_drift(const json& j, const std::string& path, UserDriftConfig& out,
                SensorDriftConfig* sensor) {
  Fields f(j, path);
  if (sensor != nullptr) {
    if (const json* v = f.object("sensor")) read_sensor_drift(*v, f.path("sensor"), *sensor);
  }
  if (const json* v = f.object("velocity_nm_s")) {
    read_axis_pair(*v, f.path("velocity_nm_s"), out.velocity_nm_s, UserDriftConfig::kMaxVelocityNmS,
                   "nm/s");
  }
  const json* offset = f.get("offset_nm");
  const json* table = f.get("table");
  if (offset != nullptr && table != nullptr) {
    refuse(f.path("offset_nm"), *offset, "absent when table is given",
           "offset_nm is a one-knot table at t = 0");
  }
  if (offset != nullptr) {
    AxisNm o{};
    if (!offset->is_object())
      refuse(f.path("offset_nm"), *offset, "an object {x, y}", "wrong type");
    read_axis_pair(*offset, f.path("offset_nm"), o, kMaxNm, "nm");
    out.table = {DriftKnot{0.0, o}};
  }
  if (table != nullptr) {
    const std::string at = f.path("table");
    if (!table->is_array()) refuse(at, *table, "an array of {t_s, x_nm, y_nm}", "wrong type");
    if (table->size() > UserDriftConfig::kMaxKnots) {
      refuse(at, json(table->size()),
             "at most " + std::to_string(UserDriftConfig::kMaxKnots) + " knots");
    }
    std::vector<DriftKnot> knots;
    knots.reserve(table->size());
    for (std::size_t i = 0; i < table->size(); ++i) {
      const std::string k = at + "/" + std::to_string(i);
      Fields kf((*table)[i], k);
      DriftKnot knot;
      config::required(kf, "t_s", "0 … 1e9 s");
      kf.number("t_s", knot.t_s, 0, UserDriftConfig::kMaxTimeS, "s");
      if (i > 0 && !(knot.t_s > knots.back().t_s)) {
        refuse(kf.path("t_s"), (*table)[i]["t_s"], "> " + check::num(knots.back().t_s) + " s",
               "t_s must increase strictly");
      }
      kf.number("x_nm", knot.offset.x, -kMaxNm, kMaxNm, "nm");
      kf.number("y_nm", knot.offset.y, -kMaxNm, kMaxNm, "nm");
      kf.finish();
      knots.push_back(knot);
    }
    out.table = std::move(knots);
  }
  f.finish();
}

json drift_json(const UserDriftConfig& d) {
  json table = json::array();
  for (const auto& k : d.table)
    table.push_back({{"t_s", k.t_s}, {"x_nm", k.offset.x}, {"y_nm", k.offset.y}});
  return {{"velocity_nm_s", pair_json(d.velocity_nm_s)}, {"table", table}};
}

void read_limits(const json& j, const std::string& path, engine::Limits& out) {
  Fields f(j, path);
  for (int c = 0; c < 3; ++c) {
    const json* ch = f.object(kAxisNames[c]);
    if (ch == nullptr) continue;
    Fields cf(*ch, f.path(kAxisNames[c]));
    engine::ChannelLimits& l = out.channel[c];
    cf.number("min_V", l.min_V, -kMaxVolts, kMaxVolts, "V");
    cf.number("max_V", l.max_V, -kMaxVolts, kMaxVolts, "V");
    cf.positive("slew_V_per_s", l.slew_V_per_s, kMaxSlewV, "V/s");
    cf.number("park_V", l.park_V, -kMaxVolts, kMaxVolts, "V");
    cf.finish();
    // Coherence (max_V > min_V, park_V inside) by the engine's one rule, against no hard limit.
    const engine::ChannelLimits widest{-kMaxVolts, kMaxVolts, kMaxSlewV, 0.0};
    if (auto r = engine::check_channel_limits(l, widest, "limits"); !r)
      throw config::FieldError{config::at_pointer(r.error(), "limits", f.path(kAxisNames[c]))};
  }
  f.positive("centre_slew_nm_s", out.centre_slew_nm_s, kMaxSlewNm, "nm/s");
  f.positive("size_slew_nm_s", out.size_slew_nm_s, kMaxSlewNm, "nm/s");
  if (f.has("rotation_slew_deg_s")) {
    double deg = 0;
    f.positive("rotation_slew_deg_s", deg, kMaxSlewDeg, "°/s");
    out.rotation_slew_rad_s = deg / kDegPerRad;
  }
  f.finish();
}

json limits_json(const engine::Limits& l) {
  json j;
  for (int c = 0; c < 3; ++c) {
    const engine::ChannelLimits& ch = l.channel[c];
    j[kAxisNames[c]] = {{"min_V", ch.min_V},
                        {"max_V", ch.max_V},
                        {"slew_V_per_s", ch.slew_V_per_s},
                        {"park_V", ch.park_V}};
  }
  j["centre_slew_nm_s"] = l.centre_slew_nm_s;
  j["size_slew_nm_s"] = l.size_slew_nm_s;
  j["rotation_slew_deg_s"] = degrees(l.rotation_slew_rad_s);
  return j;
}

namespace {

// One limit against its hard counterpart: `upper` bounds from above (max_V, slews), else below.
struct Bound {
  std::string field;
  double* value;
  double hard;
  bool upper;
  std::string unit;
};

std::vector<Bound> bounds(engine::Limits& l, const engine::Limits& hard, const std::string& path) {
  std::vector<Bound> b;
  for (int c = 0; c < 3; ++c) {
    const std::string at = config::child_path(path, kAxisNames[c]);
    b.push_back({at + "/min_V", &l.channel[c].min_V, hard.channel[c].min_V, false, "V"});
    b.push_back({at + "/max_V", &l.channel[c].max_V, hard.channel[c].max_V, true, "V"});
    b.push_back({at + "/slew_V_per_s", &l.channel[c].slew_V_per_s, hard.channel[c].slew_V_per_s,
                 true, "V/s"});
  }
  b.push_back(
      {path + "/centre_slew_nm_s", &l.centre_slew_nm_s, hard.centre_slew_nm_s, true, "nm/s"});
  b.push_back({path + "/size_slew_nm_s", &l.size_slew_nm_s, hard.size_slew_nm_s, true, "nm/s"});
  return b;
}

}  // namespace

void check_within(const engine::Limits& l, const engine::Limits& hard, const std::string& path) {
  if (auto r = engine::check_limits(l, hard); !r)
    throw config::FieldError{config::at_pointer(r.error(), "limits", path)};
}

engine::Limits clamp_to(engine::Limits l, const engine::Limits& hard,
                        std::vector<std::string>* notes) {
  for (const Bound& b : bounds(l, hard, "/limits")) {
    const bool wider = b.upper ? *b.value > b.hard : *b.value < b.hard;
    if (wider) {
      notes->push_back(b.field + " = " + check::num(*b.value) + " " + b.unit +
                       " exceeds the hard limit; clamped to " + check::num(b.hard));
      *b.value = b.hard;
    }
  }
  if (l.rotation_slew_rad_s > hard.rotation_slew_rad_s) {
    notes->push_back("/limits/rotation_slew_deg_s exceeds the hard limit; clamped to " +
                     check::num(hard.rotation_slew_rad_s * kDegPerRad));
    l.rotation_slew_rad_s = hard.rotation_slew_rad_s;
  }
  // Narrowing may leave a range empty or the park value outside it: take the hard channel then.
  for (int c = 0; c < 3; ++c) {
    engine::ChannelLimits& ch = l.channel[c];
    if (!(ch.max_V > ch.min_V) || !check::within(ch.park_V, ch.min_V, ch.max_V)) {
      notes->push_back(std::string("/limits/") + kAxisNames[c] +
                       " is inconsistent after clamping; the hard limits are used");
      ch = hard.channel[c];
    }
  }
  return l;
}

void read_correction(const json& j, const std::string& path, engine::Settings& s) {
  CorrectionParams& out = s.correction;
  Fields f(j, path);
  f.positive("slew_V_per_s", out.slew_v_per_s, kMaxSlewV, "V/s");
  f.number("settle_s", out.settle_s, 0, CorrectionParams::kMaxSettleS, "s");
  f.number("error_per_open_span", out.error_per_open_span, 0,
           CorrectionParams::kMaxErrorPerOpenSpan);
  f.number("max_error_nm", s.correction_max_error_nm, 0, kMaxCorrectionErrorNm, "nm");
  f.finish();
}

json correction_json(const engine::Settings& s) {
  const CorrectionParams& c = s.correction;
  return {{"slew_V_per_s", c.slew_v_per_s},
          {"settle_s", c.settle_s},
          {"error_per_open_span", c.error_per_open_span},
          {"max_error_nm", s.correction_max_error_nm}};
}

}  // namespace spmscan::api
