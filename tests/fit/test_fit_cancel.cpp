// test_fit_cancel.cpp: FitOptions/FamilyFitOptions::should_stop — polled between iterations,
// and a fit asked to stop ends at once (issue 11 §2: a cancellable model.fit).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "family/family.hpp"
#include "fit/family_fit.hpp"
#include "fit/fit.hpp"

namespace spmscan {
namespace {

// A 5-cycle hysteretic loop of `n` points (as the daemon's heavy fit request).
void loop_points(int n, std::vector<double>& x, std::vector<double>& y) {
  for (int i = 0; i < n; ++i) {
    const double t = 10.0 * std::numbers::pi * i / n;
    x.push_back(100.0 * std::sin(t));
    y.push_back(300.0 * std::sin(t) - 40.0 * std::cos(t));
  }
}

TEST(FitCancel, FitLoopPollsBetweenIterationsAndStopsWhenAsked) {
  std::vector<double> x, y;
  loop_points(4000, x, y);
  int polls = 0;
  FitOptions o;
  o.should_stop = [&] {
    ++polls;
    return false;
  };
  auto full = fit_loop(x, y, o);
  ASSERT_TRUE(full.ok()) << full.error().message();
  EXPECT_TRUE(full->converged);
  const int all = polls;
  EXPECT_GT(all, 10);  // polled once per iteration of every run

  polls = 0;
  o.should_stop = [&] { return ++polls > 3; };
  auto stopped = fit_loop(x, y, o);
  // Every run after the third poll ends before its first iteration: a few polls per run left.
  EXPECT_LT(polls, all / 2) << "polls " << polls << " of " << all;
  if (stopped.ok()) {
    EXPECT_FALSE(stopped->converged);
  }
}

TEST(FitCancel, FamilyFitStopsWhenAsked) {
  auto curve = make_family(default_family_spec(*family_by_name("backlash_gain")));
  ASSERT_TRUE(curve.ok());
  std::vector<double> x, y;
  for (int i = 0; i < 3000; ++i) {
    const auto p = curve.value()->at(6.0 * std::numbers::pi * i / 3000);
    x.push_back(p.x);
    y.push_back(p.y);
  }
  int polls = 0;
  FamilyFitOptions o;
  o.should_stop = [&] {
    ++polls;
    return false;
  };
  auto full = fit_family(x, y, o);
  ASSERT_TRUE(full.ok()) << full.error().message();
  EXPECT_EQ(polls, full->iterations);
  EXPECT_GT(polls, 0);
  polls = 0;
  o.should_stop = [&] { return ++polls > 0; };
  auto stopped = fit_family(x, y, o);
  ASSERT_TRUE(stopped.ok());
  EXPECT_EQ(stopped->iterations, 0);
  EXPECT_FALSE(stopped->converged);
  EXPECT_EQ(polls, 1);
}

}  // namespace
}  // namespace spmscan
