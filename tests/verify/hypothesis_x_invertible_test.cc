// Hypothesis "x_invertible" (theorem hypothesis 1): X invertible with a rigorous lower bound of
// sigma_min(X), and X = Y^-1 to rounding (otherwise the certificate is inconsistent).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "observer/io/builtin_models.h"
#include "observer/math/dense_eigen.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

double SigmaMin(const Eigen::MatrixXd& x) {
  const SingularValueDecomposition svd = Svd(x);
  return svd.singularValues()(x.rows() - 1);
}

TEST(HypothesisXInvertible, HoldsWithATightLowerBoundOfSigmaMin) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "x_invertible");
    const double sigma = SigmaMin(c.certificate.X);
    EXPECT_LE(report.figures.sigma_min_X, sigma);
    EXPECT_GE(report.figures.sigma_min_X, sigma * (1.0 - 1e-9)) << c.source;
    EXPECT_EQ(Result(report, "x_invertible").margin, report.figures.sigma_min_X);
  }
}

TEST(HypothesisXInvertible, AnInverseComputedAnotherWayIsTheInverseToRounding) {
  Certificate c = Wg2Certificates().back().certificate;
  c.X = c.Y.fullPivLu().inverse();
  EXPECT_EQ(VerifyHypothesis(c, "x_invertible").status, HypothesisStatus::kProven);
}

TEST(HypothesisXInvertible, RefutedWhenXIsSingular) {
  Certificate c = Wg2Certificates().back().certificate;
  c.X.col(1) = 2.0 * c.X.col(0);
  const HypothesisResult& h = VerifyHypothesis(c, "x_invertible");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted);
  EXPECT_NE(h.reason.find("inconsistent"), std::string::npos) << h.reason;
}

TEST(HypothesisXInvertible, RefutedWhenXIsNotTheInverseOfY) {
  Certificate c = Wg2Certificates().back().certificate;
  c.X *= 1.0 + 1e-6;  // invertible, but not Y^-1
  const HypothesisResult& h = VerifyHypothesis(c, "x_invertible");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
}

}  // namespace
}  // namespace wg2::testing
