// test_creep_nnls.cpp: the non-negative least squares of the creep mode weights.
#include <gtest/gtest.h>

#include "fit/creep_nnls.hpp"

namespace spmscan {
namespace {

TEST(CreepNnls, MatchesTheUnconstrainedSolutionWhenItIsPositive) {
  Eigen::MatrixXd a(4, 2);
  a << 1, 0, 0, 1, 1, 1, 2, 1;
  const Eigen::VectorXd w0 = (Eigen::VectorXd(2) << 0.5, 2.0).finished();
  const Eigen::VectorXd w = nnls(a, a * w0);
  EXPECT_NEAR(w(0), 0.5, 1e-12);
  EXPECT_NEAR(w(1), 2.0, 1e-12);
}

TEST(CreepNnls, ClampsANegativeWeightToZero) {
  Eigen::MatrixXd a(3, 2);
  a << 1, 0, 0, 1, 1, 1;
  const Eigen::VectorXd b = (Eigen::VectorXd(3) << -1.0, 1.0, 0.0).finished();
  const Eigen::VectorXd w = nnls(a, b);
  EXPECT_EQ(w(0), 0.0);
  EXPECT_NEAR(w(1), 0.5, 1e-12);  // argmin (w−1)² + w² over w ≥ 0
}

TEST(CreepNnls, AllNegativeGivesZeroAndAZeroMatrixIsSafe) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 1;
  const Eigen::VectorXd b = (Eigen::VectorXd(2) << -1.0, -2.0).finished();
  EXPECT_EQ(nnls(a, b).norm(), 0.0);
  EXPECT_EQ(nnls(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Ones(3)).norm(), 0.0);
}

}  // namespace
}  // namespace spmscan
