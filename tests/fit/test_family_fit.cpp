// test_family_fit.cpp: the family fitter recovers backlash-with-gain loops (2020:47) from noise.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "family/family.hpp"
#include "fit/family_fit.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;

struct Samples {
  std::vector<double> x, y;
};

// Samples of a family loop traversed at constant dα/dt from α = start, with Gaussian noise of
// σ = noise·by on y (the drive x is exact, as a DAC's).
Samples sample(const FamilySpec& spec, double noise, unsigned seed, double cycles = 2.5,
               double start = 1.0, int points = 3000) {
  const auto curve = make_family(spec);
  EXPECT_TRUE(curve.ok()) << (curve.ok() ? "" : curve.error().message());
  const double by = curve.value()->y_scale();
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Samples s;
  for (int i = 0; i < points; ++i) {
    const auto p = curve.value()->at(start + 2.0 * kPi * cycles * i / (points - 1));
    s.x.push_back(p.x);
    s.y.push_back(p.y + noise * by * gauss(rng));
  }
  return s;
}

FamilyFitResult fit(const Samples& s, const std::string& family) {
  FamilyFitOptions o;
  o.family = family;
  const auto r = fit_family(s.x, s.y, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? r.value() : FamilyFitResult{};
}

// Every fitted key lies within 4 standard errors of the truth and within `tol` of it (x units
// for a, bx, y units for by, degrees for the angles). With 1 % noise on 3000 points the standard
// errors are about 1e-4 of bx, by for a, by and 0.01–0.04° for β, γ, and over 40 seeds 97 % of
// the estimates fell within 2σ (the s²·(JᵀJ)⁻¹ errors are honest); the tolerances, 1 % and 1°,
// are the precision a user would ask of such a fit and catch a wrong branch or local minimum.
void expect_recovered(const FamilyFitResult& r, const FamilySpec& truth,
                      const std::map<std::string, double>& tol) {
  ASSERT_EQ(r.keys.size(), r.standard_errors.size());
  for (std::size_t k = 0; k < r.keys.size(); ++k) {
    const std::string& key = r.keys[k];
    const double got = r.spec.get(key), want = truth.get(key), se = r.standard_errors[k];
    EXPECT_TRUE(std::isfinite(se) && se > 0) << key << " σ = " << se;
    EXPECT_LE(std::abs(got - want), 4.0 * se) << key << ": " << got << " vs " << want;
    ASSERT_TRUE(tol.count(key)) << key;
    EXPECT_LE(std::abs(got - want), tol.at(key)) << key << ": " << got << " vs " << want;
  }
}

FamilySpec gain_loop(double gamma_deg) {
  return {"backlash_gain",
          {{"a", 0.3}, {"bx", 1.0}, {"by", 0.8}, {"beta_deg", 65.0}, {"gamma_deg", gamma_deg}},
          {}};
}

const std::map<std::string, double> kTolerance{
    {"a", 0.01}, {"bx", 0.01}, {"by", 0.01}, {"beta_deg", 1.0}, {"gamma_deg", 1.0}};

TEST(FamilyFit, RecoversBacklashWithGain) {
  const FamilySpec truth = gain_loop(15.0);
  const FamilyFitResult r = fit(sample(truth, 0.01, 11), "backlash_gain");
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.keys, (std::vector<std::string>{"a", "bx", "by", "beta_deg", "gamma_deg"}));
  expect_recovered(r, truth, kTolerance);
  // An exact drive's turns are corners where the lines of its sides meet: bx comes out exact
  // (the raw extreme of the samples falls 0.08 % short here, 3.8 σ).
  EXPECT_NEAR(r.spec.get("bx"), 1.0, 1e-6);
  // The residuals are the noise: σ of y within 10 % of the 1 % added.
  EXPECT_NEAR(r.residual_std, 0.008, 0.0008);
  EXPECT_EQ(r.errors.points, 3000);
}

TEST(FamilyFit, RecoversBacklashWithAttenuation) {
  const FamilySpec truth = gain_loop(-12.0);
  const FamilyFitResult r = fit(sample(truth, 0.01, 12, 3.0, 2.5), "backlash_gain");
  EXPECT_TRUE(r.converged);
  expect_recovered(r, truth, kTolerance);
}

TEST(FamilyFit, RecoversBacklashWithoutGainAsBacklashGain) {
  const FamilySpec truth = gain_loop(0.0);
  const FamilyFitResult r = fit(sample(truth, 0.01, 13, 2.0, 4.0), "backlash_gain");
  expect_recovered(r, truth, kTolerance);
}

TEST(FamilyFit, RecoversNamedBacklash) {
  const FamilySpec truth{"backlash", {{"a", 0.4}, {"bx", 1.2}, {"by", 1.0}, {"beta_deg", 60}}, {}};
  const FamilyFitResult r = fit(sample(truth, 0.01, 14), "backlash");
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.keys, (std::vector<std::string>{"a", "bx", "by", "beta_deg"}));
  expect_recovered(r, truth, {{"a", 0.012}, {"bx", 0.012}, {"by", 0.01}, {"beta_deg", 1.0}});
}

// The residuals mean something: a smooth Classical loop is no backlash with gain, and its
// ⟨δ⟩ (2020:90) shows it, against the noise level of a backlash dataset of the same noise.
TEST(FamilyFit, SmoothLoopFitsClearlyWorse) {
  const FamilySpec smooth{"smooth", {{"a", 0.3}, {"bx", 1.0}, {"by", 0.8}, {"m", 3}, {"n", 3}}, {}};
  const FamilyFitResult good = fit(sample(gain_loop(15.0), 0.01, 15), "backlash_gain");
  const FamilyFitResult bad = fit(sample(smooth, 0.01, 15), "backlash_gain");
  // Noise alone: ⟨|r|⟩ = σ·√(2/π), ⟨δ⟩ = 0.01·0.798/2 = 0.40 %.
  EXPECT_NEAR(good.errors.mean_rel_percent, 0.40, 0.05);
  EXPECT_GT(bad.errors.mean_rel_percent, 3.0 * good.errors.mean_rel_percent);
}

ParamError fit_error(const std::vector<double>& x, const std::vector<double>& y,
                     const std::string& family = "backlash_gain") {
  FamilyFitOptions o;
  o.family = family;
  const auto r = fit_family(x, y, o);
  EXPECT_FALSE(r.ok());
  return r.ok() ? ParamError{} : r.error();
}

TEST(FamilyFit, RejectsBadInputNamingTheField) {
  const Samples s = sample(gain_loop(15.0), 0.01, 16, 2.5, 1.0, 400);
  EXPECT_EQ(fit_error({s.x.begin(), s.x.begin() + 10}, {s.y.begin(), s.y.begin() + 10}).field, "x");
  EXPECT_EQ(fit_error(s.x, {s.y.begin(), s.y.end() - 1}).field, "y");
  std::vector<double> nan_y = s.y;
  nan_y[7] = std::nan("");
  const ParamError nan = fit_error(s.x, nan_y);
  EXPECT_EQ(nan.field, "y");
  EXPECT_NE(nan.reason.find("y[7]"), std::string::npos);
  const ParamError unknown = fit_error(s.x, s.y, "no_such_loop");
  EXPECT_EQ(unknown.field, "family");
  EXPECT_NE(unknown.allowed.find("backlash_gain"), std::string::npos) << unknown.allowed;
  // The smooth loop's drive is not bx·tri_s α; a relay's y jumps where no residual moves it.
  EXPECT_EQ(fit_error(s.x, s.y, "smooth").field, "family");
  const ParamError relay = fit_error(s.x, s.y, "relay");
  EXPECT_EQ(relay.field, "family");
  EXPECT_NE(relay.reason.find("relay"), std::string::npos) << relay.reason;
  // A drive that never turns back gives no branches.
  std::vector<double> ramp(s.x.size());
  for (std::size_t i = 0; i < ramp.size(); ++i)
    ramp[i] = static_cast<double>(i);
  EXPECT_EQ(fit_error(ramp, s.y).field, "x");
  FamilyFitOptions o;
  o.max_iterations = 0;
  EXPECT_EQ(fit_family(s.x, s.y, o).error().field, "max_iterations");
}

}  // namespace
}  // namespace spmscan
