// Hypothesis "model": the certificate's model.sha256 is the SHA-256 of the model it is checked with.
#include <gtest/gtest.h>

#include "observer/io/builtin_models.h"
#include "observer/io/model_hash.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

TEST(HypothesisModel, HoldsForTheWg2Certificates) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    EXPECT_GT(Result(ExpectProven(c, "model"), "model").margin, 0.0);
  }
}

TEST(HypothesisModel, TheExampleFileIsTheModelDesignedFor) {
  // The same model read from examples/wg2/wg2.yaml (comments, pi/2 spellings) has the same hash.
  const RobotModel file = LoadModelOrBuiltin(std::string(WG2_SOURCE_DIR) + "/examples/wg2/wg2.yaml");
  const VerifyReport report = Verify(file, Wg2Certificates().back().certificate);
  EXPECT_EQ(Result(report, "model").status, HypothesisStatus::kProven);
}

TEST(HypothesisModel, RefutedForAModelChangedAfterDesign) {
  RobotModel changed = BuiltinWg2Model();
  changed.joints[0].dh.d = 0.1;  // d1: moves the chain along the PS axis, the dynamics do not change
  const Certificate c = Wg2Certificates().back().certificate;
  const VerifyReport report = Verify(changed, c);
  const HypothesisResult& h = Result(report, "model");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted);
  EXPECT_NE(h.reason.find(c.model_sha256), std::string::npos) << h.reason;
  EXPECT_NE(h.reason.find(ModelSha256(changed)), std::string::npos) << h.reason;
  EXPECT_LT(h.margin, 0.0);
}

}  // namespace
}  // namespace wg2::testing
