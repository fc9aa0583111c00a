// test_creep_deconvolve.cpp: the loop fitted on a record with the identified creep taken out.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/creep_fit.hpp"
#include "fit/fit.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kRate = 10000.0;

SimPiezo make_sim() {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.sigma_nm = 0.5;
  return SimPiezo::make(c).value();
}

// Creep identified from the sensor through steps and holds from rest at 0 V.
CreepParams identify_creep(SimPiezo sim) {
  sim.reset(0);
  std::vector<double> x, y;
  std::vector<CreepHold> holds;
  double v = 0.0;
  for (double target : {200.0, -150.0, 100.0, -250.0, 50.0}) {
    while (std::abs(target - v) > 3.0) {
      v += target > v ? 3.0 : -3.0;
      sim.step(v);
      x.push_back(v);
      y.push_back(sim.sensor());
    }
    v = target;
    const std::size_t b = x.size();
    for (int i = 0; i < 30000; ++i) {
      sim.step(v);
      x.push_back(v);
      y.push_back(sim.sensor());
    }
    holds.push_back({b, x.size()});
  }
  return fit_creep(x, y, kRate, holds).value().params;
}

// A 1 Hz ±300 V sine from rest at the lower saturation point: four cycles, every 4th sample.
void loop_record(SimPiezo sim, std::vector<double>& x, std::vector<double>& y) {
  sim.reset(-1);
  for (int i = 0; i < 4 * static_cast<int>(kRate); ++i) {
    const double volts = -300.0 * std::cos(2.0 * M_PI * i / kRate);
    sim.step(volts);
    x.push_back(volts);
    y.push_back(sim.sensor());
  }
}

std::vector<double> every4(const std::vector<double>& v) {
  std::vector<double> r;
  for (std::size_t i = 0; i < v.size(); i += 4)
    r.push_back(v[i]);
  return r;
}

// Creep inside a loop record drifts the loop open from cycle to cycle and widens it; with the
// identified creep deconvolved the same loop model fits it closer (⟨δ⟩ (2020:90) and the
// residual), so the loop's parameters do not also carry the creep.
TEST(CreepDeconvolve, LoopFitsCloserWithoutTheCreep) {
  const SimPiezo sim = make_sim();
  const CreepParams creep = identify_creep(sim);
  std::vector<double> x, y;
  loop_record(sim, x, y);
  auto h = deconvolve_creep(creep, y);
  ASSERT_TRUE(h.ok()) << h.error().message();
  auto raw = fit_loop(every4(x), every4(y));
  auto dec = fit_loop(every4(x), every4(h.value()));
  ASSERT_TRUE(raw.ok() && dec.ok());
  std::printf("loop ⟨δ⟩ raw %.4f %% → deconvolved %.4f %%; residual %.3f → %.3f nm\n",
              raw->errors.mean_rel_percent, dec->errors.mean_rel_percent, raw->residual_std,
              dec->residual_std);
  EXPECT_LT(dec->errors.mean_rel_percent, 0.8 * raw->errors.mean_rel_percent);
  EXPECT_LT(dec->residual_std, raw->residual_std);
}

TEST(CreepDeconvolve, RejectsBadInputByName) {
  CreepParams p;
  p.gamma_per_decade = 1.0;
  EXPECT_EQ(deconvolve_creep(p, std::vector<double>{1.0}).error().field, "gamma_per_decade");
  EXPECT_EQ(deconvolve_creep({}, std::vector<double>{}).error().field, "y");
  EXPECT_EQ(deconvolve_creep({}, std::vector<double>{1.0, NAN}).error().field, "y[1]");
}

}  // namespace
}  // namespace spmscan
