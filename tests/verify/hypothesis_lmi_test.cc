// Hypothesis "lmi": the card's LMI [[Y + Y^T - zeta I, Y^T], [Y, Gamma_inv]] > 0 holds with the zeta
// verify proves (never the certificate's), and the stated lmi_min_eigenvalue is a lower bound of the
// LMI's smallest eigenvalue at the certificate's zeta.upper.
#include <gtest/gtest.h>

#include <cmath>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

TEST(HypothesisLmi, HoldsWithVerifysZetaAndTheMarginIsTheSmallestEigenvalue) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "lmi");
    const double lambda = LambdaMin(Lmi(c.certificate, report.zeta_upper));
    EXPECT_GT(lambda, 0.0);
    EXPECT_LE(report.figures.lmi_margin, lambda);
    EXPECT_GE(report.figures.lmi_margin, lambda - 1e-14) << c.source;
  }
}

TEST(HypothesisLmi, RefutedWhenYIsScaledDownUntilItFails) {
  // Y scaled by s with everything derived restated (X, Gamma = 2 alpha X^T M_star X, ...): the LMI is
  // tight at design, so a small s < 1 breaks it for every zeta >= the true supremum.
  Certificate c = Wg2Certificates().back().certificate;
  c.Y *= 1.0 - 1e-3;
  RestateDerivedFields(BuiltinWg2Model(), &c);
  const HypothesisResult& h = VerifyHypothesis(c, "lmi");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_NE(h.reason.find("fails for every zeta"), std::string::npos) << h.reason;
  EXPECT_LT(h.margin, 0.0);
}

TEST(HypothesisLmi, RefutedWhenTheStatedSmallestEigenvalueIsTooLarge) {
  Certificate c = Wg2Certificates().back().certificate;
  c.lmi_min_eigenvalue = 10.0 * std::fabs(LambdaMin(Lmi(c, c.zeta_upper))) + 1e-6;
  const HypothesisResult& h = VerifyHypothesis(c, "lmi");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_NE(h.reason.find("lmi_min_eigenvalue"), std::string::npos) << h.reason;
}

}  // namespace
}  // namespace wg2::testing
