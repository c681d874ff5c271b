// Designs for a 3-DOF arm with published parameters, end to end in both forms (docs/design.md
// section 3b): the first three joints of the PUMA 560 example (examples/puma560/puma560.yaml: links,
// armature and limits as published there; the wrist dropped), its M depending on two coordinates;
// and the textbook planar two-link arm, on which the card's relaxation is loose. Each design goes
// through the gate every driver runs, so a certificate here is one the observer runs; the gate's
// proofs are verify's, independent of design/. Release only (NOT_SANITIZED): a 3-DOF design and
// its gate take about 4 s in Release (2 cores), the planar arm's three 0.7 s together.
#include <algorithm>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "design/gated_design.h"
#include "design/interval_linalg.h"
#include "tests/testing/test_certificates.h"
#include "tests/testing/test_models.h"

namespace wg2::testing {
namespace arm_design {

constexpr double kInf = std::numeric_limits<double>::infinity();

// lambda_min of the pencil (A, B), B positive definite.
double PencilMin(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (a + a.transpose()),
                                                                       0.5 * (b + b.transpose()),
                                                                       Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

GatedDesign Design(DesignForm form, double cap_margin = 0.0) {
  DesignOptions options;
  options.form = form;
  options.cap_margin = cap_margin;
  options.time_budget_seconds = 60.0;
  VerifyOptions verify;
  verify.time_budget_seconds = 60.0;
  return DesignAndGate(Puma560ArmExample(), options, verify);
}

// The card form: accepted, with a stated L range that verify's enclosure fits in (the design once
// sampled it on a grid and missed the minimum by 2e-5: the gate refused the certificate).
TEST(ArmDesign, CardFormOfThePumaArmIsAcceptedByTheGate) {
  const GatedDesign d = Design(DesignForm::kCard);
  ASSERT_EQ(d.result.status, DesignStatus::kCertified) << d.result.message;
  ASSERT_TRUE(d.accepted()) << d.gate.Message();
  const Certificate& c = d.result.certificate;
  EXPECT_EQ(c.form, "card");
  EXPECT_GT(c.alpha, 0.0);
  EXPECT_LE(c.L_eigenvalue_min, d.gate.report->figures.L_min_lower * (1.0 + kLRangeTolerance));
  EXPECT_LE(c.L_eigenvalue_max, 20.0 * (1.0 + kLRangeTolerance));
}

// The direct form: accepted, hypothesis direct in the place of lmi, and a rate at least the card's
// relaxation gives (the design maximizes the direct condition itself).
TEST(ArmDesign, DirectFormOfThePumaArmIsAcceptedAndAtLeastTheCardsRelaxation) {
  const GatedDesign d = Design(DesignForm::kDirect);
  ASSERT_EQ(d.result.status, DesignStatus::kCertified) << d.result.message;
  ASSERT_TRUE(d.accepted()) << d.gate.Message();
  const Certificate& c = d.result.certificate;
  EXPECT_EQ(c.form, "direct");
  EXPECT_NE(d.gate.report->Find("direct"), nullptr);
  EXPECT_EQ(d.gate.report->Find("lmi"), nullptr);
  EXPECT_GE(d.gate.report->figures.alpha_direct, c.alpha * (1.0 - 1e-3));
  // The card's relaxation 2Y - zeta I - 2 alpha M_* >= 0 for these bounds: 8.85 1/s (measured).
  EXPECT_GT(c.alpha, 10.0);

  // With a designed cap margin of 10%: Y is below 0.9 W M(q_s) W at every sample of the SDP (the
  // bandwidth it uses there is 10% below the cap), the true cap is proven on the q-box with a
  // margin, and alpha pays at most about as much.
  const GatedDesign m = Design(DesignForm::kDirect, 0.1);
  ASSERT_EQ(m.result.status, DesignStatus::kCertified) << m.result.message;
  ASSERT_TRUE(m.accepted()) << m.gate.Message();
  const Eigen::MatrixXd& Y = m.result.certification.Y;
  const double y_scale = 20.0 * LambdaMax(m.result.bounds.M_star);
  ASSERT_FALSE(m.result.sdp.samples.empty());
  double closest = -kInf;  // max over the samples of lambda_max(Y - 0.8 W M W)
  for (const Eigen::VectorXd& q : m.result.sdp.samples) {
    const Eigen::MatrixXd M = MassMatrix(Puma560ArmExample(), q);
    EXPECT_LT(LambdaMax(Y - 0.9 * 20.0 * M), 1e-6 * y_scale);
    closest = std::max(closest, LambdaMax(Y - 0.8 * 20.0 * M));
  }
  EXPECT_GT(closest, 0.0);  // and not far below it: the SDP uses the room
  // The last cut search proved the cap for the SDP's Y, which the certification took as it is.
  EXPECT_EQ(m.result.certification.backoff, 0.0);
  EXPECT_GT(m.result.certification.cap_margin, 0.0);
  EXPECT_LE(m.result.certificate.L_eigenvalue_max, 20.0);
  EXPECT_NEAR(m.result.certificate.L_eigenvalue_min, 0.95 * m.result.certification.L_attained_min,
              1e-12 * m.result.certification.L_attained_min);
  // 10% of room above (verify's proof of the maximum is the costly one), inside the uniform cap.
  EXPECT_NEAR(m.result.certificate.L_eigenvalue_max,
              std::min(1.1 * m.result.certification.L_attained_max, 20.0),
              1e-12 * m.result.certification.L_attained_max);
  EXPECT_LT(m.result.certificate.alpha, c.alpha);
  EXPECT_GT(m.result.certificate.alpha, 0.8 * c.alpha);
  // The last round proved the decay condition at 0.9 times the samples' rate (the smallest of
  // lambda_min(2Y - dM/dt(q_s, v), 2M(q_s)) over the samples and velocity vertices, here from the
  // test's own dynamics), and the certification started from that proof.
  const DecayProof& proof = m.result.sdp.decay_proof;
  double sampled = kInf;
  const Eigen::VectorXd dq_max = Eigen::Map<const Eigen::VectorXd>(m.result.certificate.dq_max.data(), 3);
  for (const Eigen::VectorXd& q : m.result.sdp.samples) {
    for (int vertex = 0; vertex < 8; ++vertex) {
      Eigen::VectorXd v = dq_max;
      for (int i = 0; i < 3; ++i) v(i) *= (vertex >> i & 1) ? 1.0 : -1.0;
      sampled = std::min(sampled, PencilMin(2.0 * Y - MassMatrixDot(Puma560ArmExample(), q, v),
                                            2.0 * MassMatrix(Puma560ArmExample(), q)));
    }
  }
  EXPECT_NEAR(proof.alpha, 0.9 * sampled, 1e-9 * sampled);
  EXPECT_GT(proof.margin, 0.0);
  EXPECT_GT(proof.boxes, 0);
  EXPECT_TRUE(m.result.certification.decay_proof_taken);
  EXPECT_GE(m.result.certification.alpha, proof.alpha);
  EXPECT_LE(m.result.certification.alpha, sampled);
}

// The planar two-link arm at omega_max 40 rad/s: its dM/dt = -m2 l1 lc2 sin(q2) dq2 [[2, 1], [1, 0]]
// has no (2, 2) entry, so the card's zeta I charges the light distal joint with the proximal
// joint's dM/dt, and verify proves twice the card relaxation's rate for the card's own gains
// (measured 6.74 against 3.29 1/s). The summary says so and names --form direct, whose design then
// beats the card's relaxation. At 100 rad/s the card is within 1.5 times of it and says nothing.
TEST(ArmDesign, LooseCardRelaxationIsNamedAndTheDirectFormBeatsIt) {
  auto design = [](DesignForm form, double omega) {
    DesignOptions options;
    options.form = form;
    options.omega_max = {omega};
    return DesignAndGate(PlanarTwoLinkArm(), options, VerifyOptions{});
  };
  const GatedDesign card = design(DesignForm::kCard, 40.0);
  ASSERT_EQ(card.result.status, DesignStatus::kCertified) << card.result.message;
  ASSERT_TRUE(card.accepted()) << card.gate.Message();
  ASSERT_TRUE(card.result.figures_from_verify);
  const double relaxation = card.result.certification.alpha;
  EXPECT_GT(card.result.certificate.alpha, 1.5 * relaxation);
  const std::string summary = DesignSummary(card.result);
  EXPECT_NE(summary.find("relaxation (zeta I for dM/dt, M_* for M(q)) is loose for this arm"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("--form direct"), std::string::npos) << summary;

  const GatedDesign direct = design(DesignForm::kDirect, 40.0);
  ASSERT_EQ(direct.result.status, DesignStatus::kCertified) << direct.result.message;
  ASSERT_TRUE(direct.accepted()) << direct.gate.Message();
  EXPECT_GT(direct.result.certificate.alpha, 1.5 * relaxation);
  // ... and beats what verify proves for the card's gains (measured 8.04 against 6.74 1/s).
  EXPECT_GT(direct.result.certificate.alpha, card.result.certificate.alpha);

  // Restated by verify too, but by less than 1.5 times (measured 1.23): no note.
  const GatedDesign fast = design(DesignForm::kCard, 100.0);
  ASSERT_EQ(fast.result.status, DesignStatus::kCertified) << fast.result.message;
  ASSERT_TRUE(fast.accepted()) << fast.gate.Message();
  ASSERT_TRUE(fast.result.figures_from_verify);
  EXPECT_GT(fast.result.certificate.alpha, fast.result.certification.alpha);
  EXPECT_LT(fast.result.certificate.alpha, 1.5 * fast.result.certification.alpha);
  EXPECT_EQ(DesignSummary(fast.result).find("is loose for this arm"), std::string::npos);
}

}  // namespace arm_design
}  // namespace wg2::testing
