// Hypothesis "ultimate_bound": the stated ultimate bound per unit kappa is not below the one verify
// proves, sqrt(sup lambda_max(X^T M X) / inf lambda_min(X^T M X)) / alpha_proven. (The bound itself is
// put to the test by simulation in simulation_test.cc.)
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "observer/io/builtin_models.h"
#include "observer/math/dense_eigen.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

TEST(HypothesisUltimateBound, HoldsAndIsVerifysOwnBound) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "ultimate_bound");
    const double b = report.figures.ultimate_bound_per_kappa;
    EXPECT_LE(b, c.certificate.ultimate_bound_per_kappa);
    // The same quantity from sampled eigenvalues of X^T M(q) X.
    const Eigen::MatrixXd X = c.certificate.Y.inverse();
    double p_max = 0.0, p_min = 1e300;
    for (const Eigen::VectorXd& q : QGrid(c.certificate, kCoarseGrid)) {
      const Eigen::MatrixXd P = X.transpose() * MassMatrix(BuiltinWg2Model(), q) * X;
      p_max = std::max(p_max, LambdaMax(P));
      p_min = std::min(p_min, LambdaMin(P));
    }
    const double sampled = std::sqrt(p_max / p_min) / report.alpha_proven;
    EXPECT_GE(b, sampled);
    EXPECT_LE(b, sampled * (1.0 + 1e-3));
    // The design's formula (docs/design.md) with the certificate's own numbers is no tighter.
    const SingularValueDecomposition svd = Svd(X);
    const double cond = svd.singularValues()(0) / svd.singularValues()(1);
    const double spec = std::sqrt(LambdaMax(c.certificate.M_star) / c.certificate.m_min) * cond /
                        c.certificate.alpha;
    EXPECT_LE(b, spec);
  }
}

TEST(HypothesisUltimateBound, RefutedWhenBetterThanVerifyCanProve) {
  Certificate c = Wg2Certificates().back().certificate;
  const VerifyReport good = Verify(BuiltinWg2Model(), c);
  c.ultimate_bound_per_kappa = 0.5 * good.figures.ultimate_bound_per_kappa;
  const HypothesisResult& h = VerifyHypothesis(c, "ultimate_bound");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_LT(h.margin, 0.0);
}

TEST(HypothesisUltimateBound, NotStatedIsNotAClaim) {
  Certificate c = Wg2Certificates().back().certificate;
  c.ultimate_bound_per_kappa = 0.0;
  EXPECT_EQ(VerifyHypothesis(c, "ultimate_bound").status, HypothesisStatus::kProven);
}

}  // namespace
}  // namespace wg2::testing
