// solver.cpp: the Levenberg–Marquardt functor, the run and its status, the covariance by SVD.
#include "fit/solver.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace spmscan::fit_detail {
namespace {

// Residual returned for every point where the parameters give no loop: rejects the trial step.
constexpr double kPenalty = 1e3;
// Singular values of J below this fraction of the largest count as zero (unidentifiable).
constexpr double kRankTol = 1e-9;

// Eigen's Levenberg–Marquardt functor over the free parameters of a residual object.
template <class Res>
struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const Res& res;
  Theta base;
  const std::vector<int>& free;
  mutable Eigen::MatrixXd full_jac;
  mutable Eigen::VectorXd scratch;

  Theta theta(const Eigen::VectorXd& v) const {
    Theta p = base;
    for (std::size_t k = 0; k < free.size(); ++k)
      p[free[k]] = v[static_cast<Eigen::Index>(k)];
    return p;
  }
  int inputs() const { return static_cast<int>(free.size()); }
  int values() const { return static_cast<int>(res.size()); }
  int operator()(const Eigen::VectorXd& v, Eigen::VectorXd& f) const {
    f.resize(values());
    if (!res.eval(theta(v), f, nullptr)) f.setConstant(kPenalty);
    return 0;
  }
  // One row of the Jacobian at a time (MINPACK lmstr: only a k × k triangle is kept, no N × k
  // QR per iteration); the whole Jacobian is evaluated at the first row (rownb = 2) and kept.
  int df(const Eigen::VectorXd& v, Eigen::VectorXd& row, Eigen::Index rownb) const {
    if (rownb == 2) {
      scratch.resize(values());
      if (!res.eval(theta(v), scratch, &full_jac)) return -1;
    }
    const Eigen::Index i = rownb - 2;
    for (std::size_t k = 0; k < free.size(); ++k)
      row[static_cast<Eigen::Index>(k)] = full_jac(i, free[k]);
    return 0;
  }
};

FitStatus status_of(Eigen::LevenbergMarquardtSpace::Status s) {
  using S = Eigen::LevenbergMarquardtSpace::Status;
  switch (s) {
    case S::RelativeReductionTooSmall:
    case S::RelativeErrorTooSmall:
    case S::RelativeErrorAndReductionTooSmall:
    case S::CosinusTooSmall:
      return FitStatus::kConverged;
    case S::TooManyFunctionEvaluation:
      return FitStatus::kMaxEvaluations;
    case S::FtolTooSmall:
    case S::XtolTooSmall:
    case S::GtolTooSmall:
      return FitStatus::kToleranceTooSmall;
    default:
      return FitStatus::kFailed;
  }
}

template <class Res>
LmRun run_lm_impl(const Res& res, const Theta& start, const std::vector<int>& free, int max_eval,
                  const FitStopCheck& should_stop) {
  LmRun out;
  out.p = start;
  if (free.empty() || res.size() < free.size()) return out;
  LmFunctor<Res> f{res, start, free, {}, {}};
  Eigen::VectorXd v(static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k)
    v[static_cast<Eigen::Index>(k)] = start[free[k]];
  Eigen::LevenbergMarquardt<LmFunctor<Res>> lm(f);
  lm.parameters.maxfev = max_eval;
  // Converged once a step would lower the sum of squares by less than ~1 % of one point's
  // share: a relative reduction of 0.01/N (MINPACK's ftol), tighter than that buys nothing.
  lm.parameters.ftol = std::clamp(0.01 / static_cast<double>(res.size()), 1e-10, 1e-4);
  auto st = lm.minimizeOptimumStorageInit(v);
  if (st == Eigen::LevenbergMarquardtSpace::ImproperInputParameters) return out;
  bool stopped = false;
  do {
    if (should_stop && should_stop()) {
      stopped = true;
      break;
    }
    st = lm.minimizeOptimumStorageOneStep(v);
    ++out.iterations;
  } while (st == Eigen::LevenbergMarquardtSpace::Running);
  out.status = stopped ? FitStatus::kFailed : status_of(st);
  out.evaluations = static_cast<int>(lm.nfev + lm.njev);
  out.p = f.theta(v);
  return out;
}

}  // namespace

LmRun run_lm(const YResiduals& res, const Theta& start, const std::vector<int>& free,
             int max_evaluations, const FitStopCheck& should_stop) {
  return run_lm_impl(res, start, free, max_evaluations, should_stop);
}

LmRun run_lm(const XResiduals& res, const Theta& start, const std::vector<int>& free,
             int max_evaluations, const FitStopCheck& should_stop) {
  return run_lm_impl(res, start, free, max_evaluations, should_stop);
}

bool converged(FitStatus s) {
  return s == FitStatus::kConverged || s == FitStatus::kToleranceTooSmall;
}

Eigen::MatrixXd covariance(const Eigen::MatrixXd& jac, double s2, std::vector<bool>& unknown) {
  const Eigen::Index k = jac.cols();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(k, k);
  unknown.assign(static_cast<std::size_t>(k), false);
  const double smax = sv.size() > 0 ? sv[0] : 0.0;
  for (Eigen::Index j = 0; j < sv.size(); ++j) {
    if (sv[j] > kRankTol * smax) {
      cov += (s2 / (sv[j] * sv[j])) * V.col(j) * V.col(j).transpose();
    } else {
      for (Eigen::Index q = 0; q < k; ++q)
        if (std::abs(V(q, j)) > 1e-6) unknown[static_cast<std::size_t>(q)] = true;
    }
  }
  return cov;
}

}  // namespace spmscan::fit_detail
