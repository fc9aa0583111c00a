// test_drift.cpp: the user's drift, the sum of the components and its saturation per axis.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "scan/drift.hpp"
#include "scan/thermal.hpp"
#include "scan/window.hpp"

namespace spmscan {
namespace {

TEST(UserDrift, VelocityAlone) {
  const UserDrift d = UserDrift::make({.velocity_nm_s = {0.5, -0.25}}).value();
  EXPECT_EQ(d.at(0.0), (AxisNm{0.0, 0.0}));
  EXPECT_NEAR(d.at(100.0).x, 50.0, 1e-12);
  EXPECT_NEAR(d.at(100.0).y, -25.0, 1e-12);
  EXPECT_EQ(d.at(-5.0), (AxisNm{0.0, 0.0}));  // before the start: nothing yet
  EXPECT_EQ(d.at(NAN), (AxisNm{0.0, 0.0}));
}

// A table is interpolated linearly, held before its first knot and continued at the velocity
// after its last.
TEST(UserDrift, TableInterpolatesHoldsAndContinues) {
  UserDriftConfig c;
  c.table = {{10.0, {1.0, 2.0}}, {20.0, {3.0, -2.0}}, {40.0, {3.0, 0.0}}};
  c.velocity_nm_s = {0.1, 0.0};
  const UserDrift d = UserDrift::make(c).value();
  EXPECT_EQ(d.at(0.0), (AxisNm{1.0, 2.0}));
  EXPECT_EQ(d.at(10.0), (AxisNm{1.0, 2.0}));
  EXPECT_NEAR(d.at(15.0).x, 2.0, 1e-12);
  EXPECT_NEAR(d.at(15.0).y, 0.0, 1e-12);
  EXPECT_EQ(d.at(20.0), (AxisNm{3.0, -2.0}));
  EXPECT_NEAR(d.at(35.0).y, -0.5, 1e-12);
  EXPECT_EQ(d.at(40.0), (AxisNm{3.0, 0.0}));
  EXPECT_NEAR(d.at(50.0).x, 4.0, 1e-12);
  EXPECT_NEAR(d.at(50.0).y, 0.0, 1e-12);

  // Randomized: the offset is continuous and piecewise linear between knots.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 60.0);
  for (int i = 0; i < 1000; ++i) {
    const double t = uni(rng);
    const AxisNm a = d.at(t), b = d.at(t + 1e-6);
    EXPECT_NEAR(a.x, b.x, 1e-6) << t;
    EXPECT_NEAR(a.y, b.y, 1e-6) << t;
  }
}

DriftLimiter limiter_for(const Window& w, double u_extent, double range, double margin) {
  DriftLimitsConfig c;
  c.x_min_nm = c.y_min_nm = -range;
  c.x_max_nm = c.y_max_nm = range;
  c.margin_nm = margin;
  return DriftLimiter::make(c, w.box(u_extent)).value();
}

TEST(DriftLimiter, ComponentsSumAndStayVisible) {
  const Window w = Window::make({.size_x_nm = 200.0, .size_y_nm = 200.0}).value();
  const DriftLimiter l = limiter_for(w, 1.0, 1000.0, 0.0);
  DriftComponents c;
  c.user = {10.0, -4.0};
  c.thermal = {-2.5, 1.5};
  const DriftStatus s = l.apply(c);
  EXPECT_EQ(s.components.user, c.user);
  EXPECT_EQ(s.components.thermal, c.thermal);
  EXPECT_EQ(s.components.image, (AxisNm{0.0, 0.0}));  // the slot of a later issue: zero
  EXPECT_EQ(s.requested, (AxisNm{7.5, -2.5}));
  EXPECT_EQ(s.applied, s.requested);
  EXPECT_FALSE(s.saturated_x);
  EXPECT_FALSE(s.saturated_y);

  c.image = {1.0, 1.0};  // the image slot adds in like the others
  EXPECT_EQ(l.apply(c).requested, (AxisNm{8.5, -1.5}));
}

// A window of ±440 nm (overscan included) in a ±500 nm range with a 10 nm margin may move by
// ±50 nm; beyond that the axis stops at the limit and says so, the other axis carries on.
TEST(DriftLimiter, SaturatesPerAxisAtTheRangeMinusTheMargin) {
  const Window w = Window::make({.size_x_nm = 800.0, .size_y_nm = 800.0}).value();
  const DriftLimiter l = limiter_for(w, 1.1, 500.0, 10.0);
  EXPECT_NEAR(l.offset_max().x, 50.0, 1e-9);  // 500 − 10 − 440
  EXPECT_NEAR(l.offset_min().x, -50.0, 1e-9);
  EXPECT_NEAR(l.offset_max().y, 90.0, 1e-9);  // the slow axis has no overscan: 500 − 10 − 400
  DriftComponents c;
  c.user = {30.0, 20.0};
  c.thermal = {40.0, 0.0};  // x asks for 70 nm
  DriftStatus s = l.apply(c);
  EXPECT_TRUE(s.saturated_x);
  EXPECT_FALSE(s.saturated_y);
  EXPECT_NEAR(s.applied.x, 50.0, 1e-9);
  EXPECT_EQ(s.applied.y, 20.0);
  EXPECT_EQ(s.requested.x, 70.0);  // what was asked stays visible
  // The window's far edge lands exactly on the limit.
  EXPECT_NEAR(w.box(1.1).x_max + s.applied.x, 490.0, 1e-9);

  c.thermal = {-60.0, -150.0};  // back inside on x; y now below its limit
  s = l.apply(c);
  EXPECT_FALSE(s.saturated_x);
  EXPECT_TRUE(s.saturated_y);
  EXPECT_EQ(s.applied.x, -30.0);
  EXPECT_NEAR(s.applied.y, -90.0, 1e-9);
}

// The limits follow the rotated window's true extent in axis coordinates.
TEST(DriftLimiter, RotatedWindowSaturatesAtItsCorners) {
  const Window w =
      Window::make({.size_x_nm = 400.0, .size_y_nm = 400.0, .rotation_rad = std::numbers::pi / 4})
          .value();
  const DriftLimiter l = limiter_for(w, 1.0, 500.0, 0.0);
  const double half_diagonal = 200.0 * std::sqrt(2.0);
  EXPECT_NEAR(l.offset_max().x, 500.0 - half_diagonal, 1e-9);
  EXPECT_NEAR(l.offset_min().y, -(500.0 - half_diagonal), 1e-9);
  DriftComponents c;
  c.user = {500.0 - half_diagonal + 1.0, 0.0};
  EXPECT_TRUE(l.apply(c).saturated_x);
  c.user.x -= 2.0;
  EXPECT_FALSE(l.apply(c).saturated_x);
}

// The chain: thermal and user offsets, saturated, shift the window's targets.
TEST(DriftLimiter, AppliedOffsetShiftsTheTargets) {
  const Window w = Window::make({.size_x_nm = 100.0, .size_y_nm = 100.0}).value();
  const DriftLimiter l = limiter_for(w, 1.0, 1000.0, 5.0);
  ThermalConfig tc;
  tc.x = {.joule_per_v_nm = 1e-8,
          .resistance_k_per_w = 10.0,
          .time_constant_s = 5.0,
          .beta_per_k = 5e-6,
          .length_m = 0.02};
  ThermalModel th = ThermalModel::make(tc).value();
  th.step({.area_v_nm = 1e5, .cycle_rate_hz = 10.0}, {}, 1000.0);  // 10 mW for 200 τ
  const UserDrift user = UserDrift::make({.velocity_nm_s = {0.0, 0.2}}).value();
  DriftComponents c;
  c.user = user.at(50.0);
  c.thermal = th.offset();
  const DriftStatus s = l.apply(c);
  EXPECT_NEAR(s.applied.x, -10.0, 1e-9);  // β·l·R·P = 5e-6 · 0.02 · 0.1 K = 10 nm
  EXPECT_NEAR(s.applied.y, 10.0, 1e-12);
  const std::vector<double> u{-1.0, 0.0, 1.0}, v{1.0, 0.0, -1.0};
  std::vector<double> x(3), y(3);
  w.map(u, v, s.applied, x, y);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(x[i], 50.0 * u[i] - 10.0, 1e-9);
    EXPECT_NEAR(y[i], 50.0 * v[i] + 10.0, 1e-9);
  }
}

TEST(DriftLimiter, RefusesAWindowThatDoesNotFit) {
  const Window w = Window::make({.size_x_nm = 800.0, .centre_x_nm = 150.0}).value();
  DriftLimitsConfig c;
  c.x_min_nm = c.y_min_nm = -500.0;
  c.x_max_nm = c.y_max_nm = 500.0;
  const auto r = DriftLimiter::make(c, w.box(1.0));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "window.x");
  EXPECT_EQ(r.error().kind, ErrorKind::kRange);  // valid values, a window too wide
  EXPECT_EQ(DriftLimiter::axis_outside(c, w.box(1.0)), 0);
  EXPECT_NE(r.error().value.find("550"), std::string::npos) << r.error().message();
  EXPECT_TRUE(DriftLimiter::make(c, Window::make({.size_x_nm = 700.0}).value().box(1.0)).ok());
  EXPECT_EQ(DriftLimiter::axis_outside(c, Window::make({.size_x_nm = 700.0}).value().box(1.0)), -1);
  const Window tall = Window::make({.size_y_nm = 1200.0}).value();
  EXPECT_EQ(DriftLimiter::axis_outside(c, tall.box(1.0)), 1);
  EXPECT_EQ(DriftLimiter::make(c, tall.box(1.0)).error().field, "window.y");
}

TEST(DriftValidation, NamesTheField) {
  const auto v = UserDrift::make({.velocity_nm_s = {0.0, NAN}});
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "velocity_nm_s.y");

  UserDriftConfig t;
  t.table = {{0.0, {}}, {5.0, {}}, {5.0, {}}};
  auto r = UserDrift::make(t);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "table[2].t_s");
  EXPECT_EQ(r.error().value, "5");
  t.table = {{0.0, {}}, {5.0, {INFINITY, 0.0}}};
  r = UserDrift::make(t);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "table[1].offset.x");
  t.table = {{-1.0, {}}};
  EXPECT_EQ(UserDrift::make(t).error().field, "table[0].t_s");

  const Window w = Window::make({.size_x_nm = 100.0, .size_y_nm = 100.0}).value();
  const struct {
    DriftLimitsConfig c;
    const char* field;
  } cases[] = {
      {{.x_min_nm = 10.0, .x_max_nm = -10.0}, "x_max_nm"},
      {{.y_min_nm = NAN}, "y_min_nm"},
      {{.margin_nm = -1.0}, "margin_nm"},
      {{.margin_nm = 1000.0}, "margin_nm"},  // nothing left of a ±1000 nm range
      {{.margin_nm = 960.0}, "window.x"},    // fits the range, not the window
  };
  for (const auto& k : cases) {
    const auto l = DriftLimiter::make(k.c, w.box(1.0));
    ASSERT_FALSE(l.ok()) << k.field;
    EXPECT_EQ(l.error().field, k.field);
    // Only the window's fit is a range refusal; the rest are invalid values.
    EXPECT_EQ(l.error().kind,
              std::string(k.field) == "window.x" ? ErrorKind::kRange : ErrorKind::kInvalid);
    EXPECT_FALSE(l.error().allowed.empty());
  }
}

}  // namespace
}  // namespace spmscan
