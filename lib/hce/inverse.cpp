// inverse.cpp: coefficients and the vectorizable block form of the closed-form HCE.
#include "hce/inverse.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan {

Result<HceInverse> HceInverse::make(const Loop& loop) {
  const LoopParams& p = loop.params();
  if (!loop.harmonic_y()) {
    const char* field = p.rotation_theta_rad != 0.0 ? "rotation_theta_rad"
                        : p.skew_kappa_rad != 0.0   ? "skew_kappa_rad"
                        : p.y_abs                   ? "y_abs"
                                                    : "y_power";
    const double v = p.rotation_theta_rad != 0.0 ? p.rotation_theta_rad
                     : p.skew_kappa_rad != 0.0   ? p.skew_kappa_rad
                     : p.y_abs                   ? 1.0
                                                 : p.y_power;
    return ParamError{field, std::to_string(v),
                      "0 (1 for y_power, false for y_abs) for the closed-form HCE",
                      "y(α) is not by·sin(α + Δα3): use the root-solving inverse"};
  }
  HceInverse h;
  h.a_hat_ = loop.corrected().a_hat;
  h.bx_hat_ = loop.corrected().bx_hat;
  h.tilt_ = loop.tilt_x();
  const double d13 = p.dalpha1_rad - p.dalpha3_rad, d23 = p.dalpha2_rad - p.dalpha3_rad;
  h.cos13_ = std::cos(d13);
  h.sin13_ = std::sin(d13);
  h.cos23_ = std::cos(d23);
  h.sin23_ = std::sin(d23);
  h.inv_by_ = 1.0 / p.by;
  h.x0_ = p.x0;
  h.y0_ = p.y0;
  h.m_ = p.m;
  h.n_ = p.n;
  return h;
}

void HceInverse::drive_unit_block(std::span<const double> s, std::span<const double> dir,
                                  std::span<double> x) const {
  // Passes over chunks that fit in L1: each inner loop is a plain array loop the compiler
  // vectorizes, and performs the same operations in the same order as drive_unit().
  constexpr std::size_t kChunk = 256;
  alignas(64) double sv[kChunk], c1[kChunk], s2[kChunk], p1[kChunk], p2[kChunk], pn[kChunk];
  const std::size_t total = std::min({s.size(), dir.size(), x.size()});
  for (std::size_t base = 0; base < total; base += kChunk) {
    const std::size_t len = std::min(kChunk, total - base);
    const double* si = s.data() + base;
    const double* di = dir.data() + base;
    for (std::size_t i = 0; i < len; ++i) {
      const double ss = si[i] < -1.0 ? -1.0 : (si[i] > 1.0 ? 1.0 : si[i]);
      const double r = 1.0 - ss * ss;
      const double c = di[i] * std::sqrt(r > 0.0 ? r : 0.0);
      sv[i] = ss;
      c1[i] = c * cos13_ - ss * sin13_;
      s2[i] = ss * cos23_ + c * sin23_;
      p1[i] = 1.0;
      p2[i] = 1.0;
      pn[i] = 1.0;
    }
    for (int k = 0; k < m_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        p1[i] *= c1[i];
    for (int k = 0; k < n_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        p2[i] *= s2[i];
    for (int k = 0; k < n_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        pn[i] *= sv[i];
    double* xi = x.data() + base;
    for (std::size_t i = 0; i < len; ++i) {
      xi[i] = a_hat_ * p1[i] + bx_hat_ * p2[i] + tilt_ * (sv[i] - pn[i]);
    }
  }
}

}  // namespace spmscan
