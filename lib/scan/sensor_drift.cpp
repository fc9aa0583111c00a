// sensor_drift.cpp: the frame-to-frame drift estimate from the sensor and its limited correction.
#include "scan/sensor_drift.hpp"

#include <algorithm>
#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::within;

double clamp_abs(double v, double max) {
  return std::clamp(v, -max, max);
}

// The error without the estimate's own offset: repeatable error + every drift not cancelled by
// the other components (the plant the estimate observes).
AxisNm plant(const SensorDriftState& s, const SensorFrameError& m) {
  const AxisNm c = sensor_drift_offset(s, m.t_s);
  return {m.error_nm.x - c.x, m.error_nm.y - c.y};
}

// Takes m as the new reference, continuous with the offset at t_now: no step.
SensorDriftState rereference(const SensorDriftState& s, const SensorFrameError& m, double t_now) {
  SensorDriftState r = s;
  const AxisNm p = plant(s, m);
  const AxisNm c = sensor_drift_offset(s, t_now);
  const double dt = t_now - m.t_s;
  // −(p + u·dt − ref) = c with u = −velocity: the target offset at t_now is the offset itself.
  r.ref_nm = {p.x - s.velocity_nm_s.x * dt + c.x, p.y - s.velocity_nm_s.y * dt + c.y};
  r.last_nm = p;
  r.last_t_s = m.t_s;
  r.have_last = r.referenced = true;
  r.offset_nm = c;
  r.t0_s = t_now;
  ++r.frames;
  r.rejects_in_row = 0;
  return r;
}

}  // namespace

Result<SensorDriftConfig> sensor_drift_check(const SensorDriftConfig& c) {
  if (!within(c.max_step_nm, 0.0, SensorDriftConfig::kMaxStepNm))
    return bad("max_step_nm", c.max_step_nm,
               "0 … " + check::num(SensorDriftConfig::kMaxStepNm) + " nm");
  if (!within(c.max_velocity_nm_s, 0.0, SensorDriftConfig::kMaxVelocityNmS)) {
    return bad("max_velocity_nm_s", c.max_velocity_nm_s,
               "0 … " + check::num(SensorDriftConfig::kMaxVelocityNmS) + " nm/s");
  }
  return c;
}

AxisNm sensor_drift_offset(const SensorDriftState& s, double t_s) {
  const double dt = t_s - s.t0_s;
  if (!std::isfinite(dt)) return s.offset_nm;
  return {s.offset_nm.x + s.velocity_nm_s.x * dt, s.offset_nm.y + s.velocity_nm_s.y * dt};
}

SensorDriftState sensor_drift_freeze(const SensorDriftState& s) {
  SensorDriftState r = s;
  r.referenced = r.have_last = false;
  r.rejects_in_row = 0;
  return r;
}

SensorDriftState sensor_drift_update(const SensorDriftState& s, const SensorDriftConfig& c,
                                     const SensorFrameError& m, double t_now) {
  if (!c.enabled || !std::isfinite(t_now)) return s;
  if (!std::isfinite(m.error_nm.x) || !std::isfinite(m.error_nm.y) || !std::isfinite(m.t_s)) {
    SensorDriftState r = s;
    ++r.rejected;
    return r;
  }
  if (!s.referenced || !s.have_last) return rereference(s, m, t_now);
  const AxisNm p = plant(s, m);
  const double dt = m.t_s - s.last_t_s;
  const AxisNm u{-s.velocity_nm_s.x, -s.velocity_nm_s.y};  // the drift velocity estimate
  const double span = dt > 0 ? dt : 0.0;
  const AxisNm pred{s.last_nm.x + u.x * span, s.last_nm.y + u.y * span};
  if (std::max(std::abs(p.x - pred.x), std::abs(p.y - pred.y)) > SensorDriftConfig::kOutlierNm) {
    if (s.rejects_in_row + 1 >= SensorDriftConfig::kRejectsToRereference)
      return rereference(sensor_drift_freeze(s), m, t_now);
    SensorDriftState r = s;
    ++r.rejected;
    ++r.rejects_in_row;
    return r;
  }
  SensorDriftState r = s;
  AxisNm un = u;
  if (dt > 0) {  // the residual velocity of this frame corrects the estimate
    const double g = SensorDriftConfig::kVelocityGain;
    un = {u.x + g * ((p.x - s.last_nm.x) / dt - u.x), u.y + g * ((p.y - s.last_nm.y) / dt - u.y)};
  }
  const double vmax = c.max_velocity_nm_s, smax = c.max_step_nm;
  const AxisNm cur = sensor_drift_offset(s, t_now);
  const double ahead = t_now - m.t_s;
  // The offset that cancels the drift predicted at t_now against the reference, limited.
  const AxisNm want{-(p.x + un.x * ahead - s.ref_nm.x), -(p.y + un.y * ahead - s.ref_nm.y)};
  r.offset_nm = {cur.x + clamp_abs(want.x - cur.x, smax), cur.y + clamp_abs(want.y - cur.y, smax)};
  r.velocity_nm_s = {clamp_abs(-un.x, vmax), clamp_abs(-un.y, vmax)};
  r.t0_s = t_now;
  r.last_nm = p;
  r.last_t_s = m.t_s;
  ++r.frames;
  r.rejects_in_row = 0;
  return r;
}

}  // namespace spmscan
