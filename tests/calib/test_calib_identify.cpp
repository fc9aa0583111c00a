// test_calib_identify.cpp: the calibration pipeline end to end against the simulated piezo's
// sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "calib/calib_identify.hpp"
#include "hce/correction.hpp"
#include "hce/creep.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kRate = 10000.0;

// The default scanner (±300 V) with creep and drift on, a sensor with 0.5 nm of noise.
SimPiezo make_sim() {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.sigma_nm = 0.5;
  return SimPiezo::make(c).value();
}

// Drives the sequence from rest at 0 V; returns ONLY the sensor's readings.
std::vector<double> run(SimPiezo& sim, const CalibSequence& s) {
  sim.reset(0);
  std::vector<double> y;
  y.reserve(s.drive.size());
  for (double v : s.drive) {
    sim.step(v);
    y.push_back(sim.sensor());
  }
  return y;
}

struct Identified {
  CalibSequence seq;
  CalibIdentification id;
};

const Identified& identified() {
  static const Identified r = [] {
    SimPiezo sim = make_sim();
    Identified i{calib_sequence({.sample_rate_hz = kRate}).value(), {}};
    const auto y = run(sim, i.seq);
    auto id = calib_identify(i.seq, y);
    EXPECT_TRUE(id.ok()) << id.error().message();
    if (id.ok()) i.id = id.value();
    return i;
  }();
  return r;
}

TEST(CalibIdentify, ReportsTheLoopCreepAndMinorLaw) {
  const auto& r = identified().id;
  EXPECT_FALSE(r.cancelled);
  EXPECT_TRUE(r.loop.converged);
  EXPECT_GT(r.loop.params.by, 800.0);  // ±300 V → about ±955 nm
  EXPECT_LT(r.loop.params.by, 1100.0);
  EXPECT_LT(r.mean_rel_percent, 2.0);
  EXPECT_TRUE(CreepModel::make(r.creep.params).ok());
  EXPECT_GE(r.hce.minor_split_exponent, HceOptions::kMinSplitExponent);
  EXPECT_LE(r.minor.rms_drive, r.minor.rms_drive_p1 + 1e-12);
  // The HCE options are the law fit_minor_law chose from the triangle and reversal curves.
  EXPECT_EQ(r.hce, r.law.chosen);
  std::printf("minor-loop law %d: scaled p rms %.3f nm (p = 1: %.3f, congruent %.3f, table %.3f)\n",
              static_cast<int>(r.hce.minor_loops), r.law.scaled.rms, r.law.scaled_p1.rms,
              r.law.congruent.rms, r.law.tabled.rms);
  EXPECT_GT(r.predicted_residual_percent, 0.0);
  EXPECT_LT(r.predicted_residual_percent, 5.0);
  std::printf(
      "creep law %s (log γ=%.4f t0=%.3g rms %.3f nm; modes %d rms %.3f nm), loop ⟨δ⟩ "
      "%.3f %%, p = %.2f, predicted residual %.3f %%\n",
      creep_law_name(r.creep.law), r.creep.log.params.gamma_per_decade, r.creep.log.params.t0_s,
      r.creep.log.rms, r.creep.modes.params.modes, r.creep.modes.rms, r.mean_rel_percent,
      r.hce.minor_split_exponent, r.predicted_residual_percent);
}

// The identified law predicts the sensor's holds of another run (other step sizes and signs)
// to within 0.1 % of the range, and better than no creep model and the default γ = 0.015.
TEST(CalibIdentify, CreepPredictsTheHoldsOfAnotherRun) {
  const auto& r = identified().id;
  SimPiezo sim = make_sim();
  const auto other =
      calib_sequence({.sample_rate_hz = kRate}, {.hold_levels = {-0.7, 0.5, -0.2, 0.9, 0.1}})
          .value();
  const auto y = run(sim, other);
  std::vector<CreepHold> holds;
  for (const auto& seg : other.of_kind(CalibSegmentKind::kHold))
    holds.push_back({seg.begin, seg.end});
  const CreepParams def{.sample_rate_hz = kRate};
  auto fitted = predict_holds(&r.creep.params, other.drive, y, kRate, holds);
  auto dflt = predict_holds(&def, other.drive, y, kRate, holds);
  auto none = predict_holds(nullptr, other.drive, y, kRate, holds);
  ASSERT_TRUE(fitted.ok() && dflt.ok() && none.ok());
  std::printf(
      "held-out holds, mean/max %% of range: identified %.4f/%.4f, default γ=0.015 "
      "%.4f/%.4f, none %.4f/%.4f\n",
      fitted->mean_percent, fitted->max_percent, dflt->mean_percent, dflt->max_percent,
      none->mean_percent, none->max_percent);
  EXPECT_LT(fitted->mean_percent, 0.1);
  EXPECT_LT(fitted->mean_abs_error, 0.3 * none->mean_abs_error);
  EXPECT_LT(fitted->mean_abs_error, dflt->mean_abs_error);
}

// Spread of the TRUE displacement over a held step commanded through the identified HCE, with
// the given creep feed-forward (none: the hysteretic target itself): max |e(t) − e(10 ms)|.
double step_creep_residual(const CalibIdentification& id, const std::optional<CreepParams>& cp) {
  SimPiezo sim = make_sim();
  sim.reset(-1);
  HceAxis axis = HceAxis::make(Loop::make(id.loop.params).value(), id.hce).value();
  axis.reset(-1.0);
  std::optional<CreepModel> creep;
  if (cp) {
    creep = CreepModel::make(*cp).value();
    creep->reset(axis.y_min());
  }
  const double target = 300.0;
  double e_ref = 0.0, worst = 0.0;
  for (int i = 0; i < static_cast<int>(5.0 * kRate); ++i) {
    const double ramp = std::min(1.0, i / 100.0);  // 10 ms from the bottom to the target
    const double y = axis.y_min() + ramp * (target - axis.y_min());
    const double h = creep ? creep->compensate(y) : y;
    const double t = sim.step(axis.drive(h));
    if (i == 200) e_ref = t - target;
    if (i > 200) worst = std::max(worst, std::abs(t - target - e_ref));
  }
  return worst;
}

// Compensating a step with the identified creep leaves less creep in the TRUE displacement
// than the default γ = 0.015 law and than no creep feed-forward.
TEST(CalibIdentify, IdentifiedCreepCompensatesAStepBest) {
  const auto& r = identified().id;
  const double ident = step_creep_residual(r, r.creep.params);
  const double dflt = step_creep_residual(r, CreepParams{.sample_rate_hz = kRate});
  const double none = step_creep_residual(r, std::nullopt);
  std::printf("step creep residual (true, nm): identified %.3f, default γ=0.015 %.3f, none %.3f\n",
              ident, dflt, none);
  EXPECT_LT(ident, dflt);
  EXPECT_LT(ident, 0.5 * none);
}

// correction.error_per_open_span is identified from the triangle and the reversal curves under
// the chosen law (fit_error_per_open_span), not left at the default.
TEST(CalibIdentify, IdentifiesTheErrorPerOpenSpan) {
  const auto& r = identified();
  EXPECT_GT(r.id.correction.samples, 1000u);
  EXPECT_GT(r.id.correction.error_per_open_span, 0.0);
  EXPECT_LE(r.id.correction.error_per_open_span, CorrectionParams::kMaxErrorPerOpenSpan);
  std::printf("error per open span %.5f (mean error %.3f nm over %zu samples)\n",
              r.id.correction.error_per_open_span, r.id.correction.mean_error_nm,
              r.id.correction.samples);
}

TEST(CalibIdentify, CancelledBetweenStages) {
  const auto& s = identified().seq;
  std::vector<double> y(s.drive.size(), 0.0);
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = 3.0 * s.drive[i];
  int polls = 0;
  CalibIdentifyOptions o;
  o.should_stop = [&] { return ++polls > 3; };
  auto r = calib_identify(s, y, o);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_TRUE(r->cancelled);
}

TEST(CalibIdentify, RejectsASensorRecordOfTheWrongLength) {
  const auto& s = identified().seq;
  std::vector<double> y(10, 0.0);
  EXPECT_EQ(calib_identify(s, y).error().field, "sensor");
}

}  // namespace
}  // namespace spmscan
