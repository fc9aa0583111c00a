// test_thermal_fit.cpp: the self-heating constants identified from fast cycles of the sim read
// through its sensor only — the sim's two-node network is approximated by ThermalModel's one
// node well enough to predict another drive's expansion (issue 12 §6).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "fit/thermal_fit.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kRate = 10000.0;

SimPiezo make_sim(bool heating) {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.self_heating.enabled = heating;
  c.noise.sigma_nm = 0.5;
  return SimPiezo::make(c).value();
}

struct Record {
  std::vector<double> sensor, expansion;
};

Record drive(SimPiezo& p, const std::vector<double>& v) {
  Record r;
  r.sensor.reserve(v.size());
  r.expansion.reserve(v.size());
  for (double x : v) {
    p.step(x);
    r.sensor.push_back(p.sensor());
    r.expansion.push_back(p.heating().expansion());
  }
  return r;
}

ThermalSequence sequence(double cycle_hz, double amplitude, double heat_s) {
  ThermalSequenceOptions o;
  o.sample_rate_hz = kRate;
  o.cycle_hz = cycle_hz;
  o.amplitude = amplitude;
  o.heat_s = heat_s;
  return thermal_sequence(o).value();
}

ThermalFit identify(bool heating) {
  SimPiezo p = make_sim(heating);
  p.reset(0);
  const ThermalSequence s = sequence(20.0, 1.0, 120.0);
  const Record r = drive(p, s.drive);
  auto f = fit_thermal(s.drive, r.sensor, kRate, s.heat_begin, s.heat_end, s.cycle_samples);
  EXPECT_TRUE(f.ok()) << (f ? "" : f.error().message());
  return f.value();
}

TEST(ThermalSequence, CyclesWithinTheLimits) {
  ThermalSequenceOptions o;
  o.slew_v_per_s = 6000.0;  // 20 Hz full range needs 24 kV/s: the rate is lowered to 5 Hz
  auto s = thermal_sequence(o);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.value().cycle_hz, 5.0, 1e-9);
  const std::vector<double>& d = s.value().drive;
  for (std::size_t k = 1; k < d.size(); ++k) {
    ASSERT_LE(std::abs(d[k] - d[k - 1]), o.slew_v_per_s / o.sample_rate_hz + 1e-9) << k;
    ASSERT_LE(std::abs(d[k]), o.max_volts + 1e-9);
  }
  EXPECT_EQ((s.value().heat_end - s.value().heat_begin) % s.value().cycle_samples, 0u);
  o.amplitude = 0.0;
  auto bad = thermal_sequence(o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "amplitude");
}

TEST(ThermalFit, IdentifiesTheHeatingOfTheSimThroughTheSensor) {
  const ThermalFit f = identify(true);
  std::cout << "thermal fit: G = " << f.gain_nm_per_v_nm_hz
            << " nm/(V·nm·Hz), τ = " << f.time_constant_s << " s, v = " << f.drift_nm_s
            << " nm/s, loss " << f.loss_v_nm << " V·nm/cycle, rms " << f.rms_nm << " nm, "
            << f.cycles << " cycles; joule_per_v_nm " << f.axis.joule_per_v_nm << "\n";
  EXPECT_GT(f.gain_nm_per_v_nm_hz, 0.0);  // the sim's X expands towards +axis
  EXPECT_EQ(f.axis.direction, 1);
  // The tube's τ = C₁/G₁₂ ≈ 30 s; the housing's slower node shows as drift and a longer τ.
  EXPECT_GT(f.time_constant_s, 10.0);
  EXPECT_LT(f.time_constant_s, 300.0);
  EXPECT_TRUE(ThermalModel::make({293.15, f.axis, {}}).ok());
}

// Another drive (10 Hz, 80 % amplitude, 90 s) on a fresh sim: ThermalModel with the fitted
// constants, fed with each cycle's loss, predicts the sim's TRUE expansion.
TEST(ThermalFit, PredictsTheExpansionOfAnotherDrive) {
  const ThermalFit f = identify(true);
  SimPiezo p = make_sim(true);
  p.reset(0);
  const ThermalSequence s = sequence(10.0, 0.8, 90.0);
  const Record r = drive(p, s.drive);
  ThermalModel m = ThermalModel::make({293.15, f.axis, {}}).value();
  double err2 = 0, truth2 = 0;
  int n = 0;
  for (std::size_t b = s.heat_begin; b + s.cycle_samples <= s.heat_end; b += s.cycle_samples) {
    double loss = 0;
    for (std::size_t k = b + 1; k < b + s.cycle_samples; ++k)
      loss += 0.5 * (s.drive[k] + s.drive[k - 1]) * (r.sensor[k] - r.sensor[k - 1]);
    m.step({std::abs(loss), s.cycle_hz}, {}, 1.0 / s.cycle_hz);
    const double truth = r.expansion[b + s.cycle_samples - 1];
    err2 += std::pow(m.x().expansion_nm - truth, 2);
    truth2 += truth * truth;
    ++n;
  }
  const double rel = std::sqrt(err2 / truth2);
  std::cout << "prediction of another drive: RMS error " << std::sqrt(err2 / n) << " nm of "
            << std::sqrt(truth2 / n) << " nm RMS expansion (" << 100 * rel << " %)\n";
  EXPECT_GT(std::sqrt(truth2 / n), 1.0);  // the sim heats visibly
  EXPECT_LT(rel, 0.3);
}

TEST(ThermalFit, NoHeatingFitsNoHeating) {
  const ThermalFit f = identify(false);
  // The steady expansion the fit would predict for the calibration's own cycles.
  const double steady = f.gain_nm_per_v_nm_hz * f.loss_v_nm * 20.0;
  std::cout << "no heating: steady " << steady << " nm, v " << f.drift_nm_s << " nm/s\n";
  EXPECT_LT(std::abs(steady), 1.0);
}

TEST(ThermalFit, BadRecordsNameTheField) {
  std::vector<double> x(1000, 0.0), y(999, 0.0);
  auto r = fit_thermal(x, y, kRate, 0, 999, 100);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "sensor");
  y.resize(1000);
  r = fit_thermal(x, y, kRate, 0, 1000, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "cycle_samples");
  r = fit_thermal(x, y, kRate, 0, 1000, 100);  // 10 cycles, 2 skipped: too few
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "cycles");
}

}  // namespace
}  // namespace spmscan
