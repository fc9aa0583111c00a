// drift.hpp: drift compensation — named offset components, their sum, and its saturation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/result.hpp"
#include "scan/window.hpp"

namespace spmscan {

/// One knot of the user's drift table: the offset at a time.
struct DriftKnot {
  double t_s = 0.0;  ///< time since drift compensation started (s)
  AxisNm offset{};   ///< window offset at t_s, axis coordinates (nm)

  friend bool operator==(const DriftKnot&, const DriftKnot&) = default;
};

/// The user's drift: a piecewise-linear table of offsets, continued at a constant velocity
/// after its last knot. A velocity alone is the table {(0 s, 0 nm)}; a table alone has velocity
/// 0 and holds its last offset. Before the first knot the first offset is held.
struct UserDriftConfig {
  AxisNm velocity_nm_s{};          ///< drift velocity after the last knot (nm/s per axis)
  std::vector<DriftKnot> table{};  ///< knots with strictly increasing t_s ≥ 0; may be empty

  // The bounds UserDrift::make() applies (their one home; the schemas document them).
  static constexpr double kMaxVelocityNmS = 1e4;    ///< |velocity| per axis: 10 µm/s is no drift
  static constexpr std::size_t kMaxKnots = 100000;  ///< most knots in the table
  static constexpr double kMaxTimeS = 1e9;          ///< latest t_s (31 years)

  friend bool operator==(const UserDriftConfig&, const UserDriftConfig&) = default;
};

/// A validated user drift. Evaluation allocates nothing (the table is copied at make()).
class UserDrift {
 public:
  /// Validates a configuration; the error names the offending field (e.g. "table[2].t_s").
  static Result<UserDrift> make(const UserDriftConfig& c);
  /// The offset at time t_s since drift compensation started.
  AxisNm at(double t_s) const;

 private:
  UserDrift() = default;
  AxisNm velocity_{};
  std::vector<DriftKnot> knots_;  // never empty
};

/// The drift offsets by source, each a window offset in axis coordinates (nm): where the
/// targets must move to stay on the same sample point. Each has one owner, who alone sets it.
struct DriftComponents {
  AxisNm user{};     ///< owner: the user's drift settings, UserDrift::at(t)
  AxisNm thermal{};  ///< owner: the self-heating estimate, ThermalModel::offset()
  AxisNm image{};    ///< owner: image-based drift estimation (a later issue); zero until then
  AxisNm sensor{};   ///< owner: the position sensor's estimate between frames (sensor_drift.hpp)
};

/// The sensor's drift estimate as it stands, for status.
struct SensorDriftReport {
  bool on = false;             ///< a position sensor feeds the estimate and it is enabled
  AxisNm velocity_nm_s{};      ///< the sensor component's velocity (−drift velocity)
  std::uint32_t frames = 0;    ///< frames accepted
  std::uint32_t rejected = 0;  ///< frames rejected as outliers
};

/// Drift compensation as applied, for status.
struct DriftStatus {
  DriftComponents components{};  ///< each source's offset
  AxisNm requested{};            ///< their sum, user + thermal + image + sensor
  SensorDriftReport sensor{};    ///< the sensor estimate behind components.sensor
  AxisNm applied{};              ///< the sum after saturation: what the window is shifted by
  bool saturated_x = false;      ///< X stopped at its limit (applied.x ≠ requested.x)
  bool saturated_y = false;      ///< Y stopped at its limit
};

/// The axis ranges the window must stay inside, in axis-target nm.
struct DriftLimitsConfig {
  double x_min_nm = -1e3;  ///< lowest X target the axis reaches (e.g. HceAxis::y_min())
  double x_max_nm = 1e3;   ///< highest X target
  double y_min_nm = -1e3;  ///< lowest Y target
  double y_max_nm = 1e3;   ///< highest Y target
  double margin_nm = 0.0;  ///< kept free at both ends of each range
};

/// Saturation of drift compensation as in Nanonis: an axis whose offset would push the window
/// (overscan included) past its range minus the margin stops compensating at the limit and
/// flags it; it resumes as soon as the requested offset is back inside.
class DriftLimiter {
 public:
  /// Limits for a window whose targets span `window` (Window::box over the raster's extent);
  /// fails, naming the axis, when that window does not fit the range minus the margin (kind
  /// ErrorKind::kRange: the values are valid, the window is too wide for the range).
  static Result<DriftLimiter> make(const DriftLimitsConfig& c, const AxisBox& window);
  /// The first axis (0: X, 1: Y) whose window targets leave its range minus the margin, −1 when
  /// both fit: the axis make() names.
  static int axis_outside(const DriftLimitsConfig& c, const AxisBox& window);

  /// Sums the components and saturates the sum per axis.
  DriftStatus apply(const DriftComponents& c) const;

  AxisNm offset_min() const { return lo_; }  ///< lowest offset per axis that keeps the window in
  AxisNm offset_max() const { return hi_; }  ///< highest offset per axis that keeps the window in

 private:
  DriftLimiter() = default;
  AxisNm lo_{}, hi_{};
};

}  // namespace spmscan
