// test_fit_real.cpp: the fit on a measured piezo loop (../shared/data/piezo-150V-1Hz.csv).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../real_data.hpp"
#include "fit/fit.hpp"
#include "model/approximation.hpp"
#include "model/loop.hpp"

namespace spmscan {
namespace {

std::filesystem::path data_path() {
  return testing_data::real_loop_path();
}

struct Measured {
  std::vector<double> t, x, y;  // time s, voltage V (the drive), displacement µm (the response)
};

// Rows ",t,displacement,voltage" (see ../shared/data/README.md), read once; empty when the file
// is missing (SetUp then skips outside CI and fails under CI, saying so).
const Measured& measured() {
  static const Measured m = [] {
    Measured r;
    std::ifstream in(data_path());
    std::string line;
    while (in && std::getline(in, line)) {
      double t, d, v;
      if (std::sscanf(line.c_str(), ",%lf,%lf,%lf", &t, &d, &v) == 3) {
        r.t.push_back(t);
        r.x.push_back(v);
        r.y.push_back(d);
      }
    }
    return r;
  }();
  return m;
}

// The samples with t0 ≤ t < t1.
Measured slice(const Measured& all, double t0, double t1) {
  Measured s;
  for (std::size_t i = 0; i < all.t.size(); ++i) {
    if (all.t[i] >= t0 && all.t[i] < t1) {
      s.t.push_back(all.t[i]);
      s.x.push_back(all.x[i]);
      s.y.push_back(all.y[i]);
    }
  }
  return s;
}

class RealLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    SPMSCAN_REQUIRE_REAL_DATA();
    ASSERT_EQ(measured().t.size(), 50001u)
        << "the measured loop " << data_path()
        << " is missing or incomplete (expected beside the repository, in ../shared/data)";
  }
  // The sine drive runs from t ≈ 3.356 s; cycle k (1 … 6) is [3.356 + k − 1, 3.356 + k).
  static Measured cycle(int k) { return slice(measured(), 2.356 + k, 3.356 + k); }
  static Measured six_cycles() { return slice(measured(), 3.356, 9.3562); }
  static Result<FitResult> fit(const Measured& m, FitModel model) {
    FitOptions o;
    o.model = model;
    return fit_loop(m.x, m.y, o);
  }
};

// Bounds a little above the measured values (⟨δ⟩ as 2020:90). Measured with the automatic
// (m, n) search: improved model (1, 5): 0.160 % on cycle 1 (it starts 0.1 s after the drive
// steps on, with a creep transient), 0.119–0.129 % on cycles 2–6, 0.139 % on all six; the 1995
// model (1, 1): 0.46–0.47 % per cycle, 0.462 % on all six. The noise alone (σ ≈ 0.047 µm)
// would give ⟨δ⟩ ≈ 0.096 %.
TEST_F(RealLoop, ImprovedModelOnTheFirstCycle) {
  const Measured m = cycle(1);
  ASSERT_GT(m.x.size(), 4900u);
  auto r = fit(m, FitModel::kImproved);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_LE(r->errors.mean_rel_percent, 0.2);
  EXPECT_TRUE(r->converged) << fit_status_name(r->status);
  EXPECT_EQ(r->x_reversals, 2);
  EXPECT_EQ(r->y_reversals, 2);
}

TEST_F(RealLoop, ImprovedModelOnTheSecondCycle) {
  auto r = fit(cycle(2), FitModel::kImproved);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_LE(r->errors.mean_rel_percent, 0.15);
  EXPECT_TRUE(r->converged) << fit_status_name(r->status);
}

TEST_F(RealLoop, SixCyclesImprovedBeats1995) {
  const Measured m = six_cycles();
  auto improved = fit(m, FitModel::kImproved);
  auto old = fit(m, FitModel::k1995);
  ASSERT_TRUE(improved.ok()) << improved.error().message();
  ASSERT_TRUE(old.ok()) << old.error().message();
  EXPECT_EQ(improved->x_reversals, 12);
  EXPECT_LE(improved->errors.mean_rel_percent, 0.17);
  EXPECT_LE(old->errors.mean_rel_percent, 0.55);
  EXPECT_LT(improved->errors.mean_rel_percent, 0.4 * old->errors.mean_rel_percent);
  // The loop the data describe: a ±150 V drive, ±19.5 µm, split ±20 … 23 V about the origin.
  for (const auto* r : {&improved.value(), &old.value()}) {
    const LoopParams& p = r->params;
    EXPECT_NEAR(p.by, 19.55, 0.1);
    EXPECT_NEAR(p.y0, -0.07, 0.05);
    EXPECT_NEAR(p.x0, 0.0, 0.5);
    EXPECT_GT(p.a, 19.0);
    EXPECT_LT(p.a, 23.0);
    EXPECT_GT(p.bx, 147.0);
    EXPECT_LE(p.bx, 151.0);
  }
  // The errors agree with the model library's own approximation_errors on this clean drive.
  const auto e = approximation_errors(Loop::make(improved->params).value(), m.x, m.y);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e->mean_rel_percent, improved->errors.mean_rel_percent,
              0.02 * improved->errors.mean_rel_percent);
  EXPECT_NEAR(e->rms, improved->errors.rms, 0.02 * improved->errors.rms);
}

}  // namespace
}  // namespace spmscan
