// Hypothesis "gamma": the certificate's Gamma is symmetric positive definite and Gamma_inv is its
// inverse to rounding (they are the theorem's Gamma, used as stated by eq 8 and the LMI).
#include <gtest/gtest.h>

#include "observer/io/builtin_models.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

TEST(HypothesisGamma, HoldsWithLambdaMinAsMargin) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const double margin = Result(ExpectProven(c, "gamma"), "gamma").margin;
    const double lambda = LambdaMin(c.certificate.Gamma);
    EXPECT_LE(margin, lambda);
    EXPECT_GE(margin, lambda * (1.0 - 1e-9));
  }
}

TEST(HypothesisGamma, RefutedWhenGammaInvIsNotTheInverse) {
  Certificate c = Wg2Certificates().back().certificate;
  c.Gamma_inv *= 1.001;
  EXPECT_EQ(VerifyHypothesis(c, "gamma").status, HypothesisStatus::kRefuted);
}

TEST(HypothesisGamma, RefutedWhenGammaIsNotSymmetric) {
  Certificate c = Wg2Certificates().back().certificate;
  c.Gamma(0, 1) += 1e-6 * c.Gamma.cwiseAbs().maxCoeff();
  const HypothesisResult& h = VerifyHypothesis(c, "gamma");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted);
  EXPECT_NE(h.reason.find("symmetric"), std::string::npos) << h.reason;
}

TEST(HypothesisGamma, RefutedWhenGammaIsNotPositiveDefinite) {
  Certificate c = Wg2Certificates().back().certificate;
  c.Gamma = -c.Gamma;
  c.Gamma_inv = -c.Gamma_inv;
  const HypothesisResult& h = VerifyHypothesis(c, "gamma");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted);
  EXPECT_NE(h.reason.find("positive definite"), std::string::npos) << h.reason;
}

}  // namespace
}  // namespace wg2::testing
