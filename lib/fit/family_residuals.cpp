// family_residuals.cpp: y_model(α(x)) − y on the branch of each point, Jacobian by differences.
#include "fit/family_residuals.hpp"

#include <algorithm>

#include "family/pulse.hpp"

namespace spmscan::fit_detail {

double drive_alpha(double x, double bx, int dir) {
  const double u = std::clamp(x / bx, -1.0, 1.0);
  const double q = kPulsePeriod / 4.0;
  return dir > 0 ? u * q : 2.0 * q - u * q;
}

FamilyResiduals::FamilyResiduals(FamilySpec base, std::vector<std::string> keys,
                                 std::vector<double> steps, std::span<const double> x,
                                 std::span<const double> y, std::span<const std::int8_t> dir,
                                 BxAnchor anchor)
    : base_(std::move(base)),
      keys_(std::move(keys)),
      steps_(std::move(steps)),
      x_(x),
      y_(y),
      dir_(dir),
      anchor_(anchor) {}

FamilySpec FamilyResiduals::spec(const Eigen::VectorXd& v) const {
  FamilySpec s = base_;
  for (std::size_t k = 0; k < keys_.size(); ++k)
    s.values[keys_[k]] = v[static_cast<Eigen::Index>(k)];
  return s;
}

bool FamilyResiduals::eval(const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> r) const {
  const FamilySpec s = spec(v);
  const auto curve = make_family(s);
  if (!curve) return false;
  const double bx = s.get("bx");
  const FamilyCurve& c = *curve.value();
  for (std::size_t i = 0; i < x_.size(); ++i) {
    r[static_cast<Eigen::Index>(i)] = c.at(drive_alpha(x_[i], bx, dir_[i])).y - y_[i];
  }
  if (anchor_.weight > 0) {
    r[static_cast<Eigen::Index>(x_.size())] = anchor_.weight * (bx - anchor_.bx_data);
  }
  return true;
}

bool FamilyResiduals::jacobian(const Eigen::VectorXd& v, Eigen::MatrixXd& jac) const {
  const auto rows = static_cast<Eigen::Index>(size());
  Eigen::VectorXd r0(rows), rp(rows), rm(rows);
  if (!eval(v, r0)) return false;
  jac.resize(rows, static_cast<Eigen::Index>(keys_.size()));
  for (std::size_t k = 0; k < keys_.size(); ++k) {
    const auto col = static_cast<Eigen::Index>(k);
    const double h = steps_[k];
    Eigen::VectorXd vp = v, vm = v;
    vp[col] += h;
    vm[col] -= h;
    const bool up = eval(vp, rp), down = eval(vm, rm);
    if (up && down) {
      jac.col(col) = (rp - rm) / (2.0 * h);
    } else if (up) {
      jac.col(col) = (rp - r0) / h;
    } else if (down) {
      jac.col(col) = (r0 - rm) / h;
    } else {
      jac.col(col).setZero();
    }
  }
  return true;
}

}  // namespace spmscan::fit_detail
