// test_creep_fit.cpp: creep identified from the simulated piezo's sensor through steps and holds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/creep_fit.hpp"
#include "fit/fit.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kRate = 10000.0;

// The simulated axis at 10 kHz, a sensor with 0.5 nm of noise; whatever creep law the sim has.
SimPiezo make_sim(std::uint64_t seed) {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.sigma_nm = 0.5;
  c.noise.seed = seed;
  return SimPiezo::make(c).value();
}

struct Record {
  std::vector<double> x, y;
  std::vector<CreepHold> holds;
};

// From rest at 0 V: ramps at 30 kV/s to each level, held hold_s; only the sensor is recorded.
Record steps(SimPiezo& sim, const std::vector<double>& levels, double hold_s) {
  Record r;
  sim.reset(0);
  double v = 0.0;
  auto push = [&](double volts) {
    sim.step(volts);
    r.x.push_back(volts);
    r.y.push_back(sim.sensor());
  };
  for (int i = 0; i < 1000; ++i)
    push(0.0);
  for (double target : levels) {
    const double dv = 30000.0 / kRate;
    while (std::abs(target - v) > dv) {
      v += target > v ? dv : -dv;
      push(v);
    }
    v = target;
    const std::size_t begin = r.x.size();
    for (int i = 0; i < static_cast<int>(hold_s * kRate); ++i)
      push(v);
    r.holds.push_back({begin, r.x.size()});
  }
  return r;
}

TEST(CreepFit, FindsTheHoldsOfARecord) {
  SimPiezo sim = make_sim(1);
  const Record r = steps(sim, {150.0, -100.0, 250.0}, 1.0);
  const auto found = find_holds(r.x, kRate, 0.5);
  ASSERT_EQ(found.size(), 3u);  // the rest at 0 V (0.1 s) is shorter than min_hold_s
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(double(found[j].begin), double(r.holds[j].begin), 2.0);
    EXPECT_NEAR(double(found[j].end), double(r.holds[j].end), 2.0);  // within the tolerance
  }
}

// Fitted on one record, the law predicts the holds of another (other sizes and signs) far
// better than no creep model, and no worse than the default γ = 0.015 law.
TEST(CreepFit, PredictsHoldsOfAnotherRecord) {
  SimPiezo sim = make_sim(2);
  const Record fit_rec = steps(sim, {200.0, -150.0, 100.0, -250.0, 50.0}, 3.0);
  auto f = fit_creep(fit_rec.x, fit_rec.y, kRate, fit_rec.holds);
  ASSERT_TRUE(f.ok()) << f.error().message();
  const Record test_rec = steps(sim, {-200.0, 250.0, -50.0, 150.0}, 4.0);
  auto fitted = predict_holds(&f->params, test_rec.x, test_rec.y, kRate, test_rec.holds);
  auto none = predict_holds(nullptr, test_rec.x, test_rec.y, kRate, test_rec.holds);
  const CreepParams def{.sample_rate_hz = kRate};
  auto dflt = predict_holds(&def, test_rec.x, test_rec.y, kRate, test_rec.holds);
  ASSERT_TRUE(fitted.ok() && none.ok() && dflt.ok());
  std::printf("law %s  log: γ=%.4f t0=%.4g rms=%.3f bic=%.1f  modes: %d rms=%.3f bic=%.1f\n",
              creep_law_name(f->law), f->log.params.gamma_per_decade, f->log.params.t0_s,
              f->log.rms, f->log.bic, f->modes.params.modes, f->modes.rms, f->modes.bic);
  std::printf("hold prediction mean/max %%: fitted %.4f/%.4f  default %.4f/%.4f  none %.4f/%.4f\n",
              fitted->mean_percent, fitted->max_percent, dflt->mean_percent, dflt->max_percent,
              none->mean_percent, none->max_percent);
  EXPECT_LT(fitted->mean_abs_error, 0.3 * none->mean_abs_error);
  EXPECT_LT(fitted->mean_abs_error, 1.05 * dflt->mean_abs_error);
}

}  // namespace
}  // namespace spmscan

namespace spmscan {
namespace {

// Each hold its own history: the law still comes out, and predicts far better than none.
TEST(CreepFit, IndependentHoldsStillIdentifyTheLaw) {
  SimPiezo sim = make_sim(3);
  const Record r = steps(sim, {200.0, -150.0, 100.0, -250.0}, 3.0);
  CreepFitOptions o;
  o.independent_holds = true;
  auto f = fit_creep(r.x, r.y, kRate, r.holds, o);
  ASSERT_TRUE(f.ok()) << f.error().message();
  EXPECT_GT(f->log.params.gamma_per_decade, 0.003);
  auto fitted = predict_holds(&f->params, r.x, r.y, kRate, r.holds, o);
  auto none = predict_holds(nullptr, r.x, r.y, kRate, r.holds, o);
  ASSERT_TRUE(fitted.ok() && none.ok());
  EXPECT_LT(fitted->mean_abs_error, 0.5 * none->mean_abs_error);
}

TEST(CreepFit, RejectsBadRecordsByName) {
  const std::vector<double> x(100, 1.0), y(100, 2.0);
  const std::vector<CreepHold> h{{10, 90}};
  EXPECT_EQ(fit_creep(x, std::vector<double>(99), kRate, h).error().field, "y");
  EXPECT_EQ(fit_creep(x, y, 0.0, h).error().field, "sample_rate_hz");
  EXPECT_EQ(fit_creep(x, y, kRate, {}).error().field, "holds");
  const std::vector<CreepHold> beyond{{10, 200}};
  EXPECT_EQ(fit_creep(x, y, kRate, beyond).error().field, "holds[0].end");
  const std::vector<CreepHold> overlap{{10, 50}, {40, 90}};
  EXPECT_EQ(fit_creep(x, y, kRate, overlap).error().field, "holds[1].begin");
  std::vector<double> bad = y;
  bad[7] = NAN;
  EXPECT_EQ(fit_creep(x, bad, kRate, h).error().field, "y[7]");
  CreepFitOptions o;
  o.bins_per_hold = 1;
  EXPECT_EQ(fit_creep(x, y, kRate, h, o).error().field, "bins_per_hold");
}

}  // namespace
}  // namespace spmscan
