// The PUMA 560 example (6 joints with armature, its documented workspace) designed in the direct
// form and gated, as `wg2-design-gains --model examples/puma560/puma560.yaml --form direct
// --cap-margin 0.1 --tol 0.01` does (issue 16): certified, accepted by the gate (verify's proof of
// every hypothesis), its bounds within 1% of what is attained, verify's figures inside its claims,
// and a rate the card form cannot reach. About 55 s on 2 threads in Release (docs/design.md 3c), so
// NOT_SANITIZED; tests/verify/puma560_certificate_test.cc checks a stored certificate of this
// design against KDL and its mutations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "design/gated_design.h"
#include "design/interval_linalg.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kRatio = 1.01;  // the target: certified / attained
constexpr int kThreads = 2;
// Bounds on the run, not its expected time (design about 32 s, the gate's verifications 48 s).
constexpr double kDesignBudgetSeconds = 150.0;
constexpr double kVerifyBudgetSeconds = 150.0;

TEST(Puma560Design, DirectFormIsCertifiedAcceptedAndBeyondTheCardForm) {
  const RobotModel puma = testing::Puma560Example();
  DesignOptions options;
  options.form = DesignForm::kDirect;
  options.cap_margin = 0.1;
  options.tol = 0.01;
  options.threads = kThreads;
  options.time_budget_seconds = kDesignBudgetSeconds;
  VerifyOptions verify;
  verify.threads = kThreads;
  verify.time_budget_seconds = kVerifyBudgetSeconds;
  const GatedDesign d = DesignAndGate(puma, options, verify);
  ASSERT_EQ(d.result.status, DesignStatus::kCertified) << d.result.message;
  ASSERT_TRUE(d.accepted()) << d.gate.Message();
  const DesignResult& r = d.result;
  const Certificate& c = r.certificate;
  const VerifyReport& report = *d.gate.report;
  std::printf("[ puma560 ] design %.1f s (bounds %.1f, SDP %.1f in %d rounds, certification %.1f); alpha %.6g "
              "(design %.6g, verify %.6g); eig(L) in [%.6g, %.6g]; verify %.1f s, %d cells\n",
              r.seconds_total, r.seconds_bounds, r.seconds_sdp, r.sdp.cut_rounds, r.seconds_certification, c.alpha,
              r.certification.alpha, report.figures.alpha_direct, c.L_eigenvalue_min, c.L_eigenvalue_max,
              report.seconds, report.figures.cells);
  EXPECT_EQ(c.form, "direct");
  EXPECT_NE(report.Find("direct"), nullptr);
  EXPECT_EQ(report.Find("lmi"), nullptr);

  // The bounds within 1% of what a state attains (M_* through lambda_max, where it enters).
  const WorkspaceBounds& b = r.bounds;
  EXPECT_LE(b.zeta.upper, kRatio * b.zeta.lower);
  EXPECT_LE(b.lambda_min_M.upper, kRatio * b.m_min);
  EXPECT_GT(b.m_min, 0.0);
  EXPECT_LE(LambdaMax(b.M_centre) + b.rho.upper, kRatio * (LambdaMax(b.M_centre) + b.rho.lower));

  // Verify's figures inside the claims it proved.
  const VerifyFigures& f = report.figures;
  EXPECT_GE(f.alpha_direct, c.alpha);
  EXPECT_LE(report.zeta_upper, c.zeta_upper);
  EXPECT_LE(c.zeta_lower, report.zeta_upper);
  EXPECT_GE(f.m_lower, c.m_min);
  EXPECT_GE(f.L_min_lower, c.L_eigenvalue_min * (1.0 - kLRangeTolerance));
  EXPECT_LE(f.L_max_upper, c.L_eigenvalue_max * (1.0 + kLRangeTolerance));
  EXPECT_LE(f.L_max_upper, 20.0 * (1.0 + kLRangeTolerance));
  EXPECT_LE(f.ultimate_bound_per_kappa, c.ultimate_bound_per_kappa);
  EXPECT_GE(f.discrete_alpha, (1.0 - kDiscretizationTolerance) * std::min(c.alpha, f.alpha_direct));
  // The stated rate is verify's, restated until its figure settles (gated_design.h): within
  // kRestatementGain of what the last verification proved, and above the design's own. A single
  // restatement stated 7.45 where this proves 7.87.
  EXPECT_TRUE(r.figures_from_verify);
  EXPECT_GT(c.alpha, r.certification.alpha);
  EXPECT_LE((1.0 - kRestatedMargin) * f.alpha_direct, (1.0 + kRestatementGain) * c.alpha);

  // The card form's rate for these bounds and caps is at most its SDP's optimum on the first round's
  // samples (a certified card Y satisfies every sampled constraint, and more samples only lower it);
  // the direct form's certified rate is several times that.
  DesignOptions card = options;
  card.form = DesignForm::kCard;
  card.cap_margin = 0.0;
  card.max_cut_rounds = 1;
  const GainSdpResult card_sdp = SolveGainSdp(puma, b, r.omega, card);
  ASSERT_TRUE(card_sdp.rate.stage1.ok) << card_sdp.message;
  std::printf("[ puma560 ] the card form's sampled optimum %.6g 1/s against the direct form's certified %.6g\n",
              card_sdp.rate.alpha_star, r.certification.alpha);
  EXPECT_GT(r.certification.alpha, 3.0 * card_sdp.rate.alpha_star);
}

}  // namespace
}  // namespace wg2
