// test_creep_real.cpp: creep fitted on a real PNZT steps-and-holds record, the other one predicted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../real_data.hpp"
#include "fit/creep_fit.hpp"

namespace spmscan {
namespace {

// <repo>/../shared/data/pnzt/<name> (see its README.md): time_s, voltage_V, displacement_nm,
// voltage_corr_V; the drive is voltage_corr_V.
struct Record {
  std::vector<double> x, y;
  double rate = 0.0;
  std::vector<CreepHold> holds;
};

std::filesystem::path pnzt(const char* name) {
  return testing_data::real_loop_path().parent_path() / "pnzt" / name;
}

Record load(const char* name) {
  Record r;
  std::ifstream in(pnzt(name));
  std::string line;
  std::getline(in, line);  // header
  double t0 = 0.0, t1 = 0.0;
  while (std::getline(in, line)) {
    double t, v, d, vc;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &v, &d, &vc) != 4) continue;
    if (r.x.empty()) t0 = t;
    t1 = t;
    r.x.push_back(vc);
    r.y.push_back(d);
  }
  if (r.x.size() > 1) r.rate = static_cast<double>(r.x.size() - 1) / (t1 - t0);
  r.holds = find_holds(r.x, r.rate, 1.0);
  return r;
}

class RealCreep : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto f = pnzt("steps-holds-10s.csv");
    if (!std::filesystem::exists(f)) {
      if (testing_data::in_ci()) FAIL() << "the measured record " << f << " is missing under CI";
      GTEST_SKIP() << "SKIPPED, not passed: " << f << " is not beside this clone";
    }
  }
};

// Fitted on the first run (all five holds, ±1.4 kV and back), the law predicts the holds of the
// second no worse than no creep model and better than the default γ = 0.015. On this ceramic
// the ±1.4 kV and +1.0/1.2 kV holds switch its polarization (the displacement runs against the
// step), which no linear creep law describes: the fit says so by choosing γ ≈ 0.
TEST_F(RealCreep, PredictsTheOtherRunsHolds) {
  const Record a = load("steps-holds-10s.csv"), b = load("steps-holds-10s-15s.csv");
  ASSERT_EQ(a.holds.size(), 5u);
  ASSERT_EQ(b.holds.size(), 5u);
  CreepFitOptions o;
  o.settle_s = 0.0;
  auto f = fit_creep(a.x, a.y, a.rate, a.holds, o);
  ASSERT_TRUE(f.ok()) << f.error().message();
  CreepParams fitted = f->params, dflt{};
  fitted.sample_rate_hz = dflt.sample_rate_hz = b.rate;
  auto pf = predict_holds(&fitted, b.x, b.y, b.rate, b.holds, o);
  auto pd = predict_holds(&dflt, b.x, b.y, b.rate, b.holds, o);
  auto pn = predict_holds(nullptr, b.x, b.y, b.rate, b.holds, o);
  ASSERT_TRUE(pf.ok() && pd.ok() && pn.ok());
  std::printf(
      "real holds: law %s γ=%.4f; mean/max %% of range: fitted %.3f/%.3f, default "
      "%.3f/%.3f, none %.3f/%.3f\n",
      creep_law_name(f->law), f->log.params.gamma_per_decade, pf->mean_percent, pf->max_percent,
      pd->mean_percent, pd->max_percent, pn->mean_percent, pn->max_percent);
  EXPECT_LE(pf->mean_abs_error, pn->mean_abs_error * (1.0 + 1e-9));
  EXPECT_LT(pf->mean_abs_error, pd->mean_abs_error);
}

// In the record it was fitted on, the law explains the holds at least as well as no creep.
TEST_F(RealCreep, FitsItsOwnHoldsNoWorseThanNone) {
  const Record a = load("steps-holds-10s.csv");
  CreepFitOptions o;
  o.settle_s = 0.0;
  auto f = fit_creep(a.x, a.y, a.rate, a.holds, o);
  ASSERT_TRUE(f.ok());
  auto pf = predict_holds(&f->params, a.x, a.y, a.rate, a.holds, o);
  auto pn = predict_holds(nullptr, a.x, a.y, a.rate, a.holds, o);
  ASSERT_TRUE(pf.ok() && pn.ok());
  EXPECT_LE(pf->mean_abs_error, pn->mean_abs_error * (1.0 + 1e-9));
}

}  // namespace
}  // namespace spmscan
