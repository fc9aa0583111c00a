// window.cpp: validation and the affine maps of the scan window (targets and plane).
#include "scan/window.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::num;
using check::within;

constexpr double kMaxSlope = WindowConfig::kMaxPlaneSlope;

}  // namespace

Result<bool> Window::check_calibration(const std::array<double, 4>& m) {
  constexpr double kMaxEntry = WindowConfig::kMaxCalibrationEntry;
  for (int i = 0; i < 4; ++i) {
    if (!within(m[i], -kMaxEntry, kMaxEntry))
      return bad("calibration[" + std::to_string(i) + "]", m[i], "−10 … 10");
  }
  const double det = m[0] * m[3] - m[1] * m[2];
  if (!within(det, WindowConfig::kMinCalibrationDet, WindowConfig::kMaxCalibrationDet)) {
    return ParamError{
        "calibration",
        "[" + num(m[0]) + ", " + num(m[1]) + "; " + num(m[2]) + ", " + num(m[3]) + "]",
        "a matrix with determinant 0.1 … 10",
        "its determinant is " + num(det) +
            ": cross-talk corrections are near the identity and keep orientation"};
  }
  return true;
}

Result<Window> Window::make(const WindowConfig& c) {
  if (!(c.size_x_nm > 0.0 && c.size_x_nm <= kMaxNm))
    return bad("size_x_nm", c.size_x_nm, "0 < size_x_nm ≤ 1e9 nm");
  if (!(c.size_y_nm > 0.0 && c.size_y_nm <= kMaxNm))
    return bad("size_y_nm", c.size_y_nm, "0 < size_y_nm ≤ 1e9 nm");
  if (!within(c.centre_x_nm, -kMaxNm, kMaxNm))
    return bad("centre_x_nm", c.centre_x_nm, "−1e9 … 1e9 nm");
  if (!within(c.centre_y_nm, -kMaxNm, kMaxNm))
    return bad("centre_y_nm", c.centre_y_nm, "−1e9 … 1e9 nm");
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (!within(c.rotation_rad, -kTwoPi, kTwoPi))
    return bad("rotation_rad", c.rotation_rad, "−2π … 2π rad");
  if (auto r = check_calibration(c.calibration); !r) return r.error();
  const auto& m = c.calibration;
  if (!within(c.plane_gx, -kMaxSlope, kMaxSlope))
    return bad("plane_gx", c.plane_gx, "−1 … 1 (nm/nm, at most 45°)");
  if (!within(c.plane_gy, -kMaxSlope, kMaxSlope))
    return bad("plane_gy", c.plane_gy, "−1 … 1 (nm/nm, at most 45°)");

  Window w;
  w.cfg_ = c;
  const double cs = std::cos(c.rotation_rad), sn = std::sin(c.rotation_rad);
  const double hx = 0.5 * c.size_x_nm, hy = 0.5 * c.size_y_nm;
  // Frame → sample: p = centre + [cs·hx, −sn·hy; sn·hx, cs·hy]·(u, v).
  const double rxx = cs * hx, rxy = -sn * hy, ryx = sn * hx, ryy = cs * hy;
  w.rxx_ = rxx;
  w.rxy_ = rxy;
  w.ryx_ = ryx;
  w.ryy_ = ryy;
  w.axx_ = m[0] * rxx + m[1] * ryx;
  w.axy_ = m[0] * rxy + m[1] * ryy;
  w.ayx_ = m[2] * rxx + m[3] * ryx;
  w.ayy_ = m[2] * rxy + m[3] * ryy;
  w.bx_ = m[0] * c.centre_x_nm + m[1] * c.centre_y_nm;
  w.by_ = m[2] * c.centre_x_nm + m[3] * c.centre_y_nm;
  w.gu_ = c.plane_gx * rxx + c.plane_gy * ryx;
  w.gv_ = c.plane_gx * rxy + c.plane_gy * ryy;
  w.g0_ = c.plane_gx * c.centre_x_nm + c.plane_gy * c.centre_y_nm;
  return w;
}

AxisNm Window::at(double u, double v) const {
  return {bx_ + axx_ * u + axy_ * v, by_ + ayx_ * u + ayy_ * v};
}

void Window::map(std::span<const double> u, std::span<const double> v, AxisNm offset,
                 std::span<double> x, std::span<double> y) const {
  const std::size_t n = std::min({u.size(), v.size(), x.size(), y.size()});
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = (bx_ + axx_ * u[i] + axy_ * v[i]) + offset.x;
    y[i] = (by_ + ayx_ * u[i] + ayy_ * v[i]) + offset.y;
  }
}

double Window::plane_at(double u, double v) const {
  return g0_ + gu_ * u + gv_ * v;
}

void Window::plane(std::span<const double> u, std::span<const double> v,
                   std::span<double> z) const {
  const std::size_t n = std::min({u.size(), v.size(), z.size()});
  for (std::size_t i = 0; i < n; ++i)
    z[i] = g0_ + gu_ * u[i] + gv_ * v[i];
}

AxisBox Window::box(double u_extent) const {
  return box(u_extent, 1.0);
}

AxisBox Window::box(double u_extent, double v_extent) const {
  AxisBox b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (double u : {-u_extent, u_extent}) {
    for (double v : {-v_extent, v_extent}) {
      const AxisNm t = at(u, v);
      b.x_min = std::min(b.x_min, t.x);
      b.x_max = std::max(b.x_max, t.x);
      b.y_min = std::min(b.y_min, t.y);
      b.y_max = std::max(b.y_max, t.y);
    }
  }
  return b;
}

AxisNm Window::sample_at(double u, double v) const {
  return {cfg_.centre_x_nm + rxx_ * u + rxy_ * v, cfg_.centre_y_nm + ryx_ * u + ryy_ * v};
}

AxisNm Window::axis_at_sample(AxisNm p) const {
  const auto& m = cfg_.calibration;
  return {m[0] * p.x + m[1] * p.y, m[2] * p.x + m[3] * p.y};
}

bool Window::frame_of_sample(AxisNm p, double* u, double* v) const {
  // R is a rotation times diag(size_x/2, size_y/2): its inverse is diag(2/size)·Rᵀ.
  const double dx = p.x - cfg_.centre_x_nm, dy = p.y - cfg_.centre_y_nm;
  const double hx = 0.5 * cfg_.size_x_nm, hy = 0.5 * cfg_.size_y_nm;
  *u = (rxx_ * dx + ryx_ * dy) / (hx * hx);
  *v = (rxy_ * dx + ryy_ * dy) / (hy * hy);
  return std::abs(*u) <= 1.0 && std::abs(*v) <= 1.0;
}

}  // namespace spmscan
