// test_minor_law.cpp: the minor-loop law chosen from the sim's sensor, judged by its true position.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/fit.hpp"
#include "fit/minor_law.hpp"
#include "fit/minor_sequence.hpp"
#include "hce/axis.hpp"
#include "hce/forward.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

// The default scanner (±300 V → ±955 nm) without creep or drift (the law is rate-independent;
// creep is identified elsewhere), its sensor noisy.
SimPiezo make_sim() {
  PiezoConfig c;
  c.sample_rate_Hz = 10e3;
  c.creep.enabled = false;
  c.drift.enabled = false;
  c.mechanics.order = 0;
  c.noise.sigma_nm = 0.5;
  return SimPiezo::make(c).value();
}

// Drives the sim, keeping only what an instrument measures: the drive and the sensor.
void drive(SimPiezo& sim, const std::vector<double>& x, std::vector<double>& sensed) {
  sensed.clear();
  for (double v : x) {
    sim.step(v);
    sensed.push_back(sim.sensor());
  }
}

struct Identified {
  LoopParams loop;
  MinorLawFit law;
};

Identified identify() {
  SimPiezo sim = make_sim();
  sim.reset(-1);
  std::vector<double> vx, vy, ry;
  for (int i = 0; i < 20000; ++i)  // two major cycles from the lower saturation point
    vx.push_back(300.0 * std::sin(-M_PI / 2 + 2 * M_PI * i / 10000));
  drive(sim, vx, vy);
  const FitResult fit = fit_loop(vx, vy).value();
  const std::vector<double> rx = minor_law_drive(-300.0, 300.0, 1500.0);
  drive(sim, rx, ry);  // starts where the major cycles ended: −300 V
  // Near-full scans through the HCE of the identified loop (p = 1), as the controller would.
  HceAxis hce = HceAxis::make(Loop::make(fit.params).value()).value();
  std::vector<std::vector<double>> nx(3), ny(3);
  std::vector<MinorRecord> rec{{rx, ry, -1.0}};
  for (int k = 0; k < 3; ++k) {  // 5 … 95 %, 10 … 90 %, 15 … 85 % of the range
    hce.reset(-1.0);
    for (double t : near_full_targets(hce.y_min(), hce.y_max(), 3000.0, 0.05 * (k + 1)))
      nx[k].push_back(hce.drive(t));
    drive(sim, nx[k], ny[k]);  // each starts where the last record ended: −300 V
  }
  for (int k = 0; k < 3; ++k)
    rec.push_back({nx[k], ny[k], -1.0, true});
  auto law = fit_minor_law(fit.params, rec);
  EXPECT_TRUE(law.ok()) << law.error().message();
  return {fit.params, law.value()};
}

// RMS of true − target over the last two cycles of a triangle between lo and hi nm, entered from
// the lower saturation point, compensated by the HCE with options o.
double compensated_rms(const LoopParams& lp, const HceOptions& o, double lo, double hi) {
  SimPiezo sim = make_sim();
  sim.reset(-1);
  HceAxis hce = HceAxis::make(Loop::make(lp).value(), o).value();
  hce.reset(-1.0);
  std::vector<double> y;
  for (int i = 0; i <= 2000; ++i)
    y.push_back(hce.y_min() + (lo - hce.y_min()) * i / 2000.0);
  for (int c = 0; c < 4; ++c)
    for (int i = 1; i <= 4000; ++i)
      y.push_back(lo + (hi - lo) * (i <= 2000 ? i / 2000.0 : (4000 - i) / 2000.0));
  double s2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = sim.step(hce.drive(y[i]));  // the TRUE displacement
    if (i + 8000 >= y.size()) {
      s2 += (t - y[i]) * (t - y[i]);
      ++n;
    }
  }
  return std::sqrt(s2 / static_cast<double>(n));
}

TEST(MinorLaw, ChosenLawBeatsTheRuleOnAWindowAndKeepsFullRange) {
  const Identified id = identify();
  const MinorLawFit& f = id.law;
  const HceOptions p1{};
  // Full range: 1720 nm about 0; window: 477 nm about +572 nm (issue 12's fixed cases).
  const double full_p1 = compensated_rms(id.loop, p1, -860, 860);
  const double full = compensated_rms(id.loop, f.chosen, -860, 860);
  const double win_p1 = compensated_rms(id.loop, p1, 572 - 238.5, 572 + 238.5);
  const double win = compensated_rms(id.loop, f.chosen, 572 - 238.5, 572 + 238.5);
  const HceOptions pfit{.minor_split_exponent = f.exponent};
  const double full_p = compensated_rms(id.loop, pfit, -860, 860);
  const double win_p = compensated_rms(id.loop, pfit, 572 - 238.5, 572 + 238.5);
  std::printf(
      "law %d p %.3f | record rms nm: p1 %.3f p %.3f congruent %.3f table %.3f | near: "
      "p1 %.3f p %.3f congruent %.3f table %.3f (%zu)\n",
      static_cast<int>(f.chosen.minor_loops), f.exponent, f.scaled_p1.rms, f.scaled.rms,
      f.congruent.rms, f.tabled.rms, f.scaled_p1.rms_near, f.scaled.rms_near, f.congruent.rms_near,
      f.tabled.rms_near, f.scaled_p1.near);
  std::printf("true rms nm: window p1 %.3f chosen %.3f p %.3f | full p1 %.3f chosen %.3f p %.3f\n",
              win_p1, win, win_p, full_p1, full, full_p);
  std::printf("table p %.3f near_each p1 %.3f %.3f %.3f table %.3f %.3f %.3f\n", f.table_exponent,
              f.scaled_p1.near_each[0], f.scaled_p1.near_each[1], f.scaled_p1.near_each[2],
              f.tabled.near_each[0], f.tabled.near_each[1], f.tabled.near_each[2]);
  for (int k = 0; k < f.table.knots; ++k)
    std::printf("  r %.2f q %.4f (r^p %.4f)\n", f.table.amplitude[k], f.table.ratio[k],
                std::pow(f.table.amplitude[k], f.exponent));
  EXPECT_EQ(f.chosen.minor_loops, MinorLoopLaw::kTable);
  EXPECT_LT(win, win_p1);      // the 25 % window: better than the 1995 rule
  EXPECT_LE(full, full_p1);    // the near-full loop: not worse
  EXPECT_GT(full_p, full_p1);  // what a single p does there (issue 12: doubles it at p = 1.6)
  RecordProperty("window_rms_nm_p1", std::to_string(win_p1));
  RecordProperty("window_rms_nm_chosen", std::to_string(win));
  RecordProperty("full_rms_nm_p1", std::to_string(full_p1));
  RecordProperty("full_rms_nm_chosen", std::to_string(full));
}

TEST(MinorLaw, RefusesBadRecordsByName) {
  const LoopParams lp{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1};
  std::vector<double> x(200, 0.0), y(199, 0.0), z(200, 0.0), nan(200, 0.0);
  EXPECT_EQ(fit_minor_law(lp, {}).error().field, "records");
  MinorRecord bad[2] = {{x, z}, {x, y}};
  EXPECT_EQ(fit_minor_law(lp, bad).error().field, "records[1].y");
  nan[7] = NAN;
  bad[1] = {x, nan};
  EXPECT_EQ(fit_minor_law(lp, bad).error().field, "records[1].y");
  bad[1] = {x, z, 0.5};
  EXPECT_EQ(fit_minor_law(lp, bad).error().field, "records[1].start_at");
  LoopParams crescent = lp;
  crescent.n = 2;
  EXPECT_EQ(fit_minor_law(crescent, {bad, 1}).error().field, "n");
}

}  // namespace
}  // namespace spmscan
