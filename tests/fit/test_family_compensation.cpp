// test_family_compensation.cpp: the physics check — a backlash-dominated simulated piezo,
// identified as a "backlash_gain" loop and compensated, judged by its true displacement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "family/family.hpp"
#include "fit/family_fit.hpp"
#include "hce/axis.hpp"
#include "sim/piezo.hpp"

namespace spmscan {
namespace {

constexpr double kVsat = 300.0;

// A scanner whose hysteresis is a Prandtl–Ishlinskii play bank: a linear part (slope γ of the
// whiskers), three plays near r1 = 80 V adding the steep sides and three near r2 = 260 V taking
// them away again, so that the pair saturates. With r1 + r2 > A the major loop over ±A is a
// backlash with gain (2020:47) of split a = r1 + r2 − A = 40 V whose whiskers join at
// 2·r2 − A = 220 V; the spread of each cluster rounds its corners, and a small Preisach part
// (±40 nm, Leaf-like) adds smooth hysteresis — so the loop is near, not in, the family.
PiezoConfig backlash_scanner() {
  PiezoConfig c;
  c.creep.enabled = false;  // rate-independent: the check is of the hysteresis alone
  c.mechanics.order = 0;
  c.drift.enabled = false;
  c.noise.enabled = false;
  c.hysteresis.y_sat_nm = 40.0;
  const double k = 4.0 / 3.0;
  c.play = {{0.0, 65.0, 80.0, 95.0, 245.0, 260.0, 275.0}, {1.0, k, k, k, -k, -k, -k}};
  return c;
}

// A triangle between lo and hi starting at lo: `lines` monotone lines of n samples each.
std::vector<double> triangle(double lo, double hi, int lines, int n) {
  std::vector<double> t;
  for (int l = 0; l < lines; ++l) {
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(i) / n;
      t.push_back(l % 2 == 0 ? lo + (hi - lo) * u : hi - (hi - lo) * u);
    }
  }
  t.push_back(lines % 2 == 0 ? lo : hi);
  return t;
}

// RMS of true displacement − target over the samples from `from` on.
double rms_error(const std::vector<double>& y, const std::vector<double>& target,
                 std::size_t from) {
  double s = 0.0;
  for (std::size_t i = from; i < y.size(); ++i)
    s += (y[i] - target[i]) * (y[i] - target[i]);
  return std::sqrt(s / static_cast<double>(y.size() - from));
}

TEST(FamilyCompensation, BacklashGainHceStraightensABacklashDominatedPiezo) {
  SimPiezo sim = SimPiezo::make(backlash_scanner()).value();

  // Identification: three cycles over the whole drive range after negative saturation.
  const std::vector<double> drive = triangle(-kVsat, kVsat, 6, 600);
  std::vector<double> y(drive.size());
  sim.reset(-1);
  sim.step_block(drive, y);
  // Fitted in units of the range (drive / v_sat, displacement / its peak).
  const double ys = *std::max_element(y.begin(), y.end());
  std::vector<double> xn(drive.size()), yn(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    xn[i] = drive[i] / kVsat;
    yn[i] = y[i] / ys;
  }
  auto fit = fit_family(xn, yn, FamilyFitOptions{});
  ASSERT_TRUE(fit.ok()) << fit.error().message();
  const FamilySpec& spec = fit.value().spec;
  const double bx = spec.get("bx"), by = spec.get("by");
  std::printf(
      "[measured] fitted backlash_gain (range units): a = %.4f, bx = %.4f, by = %.4f, "
      "β = %.2f°, γ = %.2f°, <δ> = %.3f %%, residual σ = %.4f, %d iterations\n",
      spec.get("a"), bx, by, spec.get("beta_deg"), spec.get("gamma_deg"),
      fit.value().errors.mean_rel_percent, fit.value().residual_std, fit.value().iterations);
  EXPECT_NEAR(bx, 1.0, 0.05);
  EXPECT_GT(spec.get("a"), 0.03);  // it found the backlash

  auto curve = make_family(spec);
  ASSERT_TRUE(curve.ok()) << curve.error().message();
  // Scanning: a triangle target over 80 % of the range, ten lines, from negative saturation.
  auto scan = [&](const std::vector<double>& target, auto drive_of) {
    std::vector<double> out(target.size());
    sim.reset(-1);
    for (std::size_t i = 0; i < target.size(); ++i)
      out[i] = sim.step(kVsat * drive_of(target[i] / ys));
    return out;
  };
  const int n = 1000;
  std::vector<double> target;
  double rms_lin = 0.0;
  std::printf("[measured] ±80 %% triangle, true displacement − target after the first line:\n");
  for (MinorLoopLaw law : {MinorLoopLaw::kScaled, MinorLoopLaw::kCongruent}) {
    auto made = HceAxis::make(*curve.value(), {.minor_loops = law});
    ASSERT_TRUE(made.ok()) << made.error().message();
    HceAxis hce = made.value();
    const double y0 = 0.5 * (hce.y_min() + hce.y_max());
    const double half = 0.5 * (hce.y_max() - hce.y_min());
    target = triangle(ys * (y0 - 0.8 * half), ys * (y0 + 0.8 * half), 10, n);
    if (law == MinorLoopLaw::kScaled) {
      rms_lin = rms_error(scan(target, [&](double t) { return t * bx / by; }), target, n);
      std::printf("  linear drive x = y·bx/by: RMS %.2f nm of ±%.0f nm\n", rms_lin,
                  0.8 * half * ys);
    }
    hce.reset(-1);
    const std::vector<double> comp = scan(target, [&](double t) { return hce.drive(t); });
    const double rms = rms_error(comp, target, n);
    double max_err = 0.0;
    for (std::size_t i = n; i < target.size(); ++i)
      max_err = std::max(max_err, std::abs(comp[i] - target[i]));
    const bool congruent = law == MinorLoopLaw::kCongruent;
    std::printf("  HCE, %s minor loops: RMS %.2f nm (%.1f× better), max %.2f nm\n",
                congruent ? "congruent" : "scaled (1995)", rms, rms_lin / rms, max_err);
    // A play-dominated scanner's minor loops keep the dead band of the limit cycle (Masing): the
    // congruent law compensates them; the 1995 scaling shrinks the dead band with the amplitude.
    if (congruent) {
      EXPECT_LT(rms * 4.0, rms_lin);
    }
  }
}

}  // namespace
}  // namespace spmscan
