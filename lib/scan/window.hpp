// window.hpp: the scan window — frame coordinates to per-axis target displacements (nm).
#pragma once

#include <array>
#include <span>

#include "model/result.hpp"

namespace spmscan {

/// The largest length, centre or offset any scan setting takes (one metre): anything larger is a
/// units error. The one home of the bound: the window, the moves, the drift and the API use it.
inline constexpr double kMaxNm = 1e9;

/// A pair of per-axis values in nm (or nm/s where a field says so), in axis coordinates: the
/// units of the targets the HCE receives.
struct AxisNm {
  double x = 0.0;  ///< X axis
  double y = 0.0;  ///< Y axis

  friend bool operator==(const AxisNm&, const AxisNm&) = default;
};

/// The range of the targets over a region of the frame, per axis.
struct AxisBox {
  double x_min = 0.0;  ///< lowest X target
  double x_max = 0.0;  ///< highest X target
  double y_min = 0.0;  ///< lowest Y target
  double y_max = 0.0;  ///< highest Y target
};

/// Where the frame lies on the sample, and how the scanner's axes reach it. A frame point
/// (u, v) goes to the sample point p = centre + R(rotation)·(u·size_x/2, v·size_y/2) in
/// orthogonal sample coordinates, then to the axis targets t = calibration·p + drift offset.
struct WindowConfig {
  double size_x_nm = 1000.0;  ///< image size along the frame's fast axis u
  double size_y_nm = 1000.0;  ///< image size along the frame's slow axis v
  double centre_x_nm = 0.0;   ///< window centre, sample x
  double centre_y_nm = 0.0;   ///< window centre, sample y
  double rotation_rad = 0.0;  ///< rotation of the frame about z, counter-clockwise from +x
  /// Row-major 2×2 matrix from orthogonal sample coordinates to axis targets: the inverse of the
  /// measured cross-talk M (true displacement = M·target), correcting X–Y cross-talk and the
  /// axes' non-orthogonality. Identity when the axes are ideal.
  std::array<double, 4> calibration{1.0, 0.0, 0.0, 1.0};
  double plane_gx = 0.0;  ///< sample plane slope along sample x (nm/nm): z = gx·x + gy·y
  double plane_gy = 0.0;  ///< sample plane slope along sample y (nm/nm)

  /// Bounds Window::make() checks (the config and API schemas document the same numbers).
  /// Each calibration entry lies in ±kMaxCalibrationEntry, its determinant in
  /// [kMinCalibrationDet, kMaxCalibrationDet]: a cross-talk correction is near the identity,
  /// keeps the axes' orientation (det > 0; a mirror is a wiring error, not cross-talk) and
  /// scales areas by at most 10× either way (beyond that it is a units error). A bound on |det|
  /// alone (e.g. |det| ≥ 1e-6) would admit mirrored and nearly singular maps whose inverse
  /// amplifies a small target error into a large drive.
  static constexpr double kMaxCalibrationEntry = 10.0;
  static constexpr double kMinCalibrationDet = 0.1, kMaxCalibrationDet = 10.0;
  static constexpr double kMaxPlaneSlope = 1.0;  ///< |plane_gx|, |plane_gy| (nm/nm, 45°)

  friend bool operator==(const WindowConfig&, const WindowConfig&) = default;
};

/// A validated window: the affine maps frame → axis targets and frame → plane height.
class Window {
 public:
  /// Validates a configuration; the error names the offending field.
  static Result<Window> make(const WindowConfig& c);
  /// The calibration part of make(): each entry (field "calibration[i]"), then the determinant
  /// (field "calibration"), against the bounds of WindowConfig.
  static Result<bool> check_calibration(const std::array<double, 4>& m);

  /// Axis targets of one frame point, without drift.
  AxisNm at(double u, double v) const;
  /// Targets of a block: x[i], y[i] = at(u[i], v[i]) + offset, bit for bit; over the shortest
  /// span. The offset (drift compensation, axis coordinates) is held over the block.
  void map(std::span<const double> u, std::span<const double> v, AxisNm offset, std::span<double> x,
           std::span<double> y) const;
  /// Height of the sample plane at one frame point (nm), z = gx·x + gy·y at the sample point
  /// before drift: drift moves the scanner after the sample, so the plane stays with the sample.
  double plane_at(double u, double v) const;
  /// Plane heights of a block: z[i] = plane_at(u[i], v[i]), bit for bit; over the shortest span.
  void plane(std::span<const double> u, std::span<const double> v, std::span<double> z) const;
  /// Range of the targets over the frame region [−u_extent, u_extent] × [−1, 1], without drift.
  AxisBox box(double u_extent) const;
  /// Range of the targets over [−u_extent, u_extent] × [−v_extent, v_extent], without drift:
  /// for trajectories whose excursions leave the image along v too (Trajectory::v_extent()).
  AxisBox box(double u_extent, double v_extent) const;
  /// Orthogonal sample coordinates of a frame point (nm): centre + R·(u·size_x/2, v·size_y/2),
  /// before the calibration.
  AxisNm sample_at(double u, double v) const;
  /// Axis targets of a sample point: calibration·p, without drift (at(u, v) =
  /// axis_at_sample(sample_at(u, v)) up to rounding).
  AxisNm axis_at_sample(AxisNm p) const;
  /// Frame coordinates of a sample point, the inverse of sample_at(); writes *u and *v and
  /// returns true when the point lies inside the image, |u| ≤ 1 and |v| ≤ 1.
  bool frame_of_sample(AxisNm p, double* u, double* v) const;

  const WindowConfig& config() const { return cfg_; }  ///< the validated configuration

 private:
  Window() = default;
  WindowConfig cfg_{};
  double axx_ = 0, axy_ = 0, ayx_ = 0, ayy_ = 0, bx_ = 0, by_ = 0;  // t = A·(u, v) + b
  double gu_ = 0, gv_ = 0, g0_ = 0;                                 // z = gu·u + gv·v + g0
  double rxx_ = 0, rxy_ = 0, ryx_ = 0, ryy_ = 0;                    // p = R·(u, v) + centre
};

}  // namespace spmscan
