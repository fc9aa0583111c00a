// shifted_solve.cpp: Eigen's Powell hybrid solver behind a std::function, and a bracketed scalar
// root.
#include "family/shifted_solve.hpp"

#include <unsupported/Eigen/NonLinearOptimization>

#include <cmath>

namespace spmscan {

namespace {

// The functor shape HybridNonLinearSolver::hybrd1 calls: operator() only (it differences itself).
struct Functor {
  const Equations& f;
  int operator()(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    out.resize(v.size());
    return f(v, out) ? 0 : -1;
  }
};

bool small(const Equations& f, const Eigen::VectorXd& v, double tol) {
  Eigen::VectorXd out(v.size());
  return f(v, out) && out.allFinite() && out.cwiseAbs().maxCoeff() <= tol;
}

}  // namespace

std::optional<Eigen::VectorXd> solve_roots(const Equations& f, Eigen::VectorXd start, double tol) {
  if (small(f, start, tol)) return start;
  Functor functor{f};
  Eigen::HybridNonLinearSolver<Functor> solver(functor);
  solver.hybrd1(start, 1e-15);
  if (!small(f, start, tol)) return std::nullopt;
  return start;
}

std::optional<double> solve_scalar(const std::function<double(double)>& f, double lo, double hi,
                                   int grid, double tol) {
  double u = lo, fu = f(lo);
  for (int i = 1; i <= grid; ++i) {
    const double v = lo + (hi - lo) * i / grid, fv = f(v);
    if (fu == 0.0) return u;
    if (std::isfinite(fu) && std::isfinite(fv) && fu * fv < 0.0) {
      // Bisect the bracket down first: the polish then starts where f is locally smooth.
      double a = u, b = v, fa = fu;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (a + b), fm = f(m);
        if (fa * fm <= 0.0) {
          b = m;
        } else {
          a = m, fa = fm;
        }
      }
      const Equations eq = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
        out[0] = f(x[0]);
        return std::isfinite(out[0]);
      };
      if (auto r = solve_roots(eq, Eigen::VectorXd::Constant(1, 0.5 * (a + b)), tol))
        return (*r)[0];
      return std::nullopt;
    }
    u = v, fu = fv;
  }
  return std::nullopt;
}

}  // namespace spmscan
