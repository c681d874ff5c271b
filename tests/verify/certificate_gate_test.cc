// The certificate gate (verify/certificate_gate.h): a certificate the design makes and the
// verification proves configures an observer; one for another model, or one that fails a hypothesis,
// never does, and the refusal names the reason.
#include "verify/certificate_gate.h"

#include <gtest/gtest.h>

#include <string>

#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "observer/ndo.h"
#include "tests/testing/test_certificates.h"
#include "tests/testing/test_models.h"
#include "verify/report_json.h"
#include "verify/verify_certificate.h"
#include "verify/workspace_tree.h"

namespace wg2 {
namespace {

constexpr double kOmegaMax = 20.0;

bool Mentions(const GateResult& gate, const std::string& word) {
  for (const std::string& reason : gate.reasons) {
    if (reason.find(word) != std::string::npos) return true;
  }
  return false;
}

// The designed certificate with Y tripled (and X its inverse, so that the certificate stays
// consistent): eig(L) up to 60 rad/s against its omega_max of 20.
Certificate WithTripledGains() {
  Certificate cert = testing::DesignedWg2Certificate();
  cert.Y *= 3.0;
  cert.X = cert.Y.inverse();
  return cert;
}

TEST(CertificateGate, AcceptsTheDesignedCertificateAndConfiguresAnObserver) {
  const RobotModel& model = BuiltinWg2Model();
  const GateResult gate = GateCertificate(model, testing::DesignedWg2Certificate());
  ASSERT_TRUE(gate.accepted()) << gate.Message();
  EXPECT_TRUE(gate.reasons.empty());
  ASSERT_TRUE(gate.report.has_value());
  EXPECT_TRUE(gate.report->AllProven());
  EXPECT_EQ(gate.Message(), "accepted");
  Ndo2 ndo(*gate.gains);
  EXPECT_DOUBLE_EQ(ndo.time_step(), 1e-3);
  EXPECT_TRUE(gate.gains->Y() == testing::DesignedWg2Certificate().Y);
}

// The report without its time, as JSON (every figure to the bit): what a verification proves.
std::string ReportWithoutSeconds(const VerifyReport& report) {
  VerifyReport timeless = report;
  timeless.seconds = 0.0;
  return VerifyReportToJson(timeless);
}

// Verifications in a session share verify's workspace tree, and each reports what it would alone
// (hypotheses, reasons, figures and the cells it reached), whatever the session verified before: a
// certificate with other gains on the same workspace (its cells are reused), or one on another
// q-box (the tree is replaced).
// The same on `model` for `cert` (whose last joint's range is halved for "another q-box"); a cell's
// place in the order cells were reached, not its index in the shared tree, breaks a search's ties.
void ExpectSessionReportsAsAlone(const RobotModel& model, const Certificate& cert) {
  Certificate slower = cert;  // a smaller rate claimed: other thresholds, the same tree
  slower.alpha *= 0.5;
  Certificate smaller = cert;  // another q-box
  const int last = cert.dof() - 1;
  smaller.q_max[last] = 0.5 * (cert.q_min[last] + cert.q_max[last]);
  const std::string alone = ReportWithoutSeconds(VerifyCertificate(model, cert));
  const std::string slower_alone = ReportWithoutSeconds(VerifyCertificate(model, slower));
  const std::string smaller_alone = ReportWithoutSeconds(VerifyCertificate(model, smaller));
  ASSERT_NE(alone, slower_alone) << model.name << ": the premise, the two claims are verified differently";

  VerifySession session;
  EXPECT_EQ(ReportWithoutSeconds(VerifyCertificate(model, slower, {}, &session)), slower_alone) << model.name;
  EXPECT_EQ(ReportWithoutSeconds(VerifyCertificate(model, cert, {}, &session)), alone) << model.name;
  EXPECT_EQ(ReportWithoutSeconds(VerifyCertificate(model, smaller, {}, &session)), smaller_alone) << model.name;
  EXPECT_EQ(ReportWithoutSeconds(VerifyCertificate(model, cert, {}, &session)), alone) << model.name;
  // Once more: its searches are of the same objectives on the same tree, so every cell bound is one
  // computed before (WorkspaceTree::BoundsFor), and the report is still what it is alone.
  verify::WorkspaceTree& tree =
      session.TreeFor(model, Eigen::Map<const Eigen::VectorXd>(cert.q_min.data(), cert.dof()),
                      Eigen::Map<const Eigen::VectorXd>(cert.q_max.data(), cert.dof()));
  const long long computed = tree.cell_bounds_computed();
  ASSERT_GT(computed, 0) << model.name;
  EXPECT_EQ(ReportWithoutSeconds(VerifyCertificate(model, cert, {}, &session)), alone) << model.name;
  EXPECT_EQ(tree.cell_bounds_computed(), computed) << model.name;
}

TEST(CertificateGate, ASessionReportsWhatEachVerificationWouldAlone) {
  const RobotModel& model = BuiltinWg2Model();
  const Certificate designed = testing::DesignedWg2Certificate();
  ExpectSessionReportsAsAlone(model, designed);
  VerifySession session;
  Certificate slower = designed;
  slower.alpha *= 0.5;
  ASSERT_TRUE(GateCertificate(model, slower, {}, &session).report.has_value());
  const GateResult gate = GateCertificate(model, designed, {}, &session);
  ASSERT_TRUE(gate.accepted()) << gate.Message();
  EXPECT_EQ(ReportWithoutSeconds(*gate.report), ReportWithoutSeconds(VerifyCertificate(model, designed)));
  // Three joints, two of them split: ties between cells reach the batch boundary.
  testing::TestCertificateOptions options;
  options.grid = 41;
  const RobotModel arm = testing::Puma560ArmExample();
  ExpectSessionReportsAsAlone(arm, testing::BuildTestCertificate(arm, options));
}

TEST(CertificateGate, RefusesACertificateForAnotherModel) {
  RobotModel other = BuiltinWg2Model();
  other.joints[1].link.mass *= 1.1;  // the same robot with a heavier hand link
  const GateResult gate = GateCertificate(other, testing::DesignedWg2Certificate());
  EXPECT_FALSE(gate.accepted());
  EXPECT_FALSE(gate.gains.has_value());
  EXPECT_TRUE(Mentions(gate, "sha256")) << gate.Message();
  EXPECT_FALSE(gate.report.has_value());  // refused before verification
}

TEST(CertificateGate, RefusesACertificateWithOtherJointCount) {
  Certificate cert = testing::DesignedWg2Certificate();
  cert.q_min.push_back(0.0);
  const GateResult gate = GateCertificate(BuiltinWg2Model(), cert);
  EXPECT_FALSE(gate.accepted());
  EXPECT_TRUE(Mentions(gate, "joints")) << gate.Message();
}

TEST(CertificateGate, RefusesGainsBeyondTheBandwidthCapWithTheHypothesisName) {
  const GateResult gate = GateCertificate(BuiltinWg2Model(), WithTripledGains());
  EXPECT_FALSE(gate.accepted());
  EXPECT_FALSE(gate.gains.has_value());
  EXPECT_TRUE(Mentions(gate, "'bandwidth'")) << gate.Message();
  ASSERT_TRUE(gate.report.has_value());
  EXPECT_FALSE(gate.report->AllProven());
}

TEST(CertificateGate, RefusesAnInconsistentCertificate) {
  // X no longer Y^-1.
  Certificate cert = testing::DesignedWg2Certificate();
  cert.X(0, 0) *= 1.01;
  const GateResult gate = GateCertificate(BuiltinWg2Model(), cert);
  EXPECT_FALSE(gate.accepted());
  EXPECT_TRUE(Mentions(gate, "x_invertible")) << gate.Message();
}

TEST(CertificateGate, RequireThrowsAnInputErrorNamingTheFile) {
  try {
    RequireCertifiedGains(BuiltinWg2Model(), WithTripledGains(), "gains.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gains.json");
    EXPECT_EQ(e.field(), "certificate");
    EXPECT_NE(std::string(e.what()).find("bandwidth"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wg2
