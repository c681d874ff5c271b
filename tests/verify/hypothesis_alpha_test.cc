// Hypothesis "alpha": V = e^T X^T M(q) X e decays at least at 2 alpha for constant disturbances,
// i.e. Y + Y^T - dM/dt - 2 alpha M(q) >= 0 on the workspace (proven directly, and also through
// Y + Y^T - zeta I - 2 alpha M_star >= 0); the claim must not be better than that.
#include <gtest/gtest.h>

#include <cmath>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

// docs/design.md: alpha* is about 17.6 1/s for omega_max = 20 rad/s (an independent solver).
constexpr double kReferenceAlpha = 17.6;

// min over states of lambda_min(Y + Y^T - dM/dt, 2 M): the rate of V at each state.
SampledState SampledRate(const Certificate& c) {
  return MinOverStates(c, kCoarseGrid, [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    return GeneralizedLambdaMin(c.Y + c.Y.transpose() - MassMatrixDot(BuiltinWg2Model(), q, v),
                                2.0 * MassMatrix(BuiltinWg2Model(), q));
  });
}

TEST(HypothesisAlpha, HoldsAndVerifysRateMatchesSampling) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "alpha");
    const double sampled = SampledRate(c.certificate).value;
    EXPECT_LE(report.figures.alpha_direct, sampled);
    EXPECT_GE(report.figures.alpha_direct, sampled * (1.0 - 1e-3));
    EXPECT_GE(report.alpha_proven, c.certificate.alpha);
    // The route through zeta and M_star, recomputed here.
    const Eigen::MatrixXd a = 2.0 * c.certificate.Y - report.zeta_upper * Eigen::MatrixXd::Identity(2, 2);
    const double lmi_alpha = GeneralizedLambdaMin(a, 2.0 * c.certificate.M_star);
    EXPECT_LE(report.figures.alpha_lmi, lmi_alpha);
    EXPECT_GE(report.figures.alpha_lmi, lmi_alpha * (1.0 - 1e-9));
    EXPECT_LE(report.figures.alpha_lmi, report.figures.alpha_direct) << "M_star >= M, zeta I >= dM/dt";
  }
}

// wg2-design-gains solves for the relaxed rate (zeta I, M_star: the reference of docs/design.md) and
// states the better one verify proves from eq 8 directly, backed off by 0.2%.
TEST(HypothesisAlpha, TheDesignStatesTheRateVerifyProves) {
  const NamedCertificate c = Wg2Certificates().front();
  if (c.source != "wg2-design-gains") GTEST_SKIP() << "no design in this build";
  const VerifyReport report = ExpectProven(c, "alpha");
  EXPECT_GT(c.certificate.alpha, 1.05 * kReferenceAlpha);
  EXPECT_LE(c.certificate.alpha, report.figures.alpha_direct);
  EXPECT_GE(c.certificate.alpha, (1.0 - 3e-3) * report.figures.alpha_direct);
  EXPECT_NEAR(report.figures.alpha_lmi, kReferenceAlpha, 0.01 * kReferenceAlpha);
}

TEST(HypothesisAlpha, RefutedWhenTooGoodWithTheStateWhereVDecaysSlower) {
  Certificate c = Wg2Certificates().back().certificate;
  c.alpha = 1.01 * SampledRate(c).value;
  const HypothesisResult& h = VerifyHypothesis(c, "alpha");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_TRUE(InBox(c, h.counterexample_q, h.counterexample_dq));
  const double rate = GeneralizedLambdaMin(
      c.Y + c.Y.transpose() - MassMatrixDot(BuiltinWg2Model(), h.counterexample_q, h.counterexample_dq),
      2.0 * MassMatrix(BuiltinWg2Model(), h.counterexample_q));
  EXPECT_LT(rate, c.alpha);
}

}  // namespace
}  // namespace wg2::testing
