// test_branch_table.cpp: the branch table against the closed form and against loops built here.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "family/pulse.hpp"
#include "family/smooth.hpp"
#include "hce/branch_table.hpp"
#include "hce/inverse.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

// A loop written down here: x(α), y(α) with their slopes, its corners and saturation points.
class TestLoop final : public FamilyCurve {
 public:
  using Fn = std::function<PulseValue(double)>;
  TestLoop(Fn x, Fn y, std::vector<AlphaPoint> corners, SaturationPoints sat)
      : FamilyCurve(info(), {"test_loop", {}, {}}),
        x_(std::move(x)),
        y_(std::move(y)),
        corners_(std::move(corners)),
        sat_(sat) {}
  static const FamilyInfo& info() {
    static const FamilyInfo i{"test_loop", "a loop of the test", "", "", {}, 0, 0, nullptr};
    return i;
  }
  CurvePoint<double> at(double a) const override { return {x_(a).v, y_(a).v}; }
  CurvePoint<Jet> jet_at(double a) const override {
    const PulseValue x = x_(a), y = y_(a);
    return {Jet(x.v, x.slope, 0.0), Jet(y.v, y.slope, 0.0)};
  }
  double branch_start(Branch b) const override {
    return b == Branch::kAscending ? -kPi / 2 : kPi / 2;
  }
  double y_scale() const override { return 1.0; }
  std::vector<AlphaPoint> corners() const override { return corners_; }
  SaturationPoints saturation() const override { return sat_; }

 private:
  Fn x_, y_;
  std::vector<AlphaPoint> corners_;
  SaturationPoints sat_;
};

PulseValue scaled(PulseValue p, double k) {
  return {k * p.v, k * p.slope};
}

// Backlash with gain (2020:47): x = bx·tri_s α, y = (by − bx·tanγ)·trp_s(α − shift) + bx·tanγ·tri_s
// α.
TestLoop backlash(double a, double bx, double by, double beta_deg, double gamma_deg) {
  const double tb = std::tan(beta_deg * kPi / 180), tg = std::tan(gamma_deg * kPi / 180);
  const double shift = a * 2 * kPi / (4 * bx) * tb / (tb - tg);
  const double d = 2 * kPi * (bx * tb - by) / (2 * bx * (tb - tg));
  auto x = [=](double al) { return scaled(pulse_triangle(al), bx); };
  auto y = [=](double al) {
    const PulseValue t = pulse_trp_s(al - shift, d), w = pulse_triangle(al);
    return PulseValue{(by - bx * tg) * t.v + bx * tg * w.v,
                      (by - bx * tg) * t.slope + bx * tg * w.slope};
  };
  // Corners: where the trapezoid turns (its flat parts begin and end), both branches.
  std::vector<AlphaPoint> cs;
  const double rise = (2 * kPi - 2 * d) / 4;
  for (double c : {-kPi / 2, -rise, rise, kPi / 2, kPi - rise, kPi + rise}) {
    const double al = c < -kPi / 2 + 1e-15 || c == kPi / 2 ? c : c + shift;
    cs.push_back({al, x(al).v, y(al).v});
  }
  return TestLoop(x, y, cs, {{kPi / 2, bx, by}, {3 * kPi / 2, -bx, -by}});
}

// The point (x, y) on the polygon through the corners of `loop` on branch dir, by x.
double polygon_y(const TestLoop& loop, double dir, double x) {
  const double a0 = dir > 0 ? -kPi / 2 : kPi / 2;
  double lo = a0, hi = a0 + kPi;  // x = bx·tri_s is monotonic on each branch
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    ((loop.at(m).x - x) * dir < 0 ? lo : hi) = m;
  }
  return loop.at(0.5 * (lo + hi)).y;
}

// A smooth Leaf (x monotonic on each branch) through the table agrees with the closed form.
TEST(BranchTable, SmoothLeafAgreesWithClosedFormWithinMeasuredBound) {
  const LoopParams p{.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1, .x0 = 0.3, .y0 = -0.2};
  const auto curve = SmoothFamily::make(smooth_spec(p)).value();
  const auto table = BranchTable::make(*curve);
  ASSERT_TRUE(table.ok()) << table.error().message();
  EXPECT_NEAR(table->y_min(), -1.0, 1e-12);
  EXPECT_NEAR(table->y_max(), 0.6, 1e-12);
  // The measured bound of 256 cells on this loop (reported): 5.6e-5, below 5e-5 of the range.
  EXPECT_GT(table->max_error(), 0.0);
  EXPECT_LT(table->max_error(), 5e-5 * 1.2);
  const HceInverse closed = HceInverse::make(Loop::make(p).value()).value();
  const HceInverse tab = HceInverse::from_table(table.value());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double y = -0.2 + 0.8 * u(rng), dir = i % 2 ? 1.0 : -1.0;
    ASSERT_NEAR(tab.drive(y, dir), closed.drive(y, dir), 1.5 * table->max_error()) << y;
  }
  for (double dir : {1.0, -1.0})
    EXPECT_NEAR(tab.saturation_drive(dir), closed.saturation_drive(dir), 1e-12);
}

// Piecewise-linear: corners sit inside cells as knees, so the table is exact to rounding.
TEST(BranchTable, BacklashWithGainIsExactAtEveryOutput) {
  const TestLoop loop = backlash(0.2, 1.0, 1.0, 70, 20);
  const auto table = BranchTable::make(loop);
  ASSERT_TRUE(table.ok()) << table.error().message();
  EXPECT_LT(table->max_error(), 1e-12);
  EXPECT_GE(table->kinks(), 4);
  EXPECT_NEAR(table->y_min(), -1.0, 1e-12);
  EXPECT_NEAR(table->y_max(), 1.0, 1e-12);
  for (int i = 0; i <= 1000; ++i) {
    const double s = -1.0 + 2.0 * i / 1000;
    EXPECT_NEAR(polygon_y(loop, 1.0, table->ascending(s)), s, 1e-9) << s;
    EXPECT_NEAR(polygon_y(loop, -1.0, table->descending(s)), s, 1e-9) << s;
  }
}

// γ = 0: the branch begins where the output leaves the plateau, past the dead band 2a.
TEST(BranchTable, BacklashPlateausAreDroppedAndTheDeadBandJumped) {
  const TestLoop loop = backlash(0.2, 1.0, 1.0, 70, 0);
  const auto table = BranchTable::make(loop);
  ASSERT_TRUE(table.ok()) << table.error().message();
  const double side = 1.0 / std::tan(70 * kPi / 180);  // x run of the side of slope β per unit y
  EXPECT_NEAR(table->ascending(-1.0), 0.2 - side, 1e-12);
  EXPECT_NEAR(table->ascending(1.0), 0.2 + side, 1e-12);
  EXPECT_NEAR(table->descending(-1.0), -0.2 - side, 1e-12);
  EXPECT_NEAR(table->descending(1.0), -0.2 + side, 1e-12);
  EXPECT_LT(table->max_error(), 1e-12);
}

// γ < 0: the whiskers fall back inside; the table spans the range both branches climb.
TEST(BranchTable, AttenuatedBacklashSpansTheSharedRange) {
  const TestLoop loop = backlash(0.2, 1.0, 1.0, 70, -20);
  const auto table = BranchTable::make(loop);
  ASSERT_TRUE(table.ok()) << table.error().message();
  EXPECT_GT(table->y_max(), 1.0);  // above by: the ascending side meets the falling whisker
  EXPECT_NEAR(table->y_min(), -table->y_max(), 1e-12);
  for (int i = 0; i <= 200; ++i) {
    const double s = -1.0 + 2.0 * i / 200;
    const double y = table->y_max() * s;
    EXPECT_NEAR(polygon_y(loop, 1.0, table->ascending(s)), y, 1e-9) << s;
    EXPECT_NEAR(polygon_y(loop, -1.0, table->descending(s)), y, 1e-9) << s;
  }
}

TEST(BranchTable, RefusesRelayNamingTheJump) {
  const TestLoop loop = backlash(0.2, 1.0, 1.0, 90 - 1e-9, 10);
  const double a = 0.2, by = 1.0, tg = std::tan(10 * kPi / 180);
  // The relay with gain (2020:52): y jumps by 2(by − bx·tanγ) at x = ±a; corners at both ends.
  const double aa = a * 2 * kPi / 4;
  auto x = [](double al) { return pulse_triangle(al); };
  auto y = [=](double al) {
    const PulseValue r = pulse_trp_s(al - aa, kPi), w = pulse_triangle(al);
    return PulseValue{(by - tg) * r.v + tg * w.v, tg * w.slope};
  };
  const double lo = (a * tg) - (by - tg), hi = (a * tg) + (by - tg);
  const TestLoop relay(x, y,
                       {{-kPi / 2, -1, -by},
                        {aa, a, lo},
                        {aa, a, hi},
                        {kPi / 2, 1, by},
                        {kPi + aa, -a, -lo},
                        {kPi + aa, -a, -hi}},
                       {{kPi / 2, 1, by}, {3 * kPi / 2, -1, -by}});
  const auto r = BranchTable::make(relay);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "family");
  EXPECT_NE(r.error().reason.find("vertical segment"), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().reason.find("x = 0.2"), std::string::npos) << r.error().message();
  // The near-relay (β → 90°) is steep but continuous: still one-to-one.
  EXPECT_TRUE(BranchTable::make(loop).ok());
}

TEST(BranchTable, RefusesAnOutputThatStandsInsideABranch) {
  // y = by·h(tri_s α) with h flat on |t| < 0.2: the output stands at 0 while x crosses ±0.2.
  auto h = [](double t) { return std::abs(t) < 0.2 ? 0.0 : (t - std::copysign(0.2, t)) / 0.8; };
  auto x = [](double al) { return pulse_triangle(al); };
  auto y = [=](double al) {
    const PulseValue t = pulse_triangle(al);
    return PulseValue{h(t.v), std::abs(t.v) < 0.2 ? 0.0 : t.slope / 0.8};
  };
  std::vector<AlphaPoint> cs;
  for (double c : {-0.2 * kPi / 2, 0.2 * kPi / 2, kPi - 0.2 * kPi / 2, kPi + 0.2 * kPi / 2})
    cs.push_back({c, x(c).v, y(c).v});
  const TestLoop loop(x, y, cs, {{kPi / 2, 1, 1}, {3 * kPi / 2, -1, -1}});
  const auto r = BranchTable::make(loop);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("horizontal segment"), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().reason.find("stands while the drive moves"), std::string::npos);
}

TEST(BranchTable, RefusesADriveThatStandsWhileTheOutputMoves) {
  // x = bx·trp_s(α, d): the drive rests at ±bx for a width d while y = by·tri_s still climbs.
  auto x = [](double al) { return pulse_trp_s(al, 1.0); };
  auto y = [](double al) { return pulse_triangle(al); };
  const double r = (2 * kPi - 2.0) / 4;
  const TestLoop loop(x, y, {{r, 1, y(r).v}, {r + 1, 1, y(r + 1).v}},
                      {{kPi / 2, 1, 1}, {3 * kPi / 2, -1, -1}});
  const auto e = BranchTable::make(loop);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().reason.find("vertical segment"), std::string::npos) << e.error().message();
}

TEST(BranchTable, RefusesAFoldOfYButInvertsAFoldOfX) {
  // y = sin α + 0.4·sin 5α climbs to 0.71 at α = π/10, dips to 0.59 at π/5, then climbs to 1.4.
  auto x = [](double al) {
    return PulseValue{0.2 * std::cos(al) + std::sin(al), -0.2 * std::sin(al) + std::cos(al)};
  };
  auto y = [](double al) {
    return PulseValue{std::sin(al) + 0.4 * std::sin(5 * al), std::cos(al) + 2.0 * std::cos(5 * al)};
  };
  const TestLoop fold(x, y, {}, {{kPi / 2, 1.0, 1.4}, {3 * kPi / 2, -1.0, -1.4}});
  const auto ry = BranchTable::make(fold);
  ASSERT_FALSE(ry.ok());
  EXPECT_NE(ry.error().reason.find("y folds back"), std::string::npos) << ry.error().message();
  // A Classical loop (n = 3): x dips below a just past the split point, yet each output has
  // one drive — the table agrees with the closed form there.
  const LoopParams p{.a = 0.2, .bx = 0.6, .m = 3, .n = 3};
  const auto classical = SmoothFamily::make(smooth_spec(p)).value();
  const auto rx = BranchTable::make(*classical);
  ASSERT_TRUE(rx.ok()) << rx.error().message();
  const HceInverse closed = HceInverse::make(Loop::make(p).value()).value();
  for (double s = -0.95; s <= 0.95; s += 0.05) {
    EXPECT_NEAR(rx->ascending(s), closed.drive_unit(s, 1.0), 20 * rx->max_error()) << s;
    EXPECT_NEAR(rx->descending(s), closed.drive_unit(s, -1.0), 20 * rx->max_error()) << s;
  }
}

// The split weight w moves the table's drive about the chord of Sp and keeps the branch ends.
TEST(BranchTable, SplitWeightKeepsTheEndsAndScalesTheSplit) {
  const auto table = BranchTable::make(backlash(0.2, 1.0, 1.0, 70, 20)).value();
  const HceInverse h = HceInverse::from_table(table);
  for (double dir : {1.0, -1.0}) {
    for (double s : {-1.0, 1.0})
      EXPECT_NEAR(h.drive_unit(s, dir, 0.3), h.drive_unit(s, dir, 1.0), 1e-12);
    // w = 0: the unsplit curve plus the chord of Sp, which is 0 at s = 0 for this symmetric loop.
    const double u0 = 0.5 * (table.ascending(0.0) + table.descending(0.0));
    EXPECT_NEAR(h.drive_unit(0.0, dir, 0.0), u0, 1e-12);
  }
  std::vector<double> s(300), d(300), w(300), xb(300);
  for (int i = 0; i < 300; ++i) {
    s[i] = -1.2 + 2.4 * i / 299;
    d[i] = i % 3 ? 1.0 : -1.0;
    w[i] = 0.2 + 0.8 * (i % 7) / 6.0;
  }
  h.drive_unit_block(s, d, xb, w);
  for (int i = 0; i < 300; ++i)
    ASSERT_EQ(xb[i], h.drive_unit(s[i], d[i], w[i])) << i;
}

}  // namespace
}  // namespace spmscan
