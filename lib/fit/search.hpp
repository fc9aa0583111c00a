// search.hpp: the free parameters of an (m, n) candidate and its stages — fit in x, then in y.
#pragma once

#include <cstdint>
#include <vector>

#include "fit/fit.hpp"
#include "fit/residuals.hpp"
#include "fit/solver.hpp"

namespace spmscan::fit_detail {

/// Number of Fourier coefficients of x(α) the improved model can reach for powers m, n.
int harmonic_count(int m, int n);

/// The free parameters (indices into Theta) of the model with powers m, n under the options.
std::vector<int> free_params(const FitOptions& o, int m, int n, bool improved);

/// Everything known about one (m, n) candidate.
struct Candidate {
  int m = 0, n = 0;       ///< the powers
  Theta p{};              ///< the parameters, fit coordinates
  std::vector<int> free;  ///< the parameters fitted
  double rss = 0;         ///< Σ r² of the residuals in y of the data (fit coordinates)
  double objective = 0;   ///< rss plus the anchors: what the fit in y minimizes
  double bic = 0;         ///< N·ln(rss/N) + k·ln N
  int iterations = 0;     ///< Levenberg–Marquardt steps, all stages
  int evaluations = 0;    ///< residual and Jacobian evaluations, all stages
  FitStatus status = FitStatus::kFailed;  ///< of the last stage
  bool refined = false;                   ///< went through the fit in y
  bool valid = false;                     ///< the parameters give a loop
};

/// The data of one fit in fit coordinates (x, y about ±1), their directions, the anchors.
struct Problem {
  std::vector<double> x, y;         ///< the points
  std::vector<std::int8_t> dir;     ///< direction of y: the branches of the inverse (fit in x)
  std::vector<std::int8_t> xdir;    ///< direction of x: the arcs of y_m(x) (fit in y, errors)
  Anchors anchors;                  ///< the extent the loop must have
  double hook = 0.0;                ///< x extent below which a turn of x(α) is invisible in dir
  const FitOptions* opt = nullptr;  ///< the options (not owned)

  /// N·ln(rss/N) + k·ln N over the data points (the anchors are not counted).
  double bic(double rss, std::size_t k) const;

  /// Σ r² in y of the data alone, and with the anchors; false when c.p gives no loop.
  bool rss_y(const Candidate& c, double& rss, double& objective) const;

  /// The fit in x of powers m, n from `guess`: the 1995 parameters first, then all free ones,
  /// on the points with |y − y0| ≤ 0.9·by; then its residuals in y for rss and bic.
  Candidate fit_x(int m, int n, const Theta& guess) const;

  /// Refinement of c on the residuals in y; c is kept if the refinement does not lower the
  /// objective (its work is counted either way).
  void fit_y(Candidate& c) const;
};

}  // namespace spmscan::fit_detail
