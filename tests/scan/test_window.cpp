// test_window.cpp: the window transform — corners, rotation, calibration, plane, box, errors.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "scan/raster.hpp"
#include "scan/window.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;
using Mat = std::array<double, 4>;  // row-major 2×2

Mat inverse(const Mat& m) {
  const double d = m[0] * m[3] - m[1] * m[2];
  return {m[3] / d, -m[1] / d, -m[2] / d, m[0] / d};
}

AxisNm apply(const Mat& m, AxisNm p) {
  return {m[0] * p.x + m[1] * p.y, m[2] * p.x + m[3] * p.y};
}

// The scanner's true displacement of axis targets t, for a measured cross-talk M: M·t.
AxisNm true_position(const Mat& cross_talk, AxisNm targets) {
  return apply(cross_talk, targets);
}

TEST(Window, CornersWithRotationByAQuarterTurn) {
  WindowConfig c;
  c.size_x_nm = 200.0;
  c.size_y_nm = 100.0;
  c.centre_x_nm = 10.0;
  c.centre_y_nm = 20.0;
  c.rotation_rad = kPi / 2;  // the fast axis u now runs along +y, v along −x
  const Window w = Window::make(c).value();
  const struct {
    double u, v, x, y;
  } corners[] = {{1, 1, 10 - 50, 20 + 100},
                 {-1, 1, 10 - 50, 20 - 100},
                 {1, -1, 10 + 50, 20 + 100},
                 {-1, -1, 10 + 50, 20 - 100}};
  for (const auto& k : corners) {
    const AxisNm t = w.at(k.u, k.v);
    EXPECT_NEAR(t.x, k.x, 1e-12) << k.u << " " << k.v;
    EXPECT_NEAR(t.y, k.y, 1e-12) << k.u << " " << k.v;
  }
  const AxisNm centre = w.at(0.0, 0.0);
  EXPECT_EQ(centre.x, 10.0);
  EXPECT_EQ(centre.y, 20.0);
}

// With rotation and a calibration that inverts the measured cross-talk, the scanner's true
// displacement at each frame corner is where the rotated window asks.
TEST(Window, CornersLandWhereAskedWithRotationAndCalibration) {
  std::mt19937 rng(46);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat cross_talk{1.0 + 0.1 * uni(rng), 0.08 * uni(rng), 0.08 * uni(rng),
                         1.0 + 0.1 * uni(rng)};
    WindowConfig c;
    c.size_x_nm = 50.0 + 5000.0 * (1.0 + uni(rng));
    c.size_y_nm = 50.0 + 5000.0 * (1.0 + uni(rng));
    c.centre_x_nm = 3000.0 * uni(rng);
    c.centre_y_nm = 3000.0 * uni(rng);
    c.rotation_rad = kPi * uni(rng);
    c.calibration = inverse(cross_talk);
    const Window w = Window::make(c).value();
    const double cs = std::cos(c.rotation_rad), sn = std::sin(c.rotation_rad);
    for (double u : {-1.0, 1.0}) {
      for (double v : {-1.0, 1.0}) {
        const double px = u * c.size_x_nm / 2, py = v * c.size_y_nm / 2;
        const AxisNm want{c.centre_x_nm + cs * px - sn * py, c.centre_y_nm + sn * px + cs * py};
        const AxisNm got = true_position(cross_talk, w.at(u, v));
        EXPECT_NEAR(got.x, want.x, 1e-9 * c.size_x_nm) << trial;
        EXPECT_NEAR(got.y, want.y, 1e-9 * c.size_y_nm) << trial;
      }
    }
  }
}

// Axes 3° off orthogonal: with the calibration the true frame is a rectangle of the asked
// size; without it, it is not.
TEST(Window, CalibrationUndoesNonOrthogonality) {
  const double gamma = 3.0 * kPi / 180;
  const Mat skewed{1.0, std::sin(gamma), 0.0, std::cos(gamma)};  // Y axis leans towards +x
  for (bool calibrated : {true, false}) {
    WindowConfig c;
    c.size_x_nm = 400.0;
    c.size_y_nm = 300.0;
    c.rotation_rad = 0.3;
    if (calibrated) c.calibration = inverse(skewed);
    const Window w = Window::make(c).value();
    const AxisNm o = true_position(skewed, w.at(-1, -1));
    const AxisNm ex = true_position(skewed, w.at(1, -1));
    const AxisNm ey = true_position(skewed, w.at(-1, 1));
    const double ux = ex.x - o.x, uy = ex.y - o.y, vx = ey.x - o.x, vy = ey.y - o.y;
    const double dot = ux * vx + uy * vy;
    if (calibrated) {
      EXPECT_NEAR(dot, 0.0, 1e-7);
      EXPECT_NEAR(std::hypot(ux, uy), 400.0, 1e-9);
      EXPECT_NEAR(std::hypot(vx, vy), 300.0, 1e-9);
    } else {
      EXPECT_GT(std::abs(dot), 400.0 * 300.0 * 0.5 * std::sin(gamma));
    }
  }
}

// map() is at() plus the offset, bit for bit; plane() is plane_at().
TEST(Window, BlockMapsAgreeWithThePointMaps) {
  WindowConfig c;
  c.size_x_nm = 777.0;
  c.size_y_nm = 333.0;
  c.centre_x_nm = -12.5;
  c.centre_y_nm = 40.25;
  c.rotation_rad = 0.7;
  c.calibration = {1.02, 0.03, -0.01, 0.98};
  c.plane_gx = 0.01;
  c.plane_gy = -0.02;
  const Window w = Window::make(c).value();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.3, 1.3);
  std::vector<double> u(1000), v(1000), x(1000), y(1000), z(1000);
  for (std::size_t i = 0; i < u.size(); ++i) {
    u[i] = uni(rng);
    v[i] = uni(rng);
  }
  const AxisNm offset{3.5, -7.25};
  w.map(u, v, offset, x, y);
  w.plane(u, v, z);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const AxisNm t = w.at(u[i], v[i]);
    const double tx = t.x + offset.x, ty = t.y + offset.y, tz = w.plane_at(u[i], v[i]);
    ASSERT_EQ(std::memcmp(&x[i], &tx, sizeof tx), 0) << i;
    ASSERT_EQ(std::memcmp(&y[i], &ty, sizeof ty), 0) << i;
    ASSERT_EQ(std::memcmp(&z[i], &tz, sizeof tz), 0) << i;
  }
}

// The plane height is gx·x + gy·y at the sample point, whatever the calibration.
TEST(Window, PlaneFollowsTheSamplePoint) {
  WindowConfig c;
  c.size_x_nm = 1000.0;
  c.size_y_nm = 500.0;
  c.centre_x_nm = 100.0;
  c.centre_y_nm = -200.0;
  c.rotation_rad = kPi / 6;
  c.calibration = {1.05, 0.02, 0.01, 0.97};
  c.plane_gx = 0.02;
  c.plane_gy = -0.01;
  const Window w = Window::make(c).value();
  const double cs = std::cos(c.rotation_rad), sn = std::sin(c.rotation_rad);
  for (double u : {-1.0, 0.0, 1.0}) {
    for (double v : {-1.0, 0.5, 1.0}) {
      const double px = u * 500.0, py = v * 250.0;
      const double x = 100.0 + cs * px - sn * py, y = -200.0 + sn * px + cs * py;
      EXPECT_NEAR(w.plane_at(u, v), 0.02 * x - 0.01 * y, 1e-12) << u << " " << v;
    }
  }
  EXPECT_NEAR(w.plane_at(0, 0), 0.02 * 100.0 + 0.01 * 200.0, 1e-15);
}

// Every raster sample, overscan and return included, maps inside box(stroke extent), and the
// box is reached.
TEST(Window, BoxHoldsTheWholeRaster) {
  RasterConfig rc;
  rc.pixels_per_line = 32;
  rc.lines = 8;
  rc.line_rate_hz = 4.0;
  rc.sample_rate_hz = 4000.0;
  rc.overscan = 0.1;
  const Raster r = Raster::make(rc).value();
  WindowConfig c;
  c.size_x_nm = 600.0;
  c.size_y_nm = 400.0;
  c.centre_x_nm = 50.0;
  c.rotation_rad = 0.4;
  c.calibration = {1.0, 0.05, 0.0, 1.0};
  const Window w = Window::make(c).value();
  const AxisBox b = w.box(r.timing().stroke_extent);
  const std::size_t n = r.timing().frame_samples;
  std::vector<double> u(n), v(n), x(n), y(n);
  std::vector<RasterTag> t(n);
  RasterState s;
  r.fill(s, u, v, t);
  w.map(u, v, {}, x, y);
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_GE(x[i], b.x_min - 1e-9);
    EXPECT_LE(x[i], b.x_max + 1e-9);
    EXPECT_GE(y[i], b.y_min - 1e-9);
    EXPECT_LE(y[i], b.y_max + 1e-9);
    x_lo = std::min(x_lo, x[i]);
    x_hi = std::max(x_hi, x[i]);
  }
  // The box is the frame's corners: the raster comes within a row and a sample of it.
  EXPECT_LT(x_lo - b.x_min, 0.2 * (b.x_max - b.x_min));
  EXPECT_LT(b.x_max - x_hi, 0.2 * (b.x_max - b.x_min));
  // Over a grid of the region (corners included) the extremes are the box's.
  const double ue = r.timing().stroke_extent;
  AxisBox g{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const AxisNm p = w.at(ue * (i / 5.0 - 1.0), j / 5.0 - 1.0);
      g = {std::min(g.x_min, p.x), std::max(g.x_max, p.x), std::min(g.y_min, p.y),
           std::max(g.y_max, p.y)};
    }
  }
  EXPECT_NEAR(g.x_min, b.x_min, 1e-9);
  EXPECT_NEAR(g.x_max, b.x_max, 1e-9);
  EXPECT_NEAR(g.y_min, b.y_min, 1e-9);
  EXPECT_NEAR(g.y_max, b.y_max, 1e-9);
}

TEST(Window, ValidationNamesTheField) {
  struct Case {
    void (*mutate)(WindowConfig&);
    const char* field;
  };
  const Case cases[] = {
      {[](WindowConfig& c) { c.size_x_nm = 0.0; }, "size_x_nm"},
      {[](WindowConfig& c) { c.size_y_nm = NAN; }, "size_y_nm"},
      {[](WindowConfig& c) { c.centre_x_nm = INFINITY; }, "centre_x_nm"},
      {[](WindowConfig& c) { c.centre_y_nm = -2e9; }, "centre_y_nm"},
      {[](WindowConfig& c) { c.rotation_rad = 90.0; }, "rotation_rad"},  // degrees, not radians
      {[](WindowConfig& c) { c.calibration[2] = NAN; }, "calibration[2]"},
      {[](WindowConfig& c) {
         c.calibration = {1.0, 1.0, 1.0, 1.0};
       },
       "calibration"},
      {[](WindowConfig& c) {
         c.calibration = {0.0, 1.0, 1.0, 0.0};
       },
       "calibration"},  // mirror
      {[](WindowConfig& c) { c.plane_gx = 2.0; }, "plane_gx"},
      {[](WindowConfig& c) { c.plane_gy = -1.5; }, "plane_gy"},
  };
  for (const Case& k : cases) {
    WindowConfig c;
    k.mutate(c);
    const auto r = Window::make(c);
    ASSERT_FALSE(r.ok()) << k.field;
    EXPECT_EQ(r.error().field, k.field);
    EXPECT_FALSE(r.error().value.empty()) << k.field;
    EXPECT_FALSE(r.error().allowed.empty()) << k.field;
  }
  EXPECT_TRUE(Window::make(WindowConfig{}).ok());
}

}  // namespace
}  // namespace spmscan

namespace spmscan {
namespace {

// The calibration rule has one home (Window::check_calibration, WindowConfig's bounds): make()
// and the daemon's codec both apply it.
TEST(WindowCalibration, RuleAndBoundsAreWindowConfigs) {
  EXPECT_TRUE(Window::check_calibration({1.02, 0.03, -0.01, 0.98}).ok());
  const auto mirror = Window::check_calibration({-1.0, 0.0, 0.0, 1.0});
  ASSERT_FALSE(mirror.ok());
  EXPECT_EQ(mirror.error().field, "calibration");
  EXPECT_FALSE(Window::check_calibration({0.3, 0.0, 0.0, 0.3}).ok());   // det 0.09 < 0.1
  EXPECT_TRUE(Window::check_calibration({0.32, 0.0, 0.0, 0.32}).ok());  // det 0.1024
  EXPECT_EQ(Window::check_calibration({1.0, 0.0, 0.0, 10.5}).error().field, "calibration[3]");
  WindowConfig c;
  c.calibration = {-1.0, 0.0, 0.0, 1.0};
  EXPECT_EQ(Window::make(c).error().field, "calibration");
}

}  // namespace
}  // namespace spmscan
