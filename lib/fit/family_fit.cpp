// family_fit.cpp: input checks, the families it can fit, Levenberg–Marquardt, errors, uncertainty.
#include "fit/family_fit.hpp"
#include "fit/data_check.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>

#include "family/pulse.hpp"
#include "fit/branches.hpp"
#include "fit/family_guess.hpp"
#include "fit/family_residuals.hpp"
#include "fit/solver.hpp"
#include "model/param_check.hpp"

namespace spmscan {

using check::num;
using fit_detail::FamilyResiduals;

namespace {

// Bounds of the bx anchor's weight: at least a data point's, at most this (an exact drive).
constexpr double kMaxAnchorWeight = 100;
// Smallest relative noise and turning-value error assumed (noise-free synthetic data).
constexpr double kMinRelNoise = 1e-9, kMinRelSe = 1e-12;
// Residual of every point where a trial step gives no valid loop, per by: rejects the step.
constexpr double kPenalty = 1e3;
// Difference step of each key, relative to its value or unit.
constexpr double kRelStep = 1e-6;
// The keys of (2020:47); a family with others (phase shifts, powers) is not of this form.
constexpr std::array<std::string_view, 5> kKeys{"a", "bx", "by", "beta_deg", "gamma_deg"};
// Points of α at which the family's drive is compared with bx·tri_s α.
constexpr int kDriveChecks = 24;

// Why the family cannot be fitted (empty: it can): its keys must be those of (2020:47), its
// drive x = bx·tri_s α and its y continuous in α — a relay's jump sits between two samples, the
// residual is flat in the parameters that move it, so the least squares cannot place it.
std::string unsupported_reason(const FamilyInfo& info) {
  bool has_bx = false;
  for (const FamilyParam& p : info.params) {
    const std::string key = p.key;
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      return "its key " + key + " is not one of a, bx, by, beta_deg, gamma_deg (2020:47)";
    }
    has_bx = has_bx || key == "bx";
  }
  if (!has_bx) return "it has no saturation point bx";
  const auto curve = make_family(default_family_spec(info));
  if (!curve) return "its default loop is invalid";
  const FamilyCurve& c = *curve.value();
  const double bx = c.spec().get("bx");
  for (int j = 0; j < kDriveChecks; ++j) {
    const double alpha = kPulsePeriod * (j + 0.37) / kDriveChecks;
    if (std::abs(c.at(alpha).x - bx * tri_s(alpha)) > 1e-9 * bx) {
      return "its drive is not x = bx·tri_s α (2020:47)";
    }
  }
  const auto corners = c.corners();
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    if (corners[k].alpha == corners[k + 1].alpha && corners[k].y != corners[k + 1].y) {
      return "its y jumps (a relay): the residual is flat in the parameters that move a jump";
    }
  }
  return {};
}

std::string supported_names() {
  std::string s;
  for (const FamilyInfo& f : families()) {
    if (!unsupported_reason(f).empty()) continue;
    s += (s.empty() ? "" : ", ") + std::string(f.name);
  }
  return s.empty() ? "none registered" : s;
}

Result<const FamilyInfo*> check_family(const std::string& name) {
  const FamilyInfo* info = family_by_name(name);
  if (!info) {
    return ParamError{"family", "\"" + name + "\"", "one of " + supported_names(),
                      "unknown family"};
  }
  if (const std::string why = unsupported_reason(*info); !why.empty()) {
    return ParamError{"family", "\"" + name + "\"", "one of " + supported_names(), why};
  }
  return info;
}

Result<bool> check_options(const FamilyFitOptions& o) {
  if (o.max_iterations < 1) {
    return ParamError{"max_iterations", std::to_string(o.max_iterations), "≥ 1", {}};
  }
  if (!(o.reversals.threshold > 0.0 && o.reversals.threshold < 1.0)) {
    return ParamError{"reversals.threshold", num(o.reversals.threshold), "0 < threshold < 1", {}};
  }
  if (!(o.reversals.smoothing >= 0.0 && o.reversals.smoothing <= 1.0)) {
    return ParamError{"reversals.smoothing", num(o.reversals.smoothing), "0 ≤ smoothing ≤ 1", {}};
  }
  return true;
}

// Eigen's Levenberg–Marquardt functor over the fitted keys.
struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const FamilyResiduals& res;
  double penalty;

  int inputs() const { return static_cast<int>(res.keys().size()); }
  int values() const { return static_cast<int>(res.size()); }
  int operator()(const Eigen::VectorXd& v, Eigen::VectorXd& f) const {
    f.resize(values());
    if (!res.eval(v, f)) f.setConstant(penalty);
    return 0;
  }
  int df(const Eigen::VectorXd& v, Eigen::MatrixXd& jac) const {
    return res.jacobian(v, jac) ? 0 : -1;
  }
};

// The difference step of key k: relative to its value, or to its unit near 0 (x units for the
// split and saturation in x, y units for by, 1° for angles).
double step_of(const std::string& key, double value, const fit_detail::FamilyData& d) {
  const bool angle = key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0;
  const double unit = angle ? 1.0 : (key == "by" ? d.by : d.bx);
  return kRelStep * std::max(std::abs(value), unit);
}

// The family's real parameters (integers and booleans keep their values) and their steps at
// the values of `base`.
void real_keys(const FamilyInfo& info, const FamilySpec& base, const fit_detail::FamilyData& d,
               std::vector<std::string>& keys, std::vector<double>& steps) {
  for (const FamilyParam& p : info.params) {
    if (p.kind != ParamKind::kReal) continue;
    keys.emplace_back(p.key);
    steps.push_back(step_of(p.key, base.get(p.key), d));
  }
}

// The anchor counts as a measurement of its own standard error among residuals of the noise
// of y (weight σ_y/σ_bx in coordinates scaled by bx and by), as fit_loop's extent anchors.
fit_detail::BxAnchor bx_anchor(const fit_detail::FamilyData& d) {
  const double w =
      std::clamp(std::max(d.noise_y / d.by, kMinRelNoise) / std::max(d.bx_se / d.bx, kMinRelSe),
                 1.0, kMaxAnchorWeight);
  return {d.bx, w * d.by / d.bx};
}

// Levenberg–Marquardt from v to its optimum (in place): iterations and convergence in `out`.
void minimize(const FamilyResiduals& res, const fit_detail::FamilyData& d,
              const FamilyFitOptions& options, Eigen::VectorXd& v, FamilyFitResult& out) {
  LmFunctor f{res, kPenalty * d.by};
  Eigen::LevenbergMarquardt<LmFunctor> lm(f);
  // Converged once a step would lower the sum of squares by less than ~1 % of one point's
  // share, as fit_loop's runs.
  lm.parameters.ftol = std::clamp(0.01 / static_cast<double>(res.size()), 1e-10, 1e-4);
  lm.parameters.maxfev = 10 * options.max_iterations;
  using Status = Eigen::LevenbergMarquardtSpace::Status;
  Status st = lm.minimizeInit(v);
  while (st != Status::ImproperInputParameters && out.iterations < options.max_iterations) {
    if (options.should_stop && options.should_stop()) {  // FitStopCheck: not converged
      st = Status::UserAsked;
      break;
    }
    st = lm.minimizeOneStep(v);
    ++out.iterations;
    if (st != Status::Running) break;
  }
  out.converged = st != Status::Running && st != Status::ImproperInputParameters &&
                  st != Status::TooManyFunctionEvaluation && st != Status::UserAsked;
}

// Errors (2020:90) over all points `rp`, on the branches of the fit.
void set_errors(FamilyFitResult& out, const Eigen::VectorXd& rp, double by,
                std::span<const double> x, const Directions& xd) {
  const double bx = out.spec.get("bx");
  const Eigen::Index n = rp.size();
  ApproximationErrors& e = out.errors;
  e.max_abs = rp.cwiseAbs().maxCoeff();
  e.max_rel_percent = e.max_abs / by * 100.0;
  e.mean_rel_percent = rp.cwiseAbs().mean() / (2.0 * by) * 100.0;
  e.rms = std::sqrt(rp.squaredNorm() / static_cast<double>(n));
  e.points = static_cast<int>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (xd.dir[static_cast<std::size_t>(i)] > 0) ++e.ascending_points;
    if (std::abs(x[static_cast<std::size_t>(i)]) > bx) ++e.beyond_range_points;
  }
}

// Standard errors s²·(JᵀJ)⁻¹, J of the points and the anchor.
void set_standard_errors(FamilyFitResult& out, const FamilyResiduals& res, const Eigen::VectorXd& v,
                         const Eigen::VectorXd& rp) {
  const auto n = rp.size();
  const auto k = static_cast<Eigen::Index>(out.keys.size());
  const double dof = static_cast<double>(std::max<Eigen::Index>(n - k, 1));
  const double s2 = rp.squaredNorm() / dof;
  out.residual_std = std::sqrt(s2);
  Eigen::MatrixXd jac;
  out.standard_errors.assign(out.keys.size(), std::numeric_limits<double>::infinity());
  if (res.jacobian(v, jac)) {
    std::vector<bool> unknown;
    const Eigen::MatrixXd cov = fit_detail::covariance(jac, s2, unknown);
    for (Eigen::Index q = 0; q < k; ++q) {
      if (!unknown[static_cast<std::size_t>(q)]) {
        out.standard_errors[static_cast<std::size_t>(q)] = std::sqrt(cov(q, q));
      }
    }
  }
}

}  // namespace

Result<FamilyFitResult> fit_family(std::span<const double> x, std::span<const double> y,
                                   const FamilyFitOptions& options) {
  if (auto r = check_options(options); !r) return r.error();
  const auto info = check_family(options.family);
  if (!info) return info.error();
  if (auto r = check_fit_data(x, y); !r) return r.error();
  const Directions xd = find_directions(x, options.reversals);
  const auto data = fit_detail::read_family_data(x, y, xd);
  if (!data) return data.error();
  const fit_detail::FamilyData& d = data.value();

  // Every real parameter of the family is fitted, from the start family_start finds.
  const FamilySpec base = validate_family(default_family_spec(*info.value())).value();
  std::vector<std::string> keys;
  std::vector<double> steps;
  real_keys(*info.value(), base, d, keys, steps);
  const fit_detail::BxAnchor anchor = bx_anchor(d);
  FamilyResiduals res(base, keys, {}, x, y, xd.dir, anchor);
  const auto start = fit_detail::family_start(res, base, d);
  if (!start) return start.error();
  for (std::size_t k = 0; k < keys.size(); ++k)
    steps[k] = step_of(keys[k], start.value()[static_cast<Eigen::Index>(k)], d);
  res = FamilyResiduals(base, keys, steps, x, y, xd.dir, anchor);

  FamilyFitResult out;
  out.keys = keys;
  out.start_values.assign(start.value().begin(), start.value().end());
  Eigen::VectorXd v = start.value();
  minimize(res, d, options, v, out);
  const auto curve = make_family(res.spec(v));
  if (!curve) return curve.error();  // LM accepts only valid steps from a valid start
  const FamilyCurve& c = *curve.value();
  out.spec = c.spec();

  Eigen::VectorXd r(static_cast<Eigen::Index>(res.size()));
  res.eval(v, r);
  const Eigen::VectorXd rp = r.head(static_cast<Eigen::Index>(res.points()));
  set_errors(out, rp, c.y_scale(), x, xd);
  set_standard_errors(out, res, v, rp);
  return out;
}

}  // namespace spmscan
