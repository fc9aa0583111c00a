// fit.cpp: input checks, the stages of the fit, the (m, n) search and the uncertainties.
#include "fit/fit.hpp"
#include "fit/data_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "fit/guess.hpp"
#include "fit/residuals.hpp"
#include "fit/search.hpp"
#include "fit/solver.hpp"
#include "model/param_check.hpp"

namespace spmscan {

using fit_detail::Candidate;
using fit_detail::kA;
using fit_detail::kBx;
using fit_detail::kBy;
using fit_detail::kD1;
using fit_detail::kD2;
using fit_detail::kParamCount;
using fit_detail::kT;
using fit_detail::kX0;
using fit_detail::kY0;
using fit_detail::Problem;
using fit_detail::Theta;

namespace {

// Each branch needs at least this many points.
constexpr std::size_t kMinBranchPoints = 5;
// Bounds of the anchor weights: at least a data point's, at most this (an exact turning value).
constexpr double kMaxAnchorWeight = 100;
// Smallest noise assumed in fit coordinates (noise-free synthetic data).
constexpr double kMinNoise = 1e-9;

// Affine map between data units and fit coordinates, v_fit = (v − c)/s.
struct Scale {
  double cx = 0, sx = 1, cy = 0, sy = 1;

  Theta to_fit(const Theta& p) const {
    Theta q = p;
    q[kA] = p[kA] / sx;
    q[kBx] = p[kBx] / sx;
    q[kBy] = p[kBy] / sy;
    q[kT] = p[kT] / sx;
    q[kX0] = (p[kX0] - cx) / sx;
    q[kY0] = (p[kY0] - cy) / sy;
    return q;
  }
  Theta to_data(const Theta& q) const {
    Theta p = q;
    p[kA] = q[kA] * sx;
    p[kBx] = q[kBx] * sx;
    p[kBy] = q[kBy] * sy;
    p[kT] = q[kT] * sx;
    p[kX0] = cx + q[kX0] * sx;
    p[kY0] = cy + q[kY0] * sy;
    return p;
  }
};

Result<bool> check_power(const char* field, int v, bool odd) {
  if (v < 1 || v > kMaxPower || (odd && v % 2 == 0)) {
    return ParamError{
        field, std::to_string(v), odd ? "an odd integer 1 … 99" : "an integer 1 … 99", {}};
  }
  return true;
}

Result<bool> check_options(const FitOptions& o) {
  if (o.m != 0) {
    if (auto r = check_power("m", o.m, true); !r) return r.error();
  } else {
    if (o.m_candidates.empty()) return ParamError{"m_candidates", "{}", "at least one m", {}};
    for (int v : o.m_candidates)
      if (auto r = check_power("m_candidates", v, true); !r) return r.error();
  }
  if (o.n != 0) {
    if (auto r = check_power("n", o.n, false); !r) return r.error();
  } else {
    if (o.n_candidates.empty()) return ParamError{"n_candidates", "{}", "at least one n", {}};
    for (int v : o.n_candidates)
      if (auto r = check_power("n_candidates", v, false); !r) return r.error();
  }
  if (!(o.reversals.threshold > 0.0 && o.reversals.threshold < 1.0)) {
    return ParamError{
        "reversals.threshold", check::num(o.reversals.threshold), "0 < threshold < 1", {}};
  }
  if (!(o.reversals.smoothing >= 0.0 && o.reversals.smoothing <= 1.0)) {
    return ParamError{
        "reversals.smoothing", check::num(o.reversals.smoothing), "0 ≤ smoothing ≤ 1", {}};
  }
  if (!(o.bic_margin >= 0.0)) return ParamError{"bic_margin", check::num(o.bic_margin), "≥ 0", {}};
  if (o.screen_points < 0) {
    return ParamError{"screen_points", std::to_string(o.screen_points), "≥ 0 (0: all points)", {}};
  }
  if (o.refine_candidates < 1) {
    return ParamError{"refine_candidates", std::to_string(o.refine_candidates), "≥ 1", {}};
  }
  if (o.max_evaluations < 1) {
    return ParamError{"max_evaluations", std::to_string(o.max_evaluations), "≥ 1", {}};
  }
  return true;
}

// The data in fit coordinates with their directions, the hook and the anchors.
Problem make_problem(std::span<const double> x, std::span<const double> y, const Directions& xd,
                     const Directions& yd, const fit_detail::Extent& ext, const Scale& sc,
                     const FitOptions& options) {
  const std::size_t count = x.size();
  Problem pb;
  pb.opt = &options;
  pb.x.resize(count);
  pb.y.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    pb.x[i] = (x[i] - sc.cx) / sc.sx;
    pb.y[i] = (y[i] - sc.cy) / sc.sy;
  }
  pb.dir = yd.dir;
  pb.xdir = xd.dir;
  const auto [x_lo, x_hi] = std::minmax_element(x.begin(), x.end());
  pb.hook = options.reversals.threshold * (*x_hi - *x_lo) / sc.sx;
  if (options.pin_extent) {
    // Each anchor counts as a measurement of its own standard error among residuals of the
    // noise of y: weight σ_y/σ_turn, from the parabolas fitted at the turns (guess.cpp).
    pb.anchors.enabled = true;
    pb.anchors.x_top = (ext.x_top - sc.cx) / sc.sx;
    pb.anchors.x_bottom = (ext.x_bottom - sc.cx) / sc.sx;
    pb.anchors.y_top = (ext.y_top - sc.cy) / sc.sy;
    pb.anchors.y_bottom = (ext.y_bottom - sc.cy) / sc.sy;
    const double noise = std::max(ext.noise_y / sc.sy, kMinNoise);
    const double se[4] = {ext.se_x_top / sc.sx, ext.se_x_bottom / sc.sx, ext.se_y_top / sc.sy,
                          ext.se_y_bottom / sc.sy};
    for (int q = 0; q < 4; ++q) {
      pb.anchors.weight[static_cast<std::size_t>(q)] =
          std::clamp(noise / std::max(se[q], kMinNoise * 1e-3), 1.0, kMaxAnchorWeight);
    }
  }

  return pb;
}

// Every stride-th point of pb.
Problem subsample(const Problem& pb, std::size_t stride) {
  Problem s;
  s.opt = pb.opt;
  s.anchors = pb.anchors;
  s.hook = pb.hook;
  for (std::size_t i = 0; i < pb.x.size(); i += stride) {
    s.x.push_back(pb.x[i]);
    s.y.push_back(pb.y[i]);
    s.dir.push_back(pb.dir[i]);
    s.xdir.push_back(pb.xdir[i]);
  }
  return s;
}

// The lowest BIC among the eligible candidates; within bic_margin of it, the smallest m + n
// (then the smallest n). Null when no candidate is eligible.
const Candidate* choose(const std::vector<Candidate>& cands, const FitOptions& options) {
  const auto eligible = [&](const Candidate& c) {
    return c.valid && (!options.refine_y || c.refined);
  };
  double best_bic = std::numeric_limits<double>::infinity();
  for (const Candidate& c : cands)
    if (eligible(c)) best_bic = std::min(best_bic, c.bic);
  const Candidate* pick = nullptr;
  for (const Candidate& c : cands) {
    if (!eligible(c) || c.bic > best_bic + options.bic_margin) continue;
    if (!pick || c.m + c.n < pick->m + pick->n || (c.m + c.n == pick->m + pick->n && c.n < pick->n))
      pick = &c;
  }
  return pick;
}

// Covariance and standard errors in data units: the physical parameters a, bx, by, Δα1, Δα2, θ,
// x0, y0 are functions of the fit coordinates (θ = atan(t/by)), with Jacobian G on the free
// parameters: cov = G·cov_fit·Gᵀ; a parameter touched by an unidentifiable direction gets +inf.
void set_uncertainty(FitResult& out, const Candidate& c, const Scale& sc,
                     const Eigen::MatrixXd& cov_fit, const std::vector<bool>& unknown) {
  const Theta pd = sc.to_data(c.p);
  const std::size_t k = c.free.size();
  const double u = pd[kT] / pd[kBy];
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(8, static_cast<Eigen::Index>(k));
  for (std::size_t q = 0; q < k; ++q) {
    const auto j = static_cast<Eigen::Index>(q);
    switch (c.free[q]) {
      case kA:
        G(0, j) = sc.sx;
        break;
      case kBx:
        G(1, j) = sc.sx;
        break;
      case kBy:
        G(2, j) = sc.sy;
        G(5, j) = -u / (1.0 + u * u) / c.p[kBy];  // ∂θ/∂by through t/by
        break;
      case kD1:
        G(3, j) = 1.0;
        break;
      case kD2:
        G(4, j) = 1.0;
        break;
      case kT:
        G(5, j) = (sc.sx / pd[kBy]) / (1.0 + u * u);
        break;
      case kX0:
        G(6, j) = sc.sx;
        break;
      case kY0:
        G(7, j) = sc.sy;
        break;
      default:
        break;
    }
  }
  out.covariance = G * cov_fit * G.transpose();
  double* sigma[8] = {&out.uncertainty.a,           &out.uncertainty.bx,
                      &out.uncertainty.by,          &out.uncertainty.dalpha1_rad,
                      &out.uncertainty.dalpha2_rad, &out.uncertainty.skew_theta_rad,
                      &out.uncertainty.x0,          &out.uncertainty.y0};
  for (int i = 0; i < 8; ++i)
    *sigma[i] = std::sqrt(std::max(0.0, out.covariance(i, i)));
  for (std::size_t q = 0; q < k; ++q) {
    if (!unknown[q]) continue;
    for (int i = 0; i < 8; ++i) {
      if (G(i, static_cast<Eigen::Index>(q)) != 0.0) {
        *sigma[i] = std::numeric_limits<double>::infinity();
      }
    }
  }
}

// Both x and y reverse, and each branch has kMinBranchPoints points at least.
Result<bool> check_branches(std::size_t count, const Directions& xd, const Directions& yd) {
  if (xd.turns.empty()) {
    return ParamError{"x", "no reversal", "a drive that reverses at least once",
                      "both branches of the loop are needed; x only moved one way"};
  }
  if (yd.turns.empty()) {
    return ParamError{"y", "no reversal", "a response that reverses at least once",
                      "x reverses but y does not: no loop"};
  }
  for (const auto& [name, d] : {std::pair{"x", &xd}, std::pair{"y", &yd}}) {
    const auto rising = static_cast<std::size_t>(std::count(d->dir.begin(), d->dir.end(), 1));
    const std::size_t fewest = std::min(rising, count - rising);
    if (fewest < kMinBranchPoints) {
      return ParamError{
          name,
          fit_points_text(fewest) + (rising < count - rising ? " rising" : " falling"),
          "at least " + fit_points_text(kMinBranchPoints) + " in each direction",
          {}};
    }
  }
  return true;
}

// Fit coordinates: the data's extent maps to [−1, 1] in both x and y.
Result<Scale> fit_scale(const fit_detail::Extent& ext) {
  Scale sc;
  sc.cx = 0.5 * (ext.x_top + ext.x_bottom);
  sc.sx = 0.5 * (ext.x_top - ext.x_bottom);
  sc.cy = 0.5 * (ext.y_top + ext.y_bottom);
  sc.sy = 0.5 * (ext.y_top - ext.y_bottom);
  if (!(sc.sx > 0.0) || !(sc.sy > 0.0)) {
    return ParamError{"x, y", "no loop", "data whose turns span a range in x and in y", {}};
  }
  return sc;
}

// The (m, n) candidates: the fixed powers, else every pair of the candidate lists.
std::vector<std::pair<int, int>> candidate_powers(const FitOptions& options) {
  std::vector<std::pair<int, int>> powers;
  const std::vector<int> ms = options.m != 0 ? std::vector<int>{options.m} : options.m_candidates;
  const std::vector<int> ns = options.n != 0 ? std::vector<int>{options.n} : options.n_candidates;
  for (int m : ms)
    for (int n : ns)
      powers.emplace_back(m, n);
  return powers;
}

// The search runs on every stride-th point (at most screen_points of them).
std::size_t screen_stride(std::size_t count, const FitOptions& options) {
  return options.screen_points > 0 && count > static_cast<std::size_t>(options.screen_points)
             ? (count + static_cast<std::size_t>(options.screen_points) - 1) /
                   static_cast<std::size_t>(options.screen_points)
             : 1;
}

// The search on `sp`: each candidate fitted in x from its initial guess, then the
// refine_candidates of lowest BIC refined in y.
Result<std::vector<Candidate>> search_candidates(const Problem& sp, std::span<const double> x,
                                                 std::span<const double> y, const Directions& xd,
                                                 const Directions& yd, const Scale& sc,
                                                 const FitOptions& options) {
  std::vector<Candidate> cands;
  for (const auto& [m, n] : candidate_powers(options)) {
    auto guess = fit_detail::initial_guess(x, y, xd, yd, n);
    if (!guess) return guess.error();
    Theta start = guess.value();
    if (!options.fit_shift) start[kX0] = start[kY0] = 0.0;  // held at 0 in the data's units
    cands.push_back(sp.fit_x(m, n, sc.to_fit(start)));
  }
  if (options.refine_y) {
    std::vector<std::size_t> order(cands.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return cands[i].bic < cands[j].bic; });
    const std::size_t refine =
        std::min(order.size(), static_cast<std::size_t>(options.refine_candidates));
    for (std::size_t r = 0; r < refine; ++r)
      sp.fit_y(cands[order[r]]);
  }
  return cands;
}

// After a search on a subsample: every candidate's statistics on all points, the winner refined.
void rescore(const Problem& pb, std::vector<Candidate>& cands, std::size_t winner,
             const FitOptions& options) {
  for (Candidate& c : cands) {
    if (c.valid) {
      pb.rss_y(c, c.rss, c.objective);
      c.bic = pb.bic(c.rss, c.free.size());
    }
  }
  if (options.refine_y) pb.fit_y(cands[winner]);
}

// The candidates' table in data units (mean_rel_percent comes later).
std::vector<FitCandidate> candidate_table(const std::vector<Candidate>& cands, const Scale& sc) {
  std::vector<FitCandidate> table;
  for (const Candidate& c : cands) {
    FitCandidate fc;
    fc.m = c.m;
    fc.n = c.n;
    fc.rss = c.rss * sc.sy * sc.sy;
    fc.bic = c.bic;
    fc.mean_rel_percent = 0.0;
    fc.refined = c.refined;
    table.push_back(fc);
  }
  return table;
}

// The winner's residuals in y at its optimum and what follows from them.
struct Optimum {
  Eigen::VectorXd r;          // residuals: the data's, then the anchors'
  double rss = 0, s2 = 0;     // of the data alone
  std::size_t free = 0;       // free parameters
  Eigen::MatrixXd cov_fit;    // in fit coordinates
  std::vector<bool> unknown;  // per free parameter: unidentifiable
  std::size_t clamped = 0;    // points beyond the loop's range
};

// Residuals and Jacobian in y at the optimum: errors and uncertainties.
// The anchors are observations too: their rows stay in J, but s² is of the data alone.
Optimum optimum(const Problem& pb, const Candidate& pick, std::size_t count) {
  Optimum o;
  fit_detail::YResiduals res(pb.x, pb.y, pb.xdir, pick.m, pick.n, pb.anchors, pb.hook);
  o.r.resize(static_cast<Eigen::Index>(res.size()));
  Eigen::MatrixXd full_jac;
  res.eval(pick.p, o.r, &full_jac);
  o.free = pick.free.size();
  Eigen::MatrixXd jac(full_jac.rows(), static_cast<Eigen::Index>(o.free));
  for (std::size_t q = 0; q < o.free; ++q)
    jac.col(static_cast<Eigen::Index>(q)) = full_jac.col(pick.free[q]);
  o.rss = o.r.head(static_cast<Eigen::Index>(count)).squaredNorm();
  const double dof = static_cast<double>(count) - static_cast<double>(o.free);
  o.s2 = dof > 0 ? o.rss / dof : std::numeric_limits<double>::infinity();
  o.cov_fit = fit_detail::covariance(jac, o.s2, o.unknown);
  o.clamped = res.clamped();
  return o;
}

// The winner's loop parameters in data units, checked.
Result<LoopParams> fitted_params(const Candidate& pick, const Scale& sc, double sigma_a,
                                 const FitOptions& options) {
  LoopParams lp = fit_detail::to_loop_params(sc.to_data(pick.p), pick.m, pick.n);
  // A shift of Δα1 (Δα2) by π changes the sign of cos^m (sin^n) for odd m (n) and of â (b̂x)
  // with it, (2020:23), and nothing for even n: the loop is the same. Report them in [−π/2, π/2].
  lp.dalpha1_rad = std::remainder(lp.dalpha1_rad, std::numbers::pi);
  lp.dalpha2_rad = std::remainder(lp.dalpha2_rad, std::numbers::pi);
  if (!options.fit_shift) lp.x0 = lp.y0 = 0.0;  // exactly, not through the fit coordinates
  if (lp.a < 0.0) {
    // An unsplit loop fitted with noise: a slightly below 0 within its uncertainty is 0.
    if (lp.a >= -3.0 * sigma_a) {
      lp.a = 0.0;
    } else {
      return ParamError{"a", check::num(lp.a), "a ≥ 0: a loop that runs counter-clockwise",
                        "the fitted loop runs clockwise: negate x (or y) before fitting"};
    }
  }
  if (auto v = validate(lp); !v) return v.error();
  return lp;
}

// The approximation errors of the winner (in data units) and each candidate's mean error.
void set_errors(FitResult& out, const Optimum& o, const Problem& pb,
                const std::vector<Candidate>& cands, std::size_t count, const Scale& sc) {
  ApproximationErrors& e = out.errors;
  const double by = out.params.by;
  double sum_abs = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double d = std::abs(o.r[static_cast<Eigen::Index>(i)]) * sc.sy;
    e.max_abs = std::max(e.max_abs, d);
    sum_abs += d;
    if (pb.xdir[i] > 0) ++e.ascending_points;
  }
  e.points = static_cast<int>(count);
  e.beyond_range_points = static_cast<int>(o.clamped);
  e.max_rel_percent = e.max_abs / by * 100.0;                                      // (1995:41)
  e.mean_rel_percent = sum_abs / static_cast<double>(count) / (2.0 * by) * 100.0;  // (2020:90)
  e.rms = std::sqrt(o.rss / static_cast<double>(count)) * sc.sy;                   // (1995:43)
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (cands[i].valid) {
      out.candidates[i].mean_rel_percent = 0.0;
      fit_detail::YResiduals rc(pb.x, pb.y, pb.xdir, cands[i].m, cands[i].n, {}, pb.hook);
      Eigen::VectorXd rr(static_cast<Eigen::Index>(count));
      if (rc.eval(cands[i].p, rr, nullptr)) {
        out.candidates[i].mean_rel_percent = rr.cwiseAbs().mean() / (2.0 * cands[i].p[kBy]) * 100.0;
      }
    }
  }
}

}  // namespace

const char* fit_status_name(FitStatus s) {
  switch (s) {
    case FitStatus::kConverged:
      return "converged";
    case FitStatus::kMaxEvaluations:
      return "max_evaluations";
    case FitStatus::kToleranceTooSmall:
      return "tolerance_too_small";
    case FitStatus::kFailed:
      return "failed";
  }
  return "?";
}

Result<FitResult> fit_loop(std::span<const double> x, std::span<const double> y,
                           const FitOptions& options) {
  if (auto r = check_options(options); !r) return r.error();
  if (auto r = check_fit_data(x, y); !r) return r.error();
  const std::size_t count = x.size();
  const Directions xd = find_directions(x, options.reversals);
  const Directions yd = find_directions(y, options.reversals);
  if (auto r = check_branches(count, xd, yd); !r) return r.error();
  const fit_detail::Extent ext = fit_detail::data_extent(x, y, xd, yd);
  const Result<Scale> scale = fit_scale(ext);
  if (!scale) return scale.error();
  const Scale& sc = scale.value();
  const Problem pb = make_problem(x, y, xd, yd, ext, sc, options);

  // The search runs on a subsample; only the winner is refined on all points, from the optimum
  // of the search.
  const std::size_t stride = screen_stride(count, options);
  const Problem screen = stride > 1 ? subsample(pb, stride) : Problem{};
  auto searched = search_candidates(stride > 1 ? screen : pb, x, y, xd, yd, sc, options);
  if (!searched) return searched.error();
  std::vector<Candidate>& cands = searched.value();
  const Candidate* pick = choose(cands, options);
  if (!pick) {
    return ParamError{"x, y", fit_points_text(count), "points that some loop of the model can fit",
                      "no (m, n) candidate gave a valid loop"};
  }
  const auto winner = static_cast<std::size_t>(pick - cands.data());
  if (stride > 1) rescore(pb, cands, winner, options);
  pick = &cands[winner];

  FitResult out;
  out.candidates = candidate_table(cands, sc);
  const Optimum o = optimum(pb, *pick, count);
  set_uncertainty(out, *pick, sc, o.cov_fit, o.unknown);
  auto lp = fitted_params(*pick, sc, out.uncertainty.a, options);
  if (!lp) return lp.error();
  out.params = lp.value();
  out.m = pick->m;
  out.n = pick->n;
  out.free_parameters = static_cast<int>(o.free);
  out.residual_std = std::sqrt(o.s2) * sc.sy;
  out.bic = pick->bic;
  out.iterations = pick->iterations;
  out.evaluations = pick->evaluations;
  out.status = pick->status;
  out.converged = fit_detail::converged(pick->status);
  out.x_reversals = static_cast<int>(xd.turns.size());
  out.y_reversals = static_cast<int>(yd.turns.size());
  set_errors(out, o, pb, cands, count, sc);
  return out;
}

}  // namespace spmscan
