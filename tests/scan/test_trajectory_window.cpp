// test_trajectory_window.cpp: the window's sample-coordinate maps and the two-sided box.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "scan/window.hpp"

namespace spmscan {
namespace {

WindowConfig skewed_window() {
  WindowConfig c;
  c.size_x_nm = 300.0;
  c.size_y_nm = 120.0;
  c.centre_x_nm = -40.0;
  c.centre_y_nm = 75.0;
  c.rotation_rad = 0.7;
  c.calibration = {1.05, 0.03, -0.02, 0.97};
  return c;
}

TEST(WindowSample, SampleAtIsTheRotatedScaledFrame) {
  WindowConfig c = skewed_window();
  c.rotation_rad = std::numbers::pi / 2;  // u along +y, v along −x
  const Window w = Window::make(c).value();
  const AxisNm corner = w.sample_at(1.0, 1.0);
  EXPECT_NEAR(corner.x, -40.0 - 60.0, 1e-9);
  EXPECT_NEAR(corner.y, 75.0 + 150.0, 1e-9);
  const AxisNm centre = w.sample_at(0.0, 0.0);
  EXPECT_EQ(centre.x, -40.0);
  EXPECT_EQ(centre.y, 75.0);
}

TEST(WindowSample, AxisAtSampleComposesToAt) {
  const Window w = Window::make(skewed_window()).value();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double u = d(rng), v = d(rng);
    const AxisNm direct = w.at(u, v);
    const AxisNm composed = w.axis_at_sample(w.sample_at(u, v));
    EXPECT_NEAR(composed.x, direct.x, 1e-9);
    EXPECT_NEAR(composed.y, direct.y, 1e-9);
  }
  const AxisNm p = w.axis_at_sample({100.0, -50.0});
  EXPECT_DOUBLE_EQ(p.x, 1.05 * 100.0 + 0.03 * -50.0);
  EXPECT_DOUBLE_EQ(p.y, -0.02 * 100.0 + 0.97 * -50.0);
}

TEST(WindowSample, FrameOfSampleInvertsSampleAt) {
  const Window w = Window::make(skewed_window()).value();
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> d(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double u = d(rng), v = d(rng);
    double bu = 9, bv = 9;
    const bool inside = w.frame_of_sample(w.sample_at(u, v), &bu, &bv);
    EXPECT_NEAR(bu, u, 1e-12);
    EXPECT_NEAR(bv, v, 1e-12);
    EXPECT_EQ(inside, std::abs(u) <= 1.0 && std::abs(v) <= 1.0) << u << ", " << v;
  }
}

TEST(WindowSample, BoxWithVExtentHoldsTheRegion) {
  const Window w = Window::make(skewed_window()).value();
  const AxisBox b = w.box(1.2, 1.3);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> du(-1.2, 1.2), dv(-1.3, 1.3);
  for (int i = 0; i < 500; ++i) {
    const AxisNm t = w.at(du(rng), dv(rng));
    EXPECT_GE(t.x, b.x_min);
    EXPECT_LE(t.x, b.x_max);
    EXPECT_GE(t.y, b.y_min);
    EXPECT_LE(t.y, b.y_max);
  }
  const AxisBox one = w.box(1.2);
  const AxisBox same = w.box(1.2, 1.0);
  EXPECT_EQ(one.x_min, same.x_min);
  EXPECT_EQ(one.y_max, same.y_max);
  EXPECT_LT(b.x_min, one.x_min);  // the larger v extent widens the box
}

}  // namespace
}  // namespace spmscan
