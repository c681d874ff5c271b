// Hypothesis "eq8": X + X^T - X^T dM/dt X - Gamma >= 0 at every state of the workspace, proven by
// branch and bound without zeta; a refutation comes with a concrete state whose negative eigenvalue
// this test recomputes in double.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

Eigen::MatrixXd Eq8(const Certificate& c, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const Eigen::MatrixXd X = c.Y.inverse();
  return X + X.transpose() - X.transpose() * MassMatrixDot(BuiltinWg2Model(), q, dq) * X - c.Gamma;
}

// min over the q-grid, the vertices and random interior velocities of lambda_min(eq 8).
SampledState SampledMin(const Certificate& c) {
  std::mt19937_64 rng(81);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto velocities = [&] {
    std::vector<Eigen::VectorXd> out = VelocityVertices(c);
    Eigen::VectorXd inner(2);
    inner << c.dq_max[0] * unit(rng), c.dq_max[1] * unit(rng);
    out.push_back(inner);
    return out;
  };
  return MinOverStates(
      c, kCoarseGrid,
      [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) { return LambdaMin(Eq8(c, q, v)); },
      velocities);
}

TEST(HypothesisEq8, HoldsAndTheMarginIsBelowEverySampledState) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const double margin = Result(ExpectProven(c, "eq8"), "eq8").margin;
    EXPECT_GT(margin, 0.0);
    EXPECT_LE(margin, SampledMin(c.certificate).value);
  }
}

TEST(HypothesisEq8, RefutedAtAConcreteStateWhenGammaAsksTooMuch) {
  // Gamma raised by just more than eq 8's smallest sampled eigenvalue: eq 8 then fails near the
  // worst state only, and verify must find a state there.
  Certificate c = Wg2Certificates().back().certificate;
  const SampledState worst = SampledMin(c);
  const double m = worst.value;
  c.Gamma += (m + 1e-3 * std::fabs(m)) * Eigen::MatrixXd::Identity(2, 2);
  c.Gamma_inv = c.Gamma.inverse();
  const VerifyReport report = Verify(BuiltinWg2Model(), c);
  const HypothesisResult& h = Result(report, "eq8");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_TRUE(InBox(c, h.counterexample_q, h.counterexample_dq));
  const double lambda = LambdaMin(Eq8(c, h.counterexample_q, h.counterexample_dq));
  EXPECT_LT(lambda, 0.0) << "the counterexample, recomputed in double";
  EXPECT_NEAR(h.margin, lambda, 1e-9 * (1.0 + std::fabs(lambda))) << "the reported eigenvalue";
  EXPECT_NEAR(h.counterexample_q(1), worst.q(1), 0.05) << "near the worst sampled state";
}

TEST(HypothesisEq8, IsProvenDirectlyWithoutZeta) {
  // A certificate whose zeta claim is absurdly low still satisfies eq 8: the proof does not use it.
  Certificate c = Wg2Certificates().back().certificate;
  c.zeta_upper = 1e-9;
  c.zeta_lower = 0.0;
  const VerifyReport report = Verify(BuiltinWg2Model(), c);
  EXPECT_EQ(Result(report, "eq8").status, HypothesisStatus::kProven);
  EXPECT_EQ(Result(report, "zeta").status, HypothesisStatus::kRefuted);
}

}  // namespace
}  // namespace wg2::testing
