// Hypothesis "zeta": the certificate's zeta.upper bounds |dM/dt|_2 over the workspace. Verify's own
// bracket of the supremum is checked against dense sampling here, in double, over the q-grid and
// both the vertices and interior velocities.
#include <gtest/gtest.h>

#include <cmath>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

// docs/design.md: "zeta is about 4.26e-4" for the WG2 defaults.
constexpr double kSpecZeta = 4.26e-4;

double Norm2(const Eigen::MatrixXd& a) { return std::max(LambdaMax(a), -LambdaMin(a)); }

double SampledZeta(const Certificate& c) {
  return MaxOverStates(c, kFineGrid, [](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
           return std::max(Norm2(MassMatrixDot(BuiltinWg2Model(), q, v)),
                           Norm2(MassMatrixDot(BuiltinWg2Model(), q, 0.5 * v)));
         }).value;
}

TEST(HypothesisZeta, VerifysBracketContainsTheSampledSupremumAndIsTight) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "zeta");
    const double sampled = SampledZeta(c.certificate);
    EXPECT_LE(sampled, report.zeta_upper);
    EXPECT_LE(report.figures.zeta_lower, sampled * (1.0 + 1e-12));
    EXPECT_LE(report.zeta_upper - report.figures.zeta_lower, 1e-6 * sampled);
    EXPECT_NEAR(report.zeta_upper, kSpecZeta, 1e-2 * kSpecZeta);
    EXPECT_GE(c.certificate.zeta_upper, report.zeta_upper);
    EXPECT_EQ(Result(report, "zeta").margin, c.certificate.zeta_upper - report.zeta_upper);
  }
}

TEST(HypothesisZeta, RefutedBelowTheTruthWithACounterexampleState) {
  Certificate c = Wg2Certificates().back().certificate;
  const double sampled = SampledZeta(c);
  c.zeta_upper = 0.999 * sampled;
  c.zeta_lower = 0.99 * sampled;
  const VerifyReport report = Verify(BuiltinWg2Model(), c);
  const HypothesisResult& h = Result(report, "zeta");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_TRUE(InBox(c, h.counterexample_q, h.counterexample_dq));
  EXPECT_GT(Norm2(MassMatrixDot(BuiltinWg2Model(), h.counterexample_q, h.counterexample_dq)),
            c.zeta_upper);
  // Verify does not use the claim: its own bound, and the LMI with it, are unchanged.
  EXPECT_GE(report.zeta_upper, sampled);
  EXPECT_EQ(Result(report, "lmi").status, HypothesisStatus::kProven);
}

TEST(HypothesisZeta, RefutedWhenTheStatedLowerEndExceedsTheSupremum) {
  Certificate c = Wg2Certificates().back().certificate;
  c.zeta_lower = 1.01 * SampledZeta(c);
  c.zeta_upper = 1.02 * c.zeta_lower;
  EXPECT_EQ(VerifyHypothesis(c, "zeta").status, HypothesisStatus::kRefuted);
}

}  // namespace
}  // namespace wg2::testing
