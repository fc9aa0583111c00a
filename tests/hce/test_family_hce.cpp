// test_family_hce.cpp: HceAxis for the registry's families — inverted on both branches or refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "family/smooth.hpp"
#include "hce/axis.hpp"

namespace spmscan {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::shared_ptr<const FamilyCurve> build(const FamilySpec& spec) {
  auto c = make_family(spec);
  EXPECT_TRUE(c.ok()) << spec.family << ": " << c.error().message();
  return c.ok() ? c.value() : nullptr;
}

// The part of c between its saturation points in direction dir, as a dense polygon.
std::vector<CurvePoint<double>> branch_polygon(const FamilyCurve& c, double dir) {
  const SaturationPoints sat = c.saturation();
  const double lo = sat.lower.alpha;
  const double hi = lo + std::fmod(std::fmod(sat.upper.alpha - lo, kTwoPi) + kTwoPi, kTwoPi);
  const double a0 = dir > 0 ? lo : hi, a1 = dir > 0 ? hi : lo + kTwoPi;
  std::vector<double> alphas;
  for (int i = 0; i <= 20000; ++i)
    alphas.push_back(a0 + (a1 - a0) * i / 20000);
  for (const AlphaPoint& p : c.corners()) {
    const double a = a0 + std::fmod(std::fmod(p.alpha - a0, kTwoPi) + kTwoPi, kTwoPi);
    if (a <= a1) alphas.push_back(a);
  }
  std::sort(alphas.begin(), alphas.end());
  std::vector<CurvePoint<double>> out;
  for (double a : alphas)
    out.push_back(c.at(a));
  return out;
}

// Distance of (x, y) from the polygon, x and y scaled by the loop's ranges.
double distance(const std::vector<CurvePoint<double>>& poly, double x, double y, double sx,
                double sy) {
  double best = INFINITY;
  const double band = 1e-3 * sy;  // only segments whose output range comes near y
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    if (std::min(poly[i].y, poly[i + 1].y) > y + band ||
        std::max(poly[i].y, poly[i + 1].y) < y - band)
      continue;
    const double ax = poly[i].x / sx, ay = poly[i].y / sy;
    const double bx = poly[i + 1].x / sx - ax, by = poly[i + 1].y / sy - ay;
    const double px = x / sx - ax, py = y / sy - ay;
    const double l2 = bx * bx + by * by;
    const double t = l2 > 0 ? std::clamp((px * bx + py * by) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(px - t * bx, py - t * by));
  }
  return best;
}

// forward(inverse(y)) = y: every drive the HCE returns on a major branch lies on that branch.
void expect_inverts(const FamilyCurve& c, const HceAxis& axis, const std::string& what) {
  const HceInverse& inv = axis.inverse();
  const double sx = axis.drive_max() - axis.drive_min(), sy = axis.y_max() - axis.y_min();
  const double tol = 2.0 * (inv.tabulated() ? inv.table().max_error() : 0.0) / sx + 2e-6;
  for (double dir : {1.0, -1.0}) {
    const auto poly = branch_polygon(c, dir);
    for (int i = 0; i <= 200; ++i) {
      const double y = axis.y_min() + sy * i / 200;
      HceStatus st;
      const double x = inv.drive(y, dir, &st);
      ASSERT_EQ(st, HceStatus::kOk) << what;
      ASSERT_LE(distance(poly, x, y, sx, sy), tol) << what << " dir " << dir << " y " << y;
    }
  }
}

FamilySpec spec_of(const char* family, std::map<std::string, double> values = {}) {
  const FamilyInfo* info = family_by_name(family);
  if (!info) return {};
  FamilySpec s = default_family_spec(*info);
  for (const auto& [k, v] : values)
    s.values[k] = v;
  return s;
}

TEST(FamilyHce, SmoothFamilyDrivesBitForBitAsTheLoop) {
  const LoopParams p{.a = 32.6, .bx = 300, .by = 955, .m = 3, .n = 1, .dalpha1_rad = 0.05};
  const auto curve = build(smooth_spec(p));
  ASSERT_TRUE(curve);
  HceAxis fam = HceAxis::make(*curve).value();
  HceAxis loop = HceAxis::make(Loop::make(p).value()).value();
  EXPECT_FALSE(fam.inverse().tabulated());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  std::vector<double> y(3000), xa(3000), xb(3000);
  for (double& v : y)
    v = u(rng);
  fam.drive_block(y, xa);
  loop.drive_block(y, xb);
  for (std::size_t i = 0; i < y.size(); ++i)
    ASSERT_EQ(xa[i], xb[i]) << i;
}

TEST(FamilyHce, SumOfLeafLoopsInvertsOnBothBranches) {
  FamilySpec sum{"sum", {}, {}};
  sum.parts.push_back(smooth_spec({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1}));
  sum.parts.push_back(smooth_spec({.a = 0.1, .bx = 0.5, .by = 0.3, .m = 3, .n = 1}));
  const auto c = build(sum);
  ASSERT_TRUE(c);
  auto axis = HceAxis::make(*c);
  ASSERT_TRUE(axis.ok()) << axis.error().message();
  EXPECT_TRUE(axis->inverse().tabulated());
  EXPECT_NEAR(axis->y_max(), 1.1, 1e-9);
  expect_inverts(*c, axis.value(), "sum");
}

TEST(FamilyHce, PiecewiseLinearAndHybridFamiliesInvertOnBothBranches) {
  const std::vector<FamilySpec> specs{spec_of("backlash_gain", {{"gamma_deg", 20}}),
                                      spec_of("backlash_gain", {{"gamma_deg", 0}}),
                                      spec_of("backlash_gain", {{"gamma_deg", -20}}),
                                      spec_of("backlash_no_whiskers"),
                                      spec_of("backlash_gain_no_whiskers"),
                                      spec_of("backlash"),
                                      spec_of("trapezoid_gain"),
                                      spec_of("hybrid")};
  for (const FamilySpec& s : specs) {
    if (s.family.empty()) continue;  // not registered (yet)
    const auto c = build(s);
    ASSERT_TRUE(c);
    auto axis = HceAxis::make(*c);
    ASSERT_TRUE(axis.ok()) << s.family << ": " << axis.error().message();
    const BranchTable& t = axis->inverse().table();
    std::cout << s.family << " γ=" << (s.values.count("gamma_deg") ? s.get("gamma_deg") : 0)
              << ": range " << t.y_min() << " … " << t.y_max() << ", max error " << t.max_error()
              << ", knees " << t.kinks() << "\n";
    expect_inverts(*c, axis.value(), s.family);
  }
}

TEST(FamilyHce, RefusesRelaysAndDoubleLoopsSayingWhy) {
  for (const char* name : {"relay", "relay_gain", "relay_no_whiskers"}) {
    const FamilySpec s = spec_of(name);
    if (s.family.empty()) continue;
    const auto c = build(s);
    ASSERT_TRUE(c);
    auto r = HceAxis::make(*c);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_EQ(r.error().field, "family");
    EXPECT_NE(r.error().reason.find("vertical segment"), std::string::npos) << r.error().message();
    EXPECT_NE(r.error().reason.find("α = "), std::string::npos) << r.error().message();
  }
  const FamilySpec d = spec_of("double_saturation");
  ASSERT_FALSE(d.family.empty()) << "no double loop registered";
  const auto c = build(d);
  ASSERT_TRUE(c);
  auto r = HceAxis::make(*c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("is a double loop (2020:62): x(α) turns 4 times per period"),
            std::string::npos)
      << r.error().message();
}

// Minor loops close on their turning points and are wiped out: after the loop the drive
// continues exactly as if it had never been made.
void expect_wipe_out(const FamilyCurve& c) {
  HceAxis a = HceAxis::make(c).value(), b = a;
  a.reset(-1.0);
  b.reset(-1.0);
  const double lo = a.y_min(), span = a.y_max() - a.y_min();
  auto ramp = [](HceAxis& ax, double from, double to, int n, std::vector<double>* xs) {
    for (int i = 1; i <= n; ++i)
      xs->push_back(ax.drive(from + (to - from) * i / n));
  };
  std::vector<double> xa, xb;
  const double y1 = lo + 0.7 * span, y2 = lo + 0.3 * span, y3 = lo + 0.9 * span;
  ramp(a, lo, y1, 70, &xa);
  ramp(b, lo, y1, 70, &xb);
  // From the lower saturation point the axis drives the major branch itself (kx = 1): the
  // dead band between the branches' ends is jumped, not scaled away.
  for (int i = 1; i <= 70; ++i) {
    const double y = lo + (y1 - lo) * i / 70;
    EXPECT_NEAR(xa[static_cast<std::size_t>(i - 1)], a.inverse().drive(y, 1.0),
                1e-12 * (a.drive_max() - a.drive_min()))
        << c.info().name << " " << i;
  }
  const double x1 = xb.back();
  ramp(b, y1, y2, 40, &xb);  // the minor loop: down to y2 …
  ASSERT_EQ(b.memory().depth(), 1);
  std::vector<double> up;
  ramp(b, y2, y1, 40, &up);  // … and back up, closing on the turning point (x1, y1)
  EXPECT_NEAR(up.back(), x1, 1e-12 * (a.drive_max() - a.drive_min())) << c.info().name;
  EXPECT_EQ(b.memory().depth(), 0) << c.info().name;
  std::vector<double> ca, cb;
  ramp(a, y1, y3, 20, &ca);
  ramp(b, y1, y3, 20, &cb);
  for (std::size_t i = 0; i < ca.size(); ++i)
    EXPECT_NEAR(cb[i], ca[i], 1e-12 * (a.drive_max() - a.drive_min())) << c.info().name << i;
  // Block and single-sample drives agree bit for bit in table mode.
  HceAxis p = HceAxis::make(c).value(), q = p;
  std::vector<double> ys, xp, xq(300);
  for (int i = 0; i < 300; ++i)
    ys.push_back(lo + span * (0.5 + 0.45 * std::sin(0.05 * i) * std::cos(0.013 * i)));
  for (double y : ys)
    xp.push_back(p.drive(y));
  q.drive_block(ys, xq);
  for (std::size_t i = 0; i < ys.size(); ++i)
    ASSERT_EQ(xp[i], xq[i]) << i;
}

TEST(FamilyHce, MinorLoopsOnABacklashCloseOnTheirTurningPoints) {
  FamilySpec sum{"sum", {}, {}};
  sum.parts.push_back(smooth_spec({.a = 0.2, .bx = 0.6, .by = 0.8, .m = 3, .n = 1}));
  sum.parts.push_back(smooth_spec({.a = 0.1, .bx = 0.5, .by = 0.3, .m = 3, .n = 1}));
  expect_wipe_out(*build(sum));
  for (double g : {20.0, 0.0, -20.0}) {
    const FamilySpec s = spec_of("backlash_gain", {{"gamma_deg", g}});
    ASSERT_FALSE(s.family.empty()) << "backlash_gain not registered";
    expect_wipe_out(*build(s));
  }
}

// Every registered family at its defaults: inverted (and then on its branches) or refused with
// the field "family" and a reason.
TEST(FamilyHce, EveryFamilyIsInvertedOrRefusedWithAReason) {
  for (const FamilyInfo& info : families()) {
    auto c = make_family(default_family_spec(info));
    if (!c.ok()) continue;  // a family whose defaults need parts or other fields
    auto axis = HceAxis::make(*c.value());
    if (axis.ok()) {
      std::cout << info.name << ": inverted"
                << (axis->inverse().tabulated()
                        ? ", max error " + std::to_string(axis->inverse().table().max_error())
                        : std::string(" in closed form"))
                << "\n";
      expect_inverts(*c.value(), axis.value(), info.name);
    } else {
      std::cout << info.name << ": refused — " << axis.error().reason << "\n";
      EXPECT_FALSE(axis.error().reason.empty()) << info.name;
      EXPECT_FALSE(axis.error().field.empty()) << info.name;
    }
  }
}

}  // namespace
}  // namespace spmscan
