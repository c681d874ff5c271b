// Mutations of a good WG2 certificate, each a single wrong fact: verify must refute exactly the one
// hypothesis about that fact and name it (issue 4). A mutation keeps the rest of the certificate
// consistent with the change, as a designer who made that one mistake would leave it: scaling Y
// restates X = Y^-1, Gamma = 2 alpha X^T M_star X and the figures derived from Y (otherwise the
// inconsistency between X and Y would be the first thing refuted); enlarging the workspace restates
// the workspace bounds (zeta, M_star, m_min) for the new box but keeps the gains.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>

#include <Eigen/LU>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

struct Mutated {
  RobotModel model;
  Certificate certificate;
};

struct Mutation {
  std::string name;
  std::string breaks;            // the one hypothesis that must fail
  bool has_counterexample;       // a failing state is expected
  std::function<Mutated(const Certificate&, const VerifyReport&)> apply;
};

// The largest eigenvalue of L(q) = Y M(q)^-1 relative to the cap: lambda_max(Y, W M W).
double CapRatio(const Certificate& c, const Eigen::VectorXd& q) {
  Eigen::VectorXd w(c.dof());
  for (int i = 0; i < c.dof(); ++i) w(i) = std::sqrt(c.omega_max[i]);
  const Eigen::MatrixXd wmw = w.asDiagonal() * MassMatrix(BuiltinWg2Model(), q) * w.asDiagonal();
  return 1.0 / GeneralizedLambdaMin(wmw, c.Y);
}

std::vector<Mutation> Mutations() {
  const RobotModel& wg2 = BuiltinWg2Model();
  return {
      {"X singular", "x_invertible", false,
       [&](const Certificate& good, const VerifyReport&) {
         Mutated m{wg2, good};
         m.certificate.X.col(1) = 2.0 * m.certificate.X.col(0);
         return m;
       }},
      {"Y scaled down until the LMI fails", "lmi", false,
       [&](const Certificate& good, const VerifyReport& baseline) {
         // The first s = 1 - 10^-k (k = 8, 7, ...) at which the LMI with verify's zeta has a clearly
         // negative eigenvalue.
         Mutated m{wg2, good};
         for (int k = 8; k >= 1; --k) {
           m.certificate = good;
           m.certificate.Y *= 1.0 - std::pow(10.0, -k);
           RestateDerivedFields(wg2, &m.certificate);
           if (LambdaMin(Lmi(m.certificate, baseline.zeta_upper)) < -1e-12) break;
         }
         return m;
       }},
      {"zeta field lowered below the truth", "zeta", true,
       [&](const Certificate& good, const VerifyReport& baseline) {
         Mutated m{wg2, good};
         m.certificate.zeta_upper = 0.99 * baseline.figures.zeta_lower;
         m.certificate.zeta_lower = std::min(good.zeta_lower, 0.98 * baseline.figures.zeta_lower);
         return m;
       }},
      {"workspace enlarged beyond what the gains cover", "bandwidth", true,
       [&](const Certificate& good, const VerifyReport&) {
         // Extend q2 downwards to just past where the gains' bandwidth cap first fails, and
         // restate the workspace bounds for the new box (the gains are not redesigned). For WG2
         // the cap fails below q2 ~ -1.50, while |dM/dt| stays below its old supremum (reached at
         // q2 = pi/3) down to q2 ~ -1.52: there only the gains' cap is wrong.
         Mutated m{wg2, good};
         Eigen::VectorXd q = QCentre(good);
         for (q(1) = good.q_min[1]; q(1) > good.q_min[1] - 1.5; q(1) -= 0.002) {
           if (CapRatio(good, q) > 1.0 + 1e-6) break;
         }
         m.certificate.q_min[1] = q(1) - 0.004;
         RestateWorkspaceBounds(wg2, &m.certificate);
         EXPECT_LE(m.certificate.zeta_lower, good.zeta_upper) << "the premise: zeta does not grow";
         return m;
       }},
      {"omega_max claim false", "bandwidth", true,
       [&](const Certificate& good, const VerifyReport& baseline) {
         Mutated m{wg2, good};
         m.certificate.omega_max.assign(2, 0.999 * baseline.figures.L_max_attained);
         return m;
       }},
      {"alpha claim too good", "alpha", true,
       [&](const Certificate& good, const VerifyReport& baseline) {
         Mutated m{wg2, good};
         m.certificate.alpha = 1.01 * baseline.figures.alpha_direct_attained;
         return m;
       }},
      {"model file changed after design", "model", false,
       [&](const Certificate& good, const VerifyReport&) {
         // d1 shifts the chain along the PS axis (docs/conventions.md section 1): the dynamics, and so every other
         // hypothesis, are unchanged; only the model's identity differs.
         Mutated m{wg2, good};
         m.model.joints[0].dh.d += 0.02;
         return m;
       }},
      {"rate changed so the discrete observer is unstable", "discrete", true,
       [&](const Certificate& good, const VerifyReport&) {
         Mutated m{wg2, good};
         m.certificate.rate_hz = 10.0;
         return m;
       }},
  };
}

// A direct-form certificate (docs/design.md) built in test code: proven with hypothesis direct in
// the place of lmi; a Gamma above 2 alpha X^T M X breaks exactly direct, a rate above the one the
// gains reach exactly alpha.
class DirectFormMutation : public ::testing::Test {
 protected:
  static const Certificate& Good() {
    static const Certificate good = DirectFormOf(BuiltinWg2Model(), BuildTestCertificate(BuiltinWg2Model()));
    return good;
  }
};

TEST_F(DirectFormMutation, TheGoodCertificateIsProvenWithoutTheCardsLmi) {
  const VerifyReport report = Verify(BuiltinWg2Model(), Good());
  EXPECT_TRUE(report.AllProven()) << report.Summary();
  EXPECT_NE(report.Find("direct"), nullptr);
  EXPECT_EQ(report.Find("lmi"), nullptr);
  EXPECT_GE(report.figures.alpha_direct, Good().alpha);
  // Gamma = 2 alpha X^T M_lo X with M_lo = 0.99 m_min I: decided by Weyl from mass_bounds' m_min.
  EXPECT_NE(Result(report, "direct").reason.find("Weyl"), std::string::npos) << Result(report, "direct").reason;
}

TEST_F(DirectFormMutation, GammaAboveTwoAlphaXtMXBreaksExactlyDirect) {
  // alpha 5% below what the gains reach, so that eq 8 keeps room (Y + Y^T - dM/dt >= 2.1 alpha M)
  // when Gamma = 2 alpha M_lo X^T X has M_lo = 1.03 * 0.99 m_min: above lambda_min(M) where it is
  // smallest, which only hypothesis direct is about.
  Certificate bad = DirectFormOf(BuiltinWg2Model(), BuildTestCertificate(BuiltinWg2Model()), 0.05);
  ASSERT_TRUE(Verify(BuiltinWg2Model(), bad).AllProven());
  bad.Gamma *= 1.03;
  bad.Gamma_inv = bad.Gamma.inverse();
  bad.Gamma_inv = 0.5 * (bad.Gamma_inv + bad.Gamma_inv.transpose());
  const VerifyReport report = Verify(BuiltinWg2Model(), bad);
  EXPECT_EQ(NotProven(report), std::set<std::string>{"direct"}) << report.Summary();
  const HypothesisResult h = Result(report, "direct");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_GT(h.counterexample_q.size(), 0) << h.reason;
  EXPECT_TRUE(InBox(bad, h.counterexample_q, Eigen::VectorXd::Zero(bad.dof())));
}

TEST_F(DirectFormMutation, AlphaAboveWhatTheGainsReachBreaksExactlyAlpha) {
  const VerifyReport baseline = Verify(BuiltinWg2Model(), Good());
  Certificate bad = Good();
  bad.alpha = 1.01 * baseline.figures.alpha_direct_attained;
  const VerifyReport report = Verify(BuiltinWg2Model(), bad);
  EXPECT_EQ(NotProven(report), std::set<std::string>{"alpha"}) << report.Summary();
  EXPECT_EQ(Result(report, "alpha").status, HypothesisStatus::kRefuted);
}

TEST_F(DirectFormMutation, YScaledDownBreaksExactlyAlpha) {
  // Y and X = Y^-1 scaled as a designer would, with the stated eig(Y M^-1) range scaled with them:
  // 2% less Y lowers the rate Y + Y^T - dM/dt >= 2 alpha M(q) reaches below the claimed alpha (0.1%
  // below the old one), while Gamma <= 2 alpha X^T M X and eq 8 only gain room.
  Certificate bad = Good();
  const double s = 0.98;
  bad.Y *= s;
  bad.X = bad.Y.inverse();
  bad.L_eigenvalue_min *= s;
  bad.L_eigenvalue_max *= s;
  const VerifyReport report = Verify(BuiltinWg2Model(), bad);
  EXPECT_EQ(NotProven(report), std::set<std::string>{"alpha"}) << report.Summary();
  const HypothesisResult h = Result(report, "alpha");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_LT(report.figures.alpha_direct_attained, bad.alpha);
}

TEST_F(DirectFormMutation, WorkspaceEnlargedBeyondWhatTheGainsCoverBreaksExactlyBandwidth) {
  // As for the card form (Mutations below): q2 extended to just past where the bandwidth cap first
  // fails, the workspace bounds restated for the new box, the gains unchanged.
  const Certificate& good = Good();
  Certificate bad = good;
  Eigen::VectorXd q = QCentre(good);
  for (q(1) = good.q_min[1]; q(1) > good.q_min[1] - 1.5; q(1) -= 0.002) {
    if (CapRatio(good, q) > 1.0 + 1e-6) break;
  }
  bad.q_min[1] = q(1) - 0.004;
  RestateWorkspaceBounds(BuiltinWg2Model(), &bad);
  const VerifyReport report = Verify(BuiltinWg2Model(), bad);
  EXPECT_EQ(NotProven(report), std::set<std::string>{"bandwidth"}) << report.Summary();
  const HypothesisResult h = Result(report, "bandwidth");
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_TRUE(InBox(bad, h.counterexample_q, Eigen::VectorXd::Zero(bad.dof())));
  EXPECT_LT(h.counterexample_q(1), good.q_min[1]);
}

class MutationTest : public ::testing::TestWithParam<int> {};

TEST_P(MutationTest, BreaksExactlyTheHypothesisAboutTheWrongFact) {
  const Mutation mutation = Mutations()[GetParam()];
  for (const NamedCertificate& good : Wg2Certificates()) {
    SCOPED_TRACE(good.source + ", mutation: " + mutation.name);
    const VerifyReport baseline = Verify(BuiltinWg2Model(), good.certificate);
    ASSERT_TRUE(baseline.AllProven()) << baseline.Summary();
    const Mutated m = mutation.apply(good.certificate, baseline);
    const VerifyReport report = Verify(m.model, m.certificate);
    EXPECT_EQ(NotProven(report), std::set<std::string>{mutation.breaks}) << report.Summary();
    const HypothesisResult h = Result(report, mutation.breaks);
    EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
    EXPECT_LT(h.margin, 0.0);
    EXPECT_FALSE(h.reason.empty());
    if (mutation.has_counterexample) {
      ASSERT_GT(h.counterexample_q.size(), 0) << h.reason;
      EXPECT_TRUE(InBox(m.certificate, h.counterexample_q, h.counterexample_dq));
    }
    if (mutation.breaks == "bandwidth" && m.certificate.q_min[1] < good.certificate.q_min[1]) {
      // The state the gains do not cover lies in the added part of the workspace.
      EXPECT_LT(h.counterexample_q(1), good.certificate.q_min[1]);
      EXPECT_GT(CapRatio(m.certificate, h.counterexample_q), 1.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Wg2, MutationTest, ::testing::Range(0, 8),
                         [](const ::testing::TestParamInfo<int>& info) {
                           std::string name = Mutations()[info.param].name;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace wg2::testing
