// The certified workspace bounds of the PUMA 560 example (6 joints with armature, its documented
// workspace) within 1% of what is attained, the issue-16 target, and checked against KDL at dense
// samples: no sampled |dM/dt|_2 above zeta, no lambda_max(M(q)) above lambda_max(M_*) (nor M(q)
// outside M_* >= M), no lambda_min(M(q)) below m_min; the attained values are KDL's too. About a
// minute on 2 threads in Release (design/workspace_bounds.h, docs/design.md section 3c).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "design/matrix_family.h"
#include "design/workspace_bounds.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kRatio = 1.01;       // the target: certified / attained
constexpr int kSamples = 20000;       // random states in the workspace
constexpr double kStep = 1e-6;        // central differences of KDL's M along the velocity [rad]

Eigen::VectorXd Eigenvalues(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues();
}

// dM/dt(q, v) from KDL's M by a central difference (error O(kStep^2), far below the checks' slack).
Eigen::MatrixXd KdlMassDot(testing::KdlOracle* kdl, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  return (kdl->Evaluate(q + kStep * v, zero).M - kdl->Evaluate(q - kStep * v, zero).M) / (2.0 * kStep);
}

double Norm2(const Eigen::MatrixXd& m) { return Eigenvalues(m).cwiseAbs().maxCoeff(); }

TEST(Puma560Bounds, ZetaMStarAndMMinAreWithinOnePercentAndHoldAgainstKdl) {
  const RobotModel puma = testing::Puma560Example();
  // Joint 1 never moves M, and the flange (link 6) is symmetric about its axis.
  ASSERT_EQ(DependentCoordinates(puma), std::vector<int>({1, 2, 3, 4}));
  // The parts of CertifyWorkspaceBounds, each to its own tolerance: rho's is relative to
  // lambda_max(M_c) (it enters through lambda_max(M_*)), so 1% of rho itself is about 3e-3 of that.
  WorkspaceBoundsOptions options;
  options.time_budget_seconds = 240.0;  // a bound, not the expected time
  options.threads = 2;
  const std::vector<int> dependent = DependentCoordinates(puma);
  WorkspaceBounds b;
  options.tol = 1e-2;
  b.zeta = CertifyZeta(puma, dependent, options);
  b.lambda_min_M = CertifyMassMinimum(puma, dependent, options);
  b.m_min = b.lambda_min_M.lower;
  Eigen::VectorXd centre(puma.dof());
  for (int i = 0; i < puma.dof(); ++i) centre(i) = 0.5 * (puma.joints[i].q_min + puma.joints[i].q_max);
  testing::KdlOracle kdl(puma);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(puma.dof());
  b.M_centre = kdl.Evaluate(centre, zero).M;
  b.M_centre = 0.5 * (b.M_centre + b.M_centre.transpose());
  options.tol = 2e-3;
  b.rho = CertifyMassShift(puma, dependent, b.M_centre, options);
  b.M_star = b.M_centre + b.rho.upper * Eigen::MatrixXd::Identity(puma.dof(), puma.dof());
  std::printf("[ puma560 ] zeta %.6g / %.6g (%ld boxes, %.1f s), rho %.6g / %.6g (%ld, %.1f s), "
              "m_min %.6g / %.6g (%ld, %.2f s)\n",
              b.zeta.upper, b.zeta.lower, b.zeta.boxes, b.zeta.seconds, b.rho.upper, b.rho.lower, b.rho.boxes,
              b.rho.seconds, b.m_min, b.lambda_min_M.upper, b.lambda_min_M.boxes, b.lambda_min_M.seconds);
  EXPECT_TRUE(b.zeta.converged) << b.zeta.stop;
  EXPECT_TRUE(b.rho.converged) << b.rho.stop;
  EXPECT_TRUE(b.lambda_min_M.converged) << b.lambda_min_M.stop;
  EXPECT_LE(b.zeta.upper, kRatio * b.zeta.lower);
  EXPECT_LE(b.rho.upper, kRatio * b.rho.lower);
  EXPECT_GT(b.m_min, 0.0);
  EXPECT_LE(b.lambda_min_M.upper, kRatio * b.m_min);

  const int n = puma.dof();
  // The attained values are KDL's at their states (M_c above is KDL's too; the search's own M_c is
  // the interval dynamics' midpoint, equal to rounding).
  EXPECT_NEAR(Norm2(KdlMassDot(&kdl, b.zeta.q, b.zeta.dq)), b.zeta.lower, 1e-6 * b.zeta.lower);
  EXPECT_NEAR(Eigenvalues(kdl.Evaluate(b.lambda_min_M.q, zero).M)(0), b.lambda_min_M.upper,
              1e-9 * b.lambda_min_M.upper);
  EXPECT_NEAR(Eigenvalues(kdl.Evaluate(b.rho.q, zero).M - b.M_centre)(n - 1), b.rho.lower, 1e-9 * b.rho.lower);

  // Dense samples in the workspace (velocity vertices for zeta): nothing beyond the bounds.
  std::mt19937 rng(16);
  double zeta_sampled = 0.0, m_sampled = 1e300, star_margin = 1e300;
  Eigen::VectorXd q(n), v(n);
  for (int s = 0; s < kSamples; ++s) {
    for (int i = 0; i < n; ++i) {
      const JointSpec& j = puma.joints[i];
      q(i) = std::uniform_real_distribution<double>(j.q_min, j.q_max)(rng);
      v(i) = (rng() & 1) ? j.dq_max : -j.dq_max;
    }
    const Eigen::MatrixXd M = kdl.Evaluate(q, zero).M;
    m_sampled = std::min(m_sampled, Eigenvalues(M)(0));
    star_margin = std::min(star_margin, Eigenvalues(b.M_star - M)(0));
    if (s % 4 == 0) zeta_sampled = std::max(zeta_sampled, Norm2(KdlMassDot(&kdl, q, v)));
  }
  std::printf("[ puma560 ] sampled: |dM/dt|_2 <= %.6g, lambda_min(M) >= %.6g, lambda_min(M_* - M) >= %.3g\n",
              zeta_sampled, m_sampled, star_margin);
  EXPECT_LE(zeta_sampled, b.zeta.upper);
  EXPECT_GE(m_sampled, b.m_min);
  EXPECT_GE(star_margin, 0.0);
}

}  // namespace
}  // namespace wg2
