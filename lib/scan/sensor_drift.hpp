// sensor_drift.hpp: the drift the position sensor sees between frames — one measurement a frame
// at a point the scan revisits in the same memory state, and the limited correction it feeds.
#pragma once

#include <cstdint>

#include "model/result.hpp"
#include "scan/window.hpp"

namespace spmscan {

/// Settings of the sensor's drift estimate (drift.sensor in the API and the config).
struct SensorDriftConfig {
  bool enabled = true;             ///< on wherever the driver has a position sensor
  double max_step_nm = 5.0;        ///< largest change of the offset at one frame's end (nm)
  double max_velocity_nm_s = 1.0;  ///< largest |velocity| of the offset per axis (nm/s)

  // The bounds sensor_drift_check() applies (their one home; the schemas document them).
  static constexpr double kMaxStepNm = 1e3;       ///< max_step_nm in 0 … this
  static constexpr double kMaxVelocityNmS = 1e3;  ///< max_velocity_nm_s in 0 … this
  /// A frame whose error departs this far from the prediction is rejected (nm)…
  static constexpr double kOutlierNm = 20.0;
  /// …and this many rejected in a row take the newest as the new reference.
  static constexpr int kRejectsToRereference = 3;
  /// Weight of the newest frame's velocity in the estimate (1: dead-beat; less beats noise).
  static constexpr double kVelocityGain = 0.5;

  friend bool operator==(const SensorDriftConfig&, const SensorDriftConfig&) = default;
};

/// Validates a configuration; the error names the field ("max_step_nm", "max_velocity_nm_s").
Result<SensorDriftConfig> sensor_drift_check(const SensorDriftConfig& c);

/// One frame's measurement: the mean over its measured samples (e.g. the first line's image
/// samples) of sensor − intended target, where the intended target excludes the corrections
/// (thermal, sensor) and includes the user's drift. It is the HCE's repeatable error at that
/// point (the same every frame in the same memory state) plus the drift not yet compensated.
struct SensorFrameError {
  AxisNm error_nm{};  ///< mean sensor − intended (nm)
  double t_s = 0.0;   ///< the mean time of the samples (s)
};

/// The estimate: a correction offset that moves at `velocity` between frame ends. Plain data.
struct SensorDriftState {
  bool referenced = false;     ///< ref_nm holds: the error the scan should keep
  AxisNm ref_nm{};             ///< the error of the reference frame
  AxisNm last_nm{};            ///< the error of the last accepted frame…
  double last_t_s = 0.0;       ///< …and its time
  bool have_last = false;      ///< last_nm holds (a velocity needs two frames)
  AxisNm offset_nm{};          ///< the correction offset at t0_s (DriftComponents::sensor)
  double t0_s = 0.0;           ///< when offset_nm holds
  AxisNm velocity_nm_s{};      ///< the offset's velocity (nm/s): −(drift velocity)
  std::uint32_t frames = 0;    ///< frames accepted
  std::uint32_t rejected = 0;  ///< frames rejected as outliers (total)
  int rejects_in_row = 0;      ///< rejected since the last accepted frame
};

/// The correction offset at time t_s: offset + velocity × (t − t0) (the window offset that
/// cancels the drift, in axis nm).
AxisNm sensor_drift_offset(const SensorDriftState& s, double t_s);

/// Forgets the reference (the frame geometry or the memory state changed): the offset and its
/// velocity carry on; the next frame becomes the new reference, continuous with the offset.
SensorDriftState sensor_drift_freeze(const SensorDriftState& s);

/// Takes one frame's measurement and returns the estimate from `t_now_s` on (the frame's
/// end): the residual velocity (error change ÷ time since the last frame) corrects the
/// velocity (kVelocityGain, |velocity| ≤ max_velocity_nm_s); the error predicted at t_now
/// against the reference becomes a step of the offset (|step| ≤ max_step_nm per axis). A frame
/// whose error departs kOutlierNm from the prediction is rejected. Pure; allocation-free.
SensorDriftState sensor_drift_update(const SensorDriftState& s, const SensorDriftConfig& c,
                                     const SensorFrameError& m, double t_now_s);

}  // namespace spmscan
