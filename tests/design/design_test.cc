// The certified design on WG2 (design/gain_design.h): alpha never above what the constraints allow
// and within 3% of the stage-1 optimum on a dense q grid (csdp); the constraints and the card's LMI
// hold at random states; eig(L(q)) spans nearly [0.9, 1] omega_max; a perturbed Y that breaks the
// LMI is caught; per-joint caps and the paper objective certify.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "design/gain_design.h"
#include "design/workspace_bounds.h"
#include "observer/format.h"
#include "observer/io/certificate_json.h"
#include "observer/math/dense_eigen.h"
#include "observer/math/mass_matrix_eval.h"
#include "tests/design/csdp_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kOmega = 20.0;
constexpr int kDenseGrid = 201;
constexpr int kRandomChecks = 10000;

double MinEig(const Eigen::MatrixXd& a) {
  SymmetricEigenSolver eig = SymmetricEigen(0.5 * (a + a.transpose()), Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff();
}

const DesignResult& Wg2Design() {
  static const DesignResult result = [] {
    DesignOptions options;
    options.omega_max = {kOmega};
    return DesignGains(testing::Wg2ModelFromSpec(), options);
  }();
  return result;
}

TEST(DesignGains, Wg2IsCertified) {
  const DesignResult& r = Wg2Design();
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  EXPECT_GT(r.certificate.lmi_min_eigenvalue, 0.0);
  EXPECT_EQ(r.certificate.format, kCertificateFormat);
  EXPECT_EQ(r.certificate.objective, "rate");
  // The certificate survives its JSON form.
  const Certificate back = ParseCertificateJson(CertificateToJson(r.certificate), "memory");
  EXPECT_EQ(back.Y, r.certificate.Y);
  EXPECT_EQ(back.alpha, r.certificate.alpha);
}

// A certificate is a deterministic function of its inputs: the searches' rounds bound a fixed
// number of boxes whatever the thread count (branch_and_bound.h), so 1, 2 and 3 threads give the
// same certificate, byte for byte in JSON but for the design's wall time, in both forms.
TEST(DesignGains, ThreadCountsGiveTheSameCertificate) {
  for (const DesignForm form : {DesignForm::kCard, DesignForm::kDirect}) {
    std::vector<std::string> texts;
    std::vector<long> boxes;
    for (const int threads : {1, 2, 3}) {
      DesignOptions options;
      options.omega_max = {kOmega};
      options.form = form;
      options.threads = threads;
      DesignResult r = DesignGains(testing::Wg2ModelFromSpec(), options);
      ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
      r.certificate.solver.seconds = 0.0;
      texts.push_back(CertificateToJson(r.certificate));
      boxes.push_back(r.bounds.zeta.boxes + r.bounds.rho.boxes + r.bounds.lambda_min_M.boxes);
    }
    EXPECT_EQ(texts[0], texts[1]) << ToString(form);
    EXPECT_EQ(texts[0], texts[2]) << ToString(form);
    EXPECT_EQ(boxes[0], boxes[1]);
    EXPECT_EQ(boxes[0], boxes[2]);
  }
}

TEST(DesignGains, AlphaNeverAboveTheDenseGridOptimumAndWithinThreePercent) {
  const DesignResult& r = Wg2Design();
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  const RobotModel model = testing::Wg2ModelFromSpec();
  MassMatrixDouble mass(model);
  std::vector<Eigen::MatrixXd> M;
  for (int i = 0; i < kDenseGrid; ++i) {
    const double q2 = model.joints[1].q_min +
                      (model.joints[1].q_max - model.joints[1].q_min) * i / (kDenseGrid - 1);
    Eigen::MatrixXd m;
    mass.Evaluate(Eigen::Vector2d(0.0, q2), &m, nullptr);
    M.push_back(0.5 * (m + m.transpose()));
  }
  // A finite grid relaxes the semi-infinite cap: its optimum is above the true one.
  const double alpha_grid = testing::CsdpStage1Alpha(r.certificate.zeta_upper, r.certificate.M_star,
                                                     r.omega, M, testing::ScratchPrefix("dense"));
  ASSERT_TRUE(std::isfinite(alpha_grid));
  EXPECT_LE(r.certificate.alpha, alpha_grid);
  EXPECT_GE(r.certificate.alpha, 0.97 * alpha_grid);
  // The reference of docs/design.md (independent solver, 61-point grid): about 17.6 1/s.
  EXPECT_NEAR(r.certificate.alpha, 17.6, 0.03 * 17.6);
}

TEST(DesignGains, ConstraintsAndLmiHoldAtRandomStates) {
  const DesignResult& r = Wg2Design();
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  const Certificate& c = r.certificate;
  const int n = 2;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  EXPECT_GE(MinEig(2.0 * c.Y - c.zeta_upper * I - 2.0 * c.alpha * c.M_star), 0.0);
  Eigen::MatrixXd P(2 * n, 2 * n);
  P << c.Y + c.Y.transpose() - c.zeta_upper * I, c.Y.transpose(), c.Y, c.Gamma_inv;
  EXPECT_GT(MinEig(P), 0.0);
  EXPECT_LT((c.X * c.Y - I).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.Gamma * c.Gamma_inv - I).cwiseAbs().maxCoeff(), 1e-9);
  const RobotModel model = testing::Wg2ModelFromSpec();
  MassMatrixDouble mass(model);
  for (const testing::JointState& s : testing::RandomStates(model, kRandomChecks, 1.0, 17)) {
    Eigen::MatrixXd M;
    mass.Evaluate(s.q, &M, nullptr);
    ASSERT_GE(MinEig(kOmega * M - c.Y), 0.0) << s.q.transpose();
    ASSERT_GE(MinEig(c.M_star - M), 0.0) << s.q.transpose();
  }
}

TEST(DesignGains, LEigenvaluesSpanNearlyTheWholeBandOnBothJoints) {
  const DesignResult& r = Wg2Design();
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  const RobotModel model = testing::Wg2ModelFromSpec();
  MassMatrixDouble mass(model);
  double lowest_slow = std::numeric_limits<double>::infinity(), highest_fast = 0.0;
  for (int i = 0; i < kDenseGrid; ++i) {
    const double q2 = model.joints[1].q_min +
                      (model.joints[1].q_max - model.joints[1].q_min) * i / (kDenseGrid - 1);
    Eigen::MatrixXd M;
    mass.Evaluate(Eigen::Vector2d(0.0, q2), &M, nullptr);
    GeneralizedSymmetricEigenSolver eig =
        GeneralizedSymmetricEigen(r.certificate.Y, M, Eigen::EigenvaluesOnly);
    // Both eigenvalues (both joints' bandwidths) within [0.9, 1] omega_max at every q.
    EXPECT_GE(eig.eigenvalues().minCoeff(), 0.9 * kOmega) << "q2 " << q2;
    EXPECT_LE(eig.eigenvalues().maxCoeff(), kOmega * (1.0 + 1e-9)) << "q2 " << q2;
    lowest_slow = std::min(lowest_slow, eig.eigenvalues().minCoeff());
    highest_fast = std::max(highest_fast, eig.eigenvalues().maxCoeff());
  }
  EXPECT_GE(highest_fast, 0.999 * kOmega);  // the cap is reached somewhere
  EXPECT_NEAR(r.certificate.L_eigenvalue_min, lowest_slow, 1e-9 * kOmega);
  EXPECT_NEAR(r.certificate.L_eigenvalue_max, highest_fast, 1e-9 * kOmega);
}

TEST(CertifyCardLmi, CatchesAPerturbedYThatBreaksTheLmi) {
  const DesignResult& r = Wg2Design();
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  const Certificate& c = r.certificate;
  EXPECT_TRUE(CertifyCardLmi(c.Y, c.Gamma_inv, c.zeta_upper).certified);
  // Scaling Y up moves the Schur complement 2Y - zeta I - Y Gamma Y down (its derivative along Y
  // is 2 zeta I - 2Y + 2S < 0): the LMI, tight to ~1e-6, breaks.
  for (double relative : {1e-3, 1e-5}) {
    const Eigen::MatrixXd perturbed = (1.0 + relative) * c.Y;
    const LmiCheck check = CertifyCardLmi(perturbed, c.Gamma_inv, c.zeta_upper);
    EXPECT_LT(check.min_eigenvalue, 0.0) << relative;
    EXPECT_FALSE(check.certified) << relative;
    EXPECT_LE(check.min_eigenvalue_lower, check.min_eigenvalue) << relative;
  }
}

TEST(DesignGains, PerJointCapsHoldOnEachJoint) {
  DesignOptions options;
  options.omega_max = {10.0, 40.0};
  const RobotModel model = testing::Wg2ModelFromSpec();
  const DesignResult r = DesignGains(model, options);
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  const Eigen::Matrix2d W = Eigen::Vector2d(std::sqrt(10.0), std::sqrt(40.0)).asDiagonal();
  MassMatrixDouble mass(model);
  for (const testing::JointState& s : testing::RandomStates(model, kRandomChecks / 10, 1.0, 3)) {
    Eigen::MatrixXd M;
    mass.Evaluate(s.q, &M, nullptr);
    ASSERT_GE(MinEig(W * M * W - r.certificate.Y), 0.0);
  }
  EXPECT_EQ(r.certificate.omega_max, std::vector<double>({10.0, 40.0}));
  EXPECT_GT(r.certificate.alpha, 0.0);
}

TEST(DesignGains, PaperObjectiveCertifies) {
  DesignOptions options;
  options.omega_max = {kOmega};
  options.objective = DesignObjective::kPaper;
  const DesignResult r = DesignGains(testing::Wg2ModelFromSpec(), options);
  ASSERT_EQ(r.status, DesignStatus::kCertified) << r.message;
  EXPECT_EQ(r.certificate.objective, "paper");
  EXPECT_GT(r.certificate.lmi_min_eigenvalue, 0.0);
  EXPECT_GT(r.certificate.alpha, 0.0);
  const Certificate& c = r.certificate;
  EXPECT_GE(MinEig(c.Gamma - 2.0 * c.alpha * c.X.transpose() * c.M_star * c.X), 0.0);
}

TEST(DesignGains, InfeasibleCapSaysWhatWouldWork) {
  DesignOptions options;
  options.omega_max = {0.05};
  const DesignResult r = DesignGains(testing::Wg2ModelFromSpec(), options);
  EXPECT_EQ(r.status, DesignStatus::kInfeasible);
  EXPECT_NE(r.message.find("blocking constraint: the bandwidth cap"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("smallest omega_max that would work"), std::string::npos) << r.message;
  const double needed = r.bounds.zeta.upper / (2.0 * r.bounds.m_min);
  EXPECT_NEAR(r.omega_scale_needed * 0.05, needed, 1e-12 * needed);
}

// The 6-DOF PUMA 560's workspace searches do not close in half a second (nor in a minute: issue
// 16): the design must then say so, naming each search that stopped open with what it proved and
// what a state attains, and claim nothing a loose bound cannot back: no "infeasible" from open
// bounds, no negative m_min as a certified one, no threshold computed from it (it once advised
// "lies in [9.68574, -46.654] rad/s").
TEST(DesignGains, SixJointsWithinASmallBudgetSayWhichSearchDidNotClose) {
  DesignOptions options;
  options.time_budget_seconds = 0.5;
  const DesignResult r = DesignGains(testing::Puma560Example(), options);
  const WorkspaceBounds& b = r.bounds;
  ASSERT_FALSE(b.zeta.converged && b.rho.converged && b.lambda_min_M.converged)
      << "the PUMA's bounds closed in 0.5 s: this test needs a model whose searches do not";
  EXPECT_EQ(r.status, DesignStatus::kNotCertifiable) << r.message;
  EXPECT_NE(r.message.find("did not close"), std::string::npos) << r.message;
  if (!b.zeta.converged) {
    EXPECT_NE(r.message.find("zeta >= sup |dM/dt|_2: certified upper bound"), std::string::npos) << r.message;
  }
  if (!b.rho.converged) {
    EXPECT_NE(r.message.find("rho >= sup lambda_max(M(q) - M_c)"), std::string::npos) << r.message;
  }
  if (!b.lambda_min_M.converged) {
    EXPECT_NE(r.message.find("m_min <= inf lambda_min(M(q)): certified lower bound"), std::string::npos) << r.message;
  }
  const std::string summary = DesignSummary(r);
  if (!(b.m_min > 0.0)) {
    EXPECT_EQ(r.message.find("smallest omega_max"), std::string::npos) << r.message;
    EXPECT_EQ(summary.find("(certified m_min)"), std::string::npos) << summary;
    EXPECT_NE(summary.find("no m_min certified"), std::string::npos) << summary;
  }
  // Any interval the advice states is in order.
  const std::string key = "lies in [";
  for (std::size_t at = r.message.find(key); at != std::string::npos; at = r.message.find(key, at + 1)) {
    const std::size_t open = at + key.size();
    const std::size_t comma = r.message.find(',', open);
    const double lo = std::stod(r.message.substr(open, comma - open));
    const double hi = std::stod(r.message.substr(comma + 1));
    EXPECT_LE(lo, hi) << r.message;
  }
}

// Direct-form gains whose Y is far below what dM/dt needs (Y = 1e-4 I on WG2, whose
// sup |dM/dt|_2 is 4.3e-4): the cap holds, and at one of the SDP's samples (the state where zeta is
// attained) 2Y - dM/dt(q, v) is indefinite, so no alpha > 0 exists. The certification says so, with
// the back-off it was found after (none, or the cap's stated violation); when the last
// cutting-plane round's searches stopped undecided it adds that the cuts may be missing and names
// --time-budget, and otherwise not.
TEST(CertifyGains, DirectGainsWithoutAPositiveRateSayWhereAndAfterWhichBackOff) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  const WorkspaceBounds bounds = CertifyWorkspaceBounds(model);
  ASSERT_GT(bounds.zeta.lower, 2.0 * 1e-4);  // attained at zeta.q, a sample below
  GainSdpResult sdp;
  sdp.input.omega = Eigen::VectorXd::Constant(2, kOmega);
  sdp.Y = 1e-4 * Eigen::MatrixXd::Identity(2, 2);
  sdp.samples = {bounds.q_lo, 0.5 * (bounds.q_lo + bounds.q_hi), bounds.q_hi, bounds.zeta.q};
  DesignOptions options;
  options.form = DesignForm::kDirect;
  options.omega_max = {kOmega};
  for (const double cap_violation : {-1.0, 1e-5}) {
    for (const bool undecided : {false, true}) {
      sdp.cap_violation_upper = cap_violation;
      sdp.cuts_undecided = undecided;
      const GainCertification cert = CertifyGains(model, bounds, sdp.input.omega, sdp, options);
      EXPECT_FALSE(cert.certified);
      if (cap_violation < 0.0) {
        EXPECT_EQ(cert.backoff, 0.0);
      } else {
        EXPECT_GE(cert.backoff, cap_violation);
        EXPECT_LT(cert.backoff, 1.01 * cap_violation);
      }
      EXPECT_NE(cert.message.find("no alpha > 0 for these gains (the SDP's Y backed off by " +
                                  FormatNumber(cert.backoff) + " I for the cap)"),
                std::string::npos) << cert.message;
      EXPECT_NE(cert.message.find("fails for every alpha > 0 at a sample of the SDP"), std::string::npos)
          << cert.message;
      EXPECT_EQ(cert.message.find("--time-budget") != std::string::npos, undecided) << cert.message;
    }
  }
}

TEST(DesignOptions, RefusesBadValues) {
  DesignOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(2, &why)) << why;
  options.omega_max = {1.0, 2.0, 3.0};
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("omega_max"), std::string::npos) << why;
  options.omega_max = {-1.0};
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("positive"), std::string::npos) << why;
  options.omega_max = {20.0};
  options.cap_margin = 0.1;  // the card form's cap is proven on M's bounds: no designed margin
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("cap_margin"), std::string::npos) << why;
  options.form = DesignForm::kDirect;
  EXPECT_TRUE(options.IsValid(2, &why)) << why;
  for (double bad : {-0.1, 0.6, std::nan("")}) {
    options.cap_margin = bad;
    EXPECT_FALSE(options.IsValid(2, &why)) << bad;
    EXPECT_NE(why.find("cap_margin"), std::string::npos) << why;
  }
  options.cap_margin = 0.0;
  options.form = DesignForm::kCard;
  options.tol = 0.0;
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("tol"), std::string::npos) << why;
  // DesignGains refuses them as bad input.
  EXPECT_THROW(DesignGains(testing::Wg2ModelFromSpec(), options), std::invalid_argument);
}

}  // namespace
}  // namespace wg2
