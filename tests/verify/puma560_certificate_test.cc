// A stored direct-form certificate of the PUMA 560 (examples/puma560, issue 16): its claims hold
// against KDL at random states, and three single wrong facts in it are each refused with the
// hypothesis about that fact named (as tests/verify/mutation_test.cc does for WG2). The full proof
// of such a certificate is tests/design/puma_design_test.cc's: it designs one and gates it.
//
// The fixture tests/verify/data/puma560-direct-gains.json was made by
//   wg2-design-gains --model examples/puma560/puma560.yaml --form direct --cap-margin 0.1 --tol 0.01
// and accepted by the certificate gate. Regenerate it with that command whenever
// examples/puma560/puma560.yaml changes: the certificate states the model's SHA-256, and hypothesis
// `model` is refuted for a changed model (MutationsOfThePuma560Certificate below then fail, having
// more than one hypothesis refuted).
//
// Times in Release on 2 threads: each mutation is refused within its budget kMutationBudgetSeconds
// (the refutations come from states the searches sample; the proofs of the other hypotheses are
// left undecided when the budget ends first, which the checks allow).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "observer/io/certificate_json.h"
#include "observer/io/model_yaml.h"
#include "observer/math/constants.h"
#include "observer/robot_model.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/verify/verify_test_support.h"
#include "verify/verify_certificate.h"

namespace wg2::testing {
namespace {

constexpr int kThreads = 2;
// Each mutation's run: enough for the constant hypotheses and the searches' sampled states, which
// refute; the proofs of the rest (a full proof takes about 30 s) stay undecided.
constexpr double kMutationBudgetSeconds = 3.0;

// Random states of the q-box for the KDL checks (each at the 64 velocity-box vertices).
constexpr int kRandomStates = 300;
constexpr unsigned kSeed = 560;
// Central differences of KDL's M [rad]: truncation O(kStep^2 |d^3 M|) ~ 1e-11, rounding about
// eps |M| / kStep ~ 2.2e-16 * 5.5 / 1e-6 ~ 1.2e-9 per entry of dM/dq_k.
constexpr double kStep = 1e-6;
// Eigenvalues of a matrix holding dM/dt = sum_k v_k dM/dq_k (|v_k| <= 1): the entries' rounding
// above summed over 6 joints and bounded by the Frobenius norm of a 6x6 matrix, ~ 4e-8 [kg*m^2/s];
// the tolerance leaves a factor of 2.5 over that.
constexpr double kMassDotTolerance = 1e-7;
// Eigenvalues of a matrix of M alone: KDL and the dynamics agree to 1e-10 relative
// (tests/observer/dynamics_kdl_test.cc), and |M| <= 5.5 kg*m^2 on the PUMA's workspace.
constexpr double kMassTolerance = 1e-9;

// The direct form's Gamma = 2 alpha_Gamma (1 - 1e-2) m_min X^T X (docs/design.md 3b): a multiple of
// X^T X, to rounding.
constexpr double kGammaShapeTolerance = 1e-12;
// The room the direct form states eig(L)'s range with (docs/design.md 3b).
constexpr double kLRangeRoom = 0.05;

const RobotModel& Puma() {
  static const RobotModel model = LoadRobotModelFile(WG2_PUMA560_YAML);
  return model;
}

const Certificate& Fixture() {
  static const Certificate certificate = LoadCertificateFile(WG2_PUMA560_DIRECT_GAINS_JSON);
  return certificate;
}

VerifyOptions Options(double budget_seconds) {
  VerifyOptions options;
  options.threads = kThreads;
  options.time_budget_seconds = budget_seconds;
  return options;
}

// VerifyCertificate, with its wall time printed.
VerifyReport TimedVerify(const Certificate& c, double budget_seconds, const char* what) {
  const auto start = std::chrono::steady_clock::now();
  VerifyReport report = VerifyCertificate(Puma(), c, Options(budget_seconds));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string statuses;
  for (const HypothesisResult& h : report.results) statuses += " " + h.id + ":" + ToString(h.status);
  std::printf("[ puma560 ] %s: %s in %.1f s (budget %.0f s, %d threads), %d cells;%s\n", what,
              report.AllProven() ? "certified" : "not certified", seconds, budget_seconds, kThreads,
              report.figures.cells, statuses.c_str());
  return report;
}

std::set<std::string> Refuted(const VerifyReport& report) {
  std::set<std::string> ids;
  for (const HypothesisResult& h : report.results) {
    if (h.status == HypothesisStatus::kRefuted) ids.insert(h.id);
  }
  return ids;
}

// The certificate refused with exactly `id` refuted (the others proven, or undecided where the
// short budget ended first) and named in the report; returns that result.
HypothesisResult ExpectRefusedBy(const VerifyReport& report, const std::string& id) {
  const std::string summary = report.Summary();
  EXPECT_FALSE(report.AllProven()) << summary;
  EXPECT_EQ(Refuted(report), std::set<std::string>{id}) << summary;
  const HypothesisResult h = Result(report, id);
  EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_LT(h.margin, 0.0) << h.reason;
  EXPECT_NE(summary.find("[refuted] " + id + ": "), std::string::npos) << summary;
  std::printf("[ puma560 ]   %s %s: %s\n", ToString(h.status), id.c_str(), h.reason.substr(0, 160).c_str());
  return h;
}

// M(q) from KDL and its partial derivatives by central differences of KDL's M, so that
// dM/dt(q, v) = sum_k v_k dM/dq_k is the central difference of M along v (to rounding).
struct KdlMass {
  Eigen::MatrixXd M;
  std::vector<Eigen::MatrixXd> dM;  // dM/dq_k

  Eigen::MatrixXd Mdot(const Eigen::VectorXd& v) const {
    Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(M.rows(), M.cols());
    for (size_t k = 0; k < dM.size(); ++k) mdot += v(k) * dM[k];
    return mdot;
  }
};

Eigen::MatrixXd KdlM(KdlOracle* kdl, const Eigen::VectorXd& q) {
  return Mat(kdl->Evaluate(q, Eigen::VectorXd::Zero(q.size())).M);
}

KdlMass EvaluateKdl(KdlOracle* kdl, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  KdlMass out;
  out.M = KdlM(kdl, q);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    step(k) = kStep;
    out.dM.push_back((KdlM(kdl, q + step) - KdlM(kdl, q - step)) / (2.0 * kStep));
  }
  return out;
}

std::vector<Eigen::VectorXd> RandomStates(const Certificate& c, int count) {
  std::mt19937 rng(kSeed);
  std::vector<Eigen::VectorXd> states;
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd q(c.dof());
    for (int i = 0; i < c.dof(); ++i) q(i) = std::uniform_real_distribution<double>(c.q_min[i], c.q_max[i])(rng);
    states.push_back(q);
  }
  return states;
}

// lambda_min(Y + Y^T - dM/dt - 2 alpha M): the decay condition of claim alpha holds where >= 0.
double DecayEigenvalue(const Certificate& c, double alpha, const KdlMass& m, const Eigen::VectorXd& v) {
  return LambdaMin(c.Y + c.Y.transpose() - m.Mdot(v) - 2.0 * alpha * m.M);
}

// The decay rate reached at a state: lambda_min(Y + Y^T - dM/dt, 2M).
double DecayRate(const Certificate& c, const KdlMass& m, const Eigen::VectorXd& v) {
  return GeneralizedLambdaMin(c.Y + c.Y.transpose() - m.Mdot(v), 2.0 * m.M);
}

// lambda_max(L) relative to the cap: lambda_max(Y, W M W) with W = diag(sqrt(omega_max)); the cap
// W M W - Y >= 0 holds where <= 1.
double CapRatio(const Certificate& c, const Eigen::MatrixXd& M) {
  Eigen::VectorXd w(c.dof());
  for (int i = 0; i < c.dof(); ++i) w(i) = std::sqrt(c.omega_max[i]);
  return 1.0 / GeneralizedLambdaMin(w.asDiagonal() * M * w.asDiagonal(), c.Y);
}

// The smallest and the largest eigenvalue of L = Y M^-1 (those of the pencil (Y, M)).
std::pair<double, double> LRange(const Certificate& c, const Eigen::MatrixXd& M) {
  return {GeneralizedLambdaMin(c.Y, M), 1.0 / GeneralizedLambdaMin(M, c.Y)};
}

TEST(Puma560Certificate, ClaimsHoldAgainstKdlAtRandomStates) {
  const Certificate& c = Fixture();
  KdlOracle kdl(Puma());
  const std::vector<Eigen::VectorXd> vertices = VelocityVertices(c);
  double decay = kInf, rate = kInf, mass = kInf, zeta = 0.0, cap = 0.0, l_min = kInf, l_max = 0.0;
  for (const Eigen::VectorXd& q : RandomStates(c, kRandomStates)) {
    const KdlMass m = EvaluateKdl(&kdl, q);
    for (const Eigen::VectorXd& v : vertices) {
      decay = std::min(decay, DecayEigenvalue(c, c.alpha, m, v));
      rate = std::min(rate, DecayRate(c, m, v));
      // |dM/dt|_2 = lambda_max(dM/dt) over the vertices: dM/dt(q, -v) = -dM/dt(q, v).
      zeta = std::max(zeta, LambdaMax(m.Mdot(v)));
    }
    mass = std::min(mass, LambdaMin(m.M));
    cap = std::max(cap, CapRatio(c, m.M));
    const auto [lo, hi] = LRange(c, m.M);
    l_min = std::min(l_min, lo);
    l_max = std::max(l_max, hi);
  }
  std::printf("[ puma560 ] KDL at %d random states x %zu vertices: min lambda_min(Y + Y^T - dM/dt - 2 alpha M) "
              "%.6g (rate %.6g vs alpha %.6g); min lambda_min(M) - m_min %.6g; zeta_upper - max |dM/dt|_2 %.6g; "
              "max lambda_max(L) / omega %.6g; eig(L) in [%.6g, %.6g]\n",
              kRandomStates, vertices.size(), decay, rate, c.alpha, mass - c.m_min, c.zeta_upper - zeta, cap, l_min,
              l_max);
  EXPECT_GE(decay, -kMassDotTolerance);
  EXPECT_GE(mass, c.m_min - kMassTolerance);
  EXPECT_LE(zeta, c.zeta_upper + kMassDotTolerance);
  EXPECT_LE(cap, 1.0 + kMassTolerance);
  EXPECT_GE(l_min, c.L_eigenvalue_min);
  EXPECT_LE(l_max, c.L_eigenvalue_max);
}

// Each mutation is one wrong fact; the rest of the certificate is restated as the designer who made
// that mistake would have it (the file comment of tests/verify/mutation_test.cc).

TEST(MutationsOfThePuma560Certificate, AlphaClaimTooHighIsRefusedByAlpha) {
  // 1.2 x the claim (8.94 1/s): above the rate KDL finds at the worst sampled state (7.93 1/s), so
  // the claim is certainly false (the premise, below). Gamma keeps the rate it was made with (7.13
  // 1/s, below the stated 7.45 already) and the stated ultimate bound is left as it was, so that
  // only the claim is wrong.
  Certificate bad = Fixture();
  bad.alpha = 1.2 * Fixture().alpha;
  KdlOracle kdl(Puma());
  const std::vector<Eigen::VectorXd> vertices = VelocityVertices(bad);
  double rate = kInf;
  for (const Eigen::VectorXd& q : RandomStates(bad, kRandomStates)) {
    const KdlMass m = EvaluateKdl(&kdl, q);
    for (const Eigen::VectorXd& v : vertices) rate = std::min(rate, DecayRate(bad, m, v));
  }
  ASSERT_LT(rate, bad.alpha) << "the premise: the claim fails at a sampled state";

  const VerifyReport report = TimedVerify(bad, kMutationBudgetSeconds, "alpha claim 1.2 x");
  const HypothesisResult h = ExpectRefusedBy(report, "alpha");
  ASSERT_GT(h.counterexample_q.size(), 0) << h.reason;
  ASSERT_TRUE(InBox(bad, h.counterexample_q, h.counterexample_dq)) << h.reason;
  // The counterexample is one for KDL too.
  const double at = DecayEigenvalue(bad, bad.alpha, EvaluateKdl(&kdl, h.counterexample_q), h.counterexample_dq);
  std::printf("[ puma560 ]   KDL at the counterexample: lambda_min(Y + Y^T - dM/dt - 2 alpha M) = %.6g\n", at);
  EXPECT_LT(at, -kMassDotTolerance);
}

// What follows from Y when it is scaled by s, restated as the direct form states it: X = Y^-1,
// Gamma = 2 alpha_Gamma (1 - 1e-2) m_min X^T X with the rate Gamma was made with, Gamma_inv, and the
// range of eig(s Y M^-1) = s eig(Y M^-1). (RestateDerivedFields, tests/testing/test_certificates.h,
// restates the card form's Gamma = 2 alpha X^T M_star X, not this one.) alpha is unchanged: the
// designer's mistake is the gain.
Certificate WithYScaled(const Certificate& good, double s) {
  const Eigen::MatrixXd XtX = good.X.transpose() * good.X;
  const double k = good.Gamma.trace() / XtX.trace();
  EXPECT_LE((good.Gamma - k * XtX).cwiseAbs().maxCoeff(), kGammaShapeTolerance * good.Gamma.cwiseAbs().maxCoeff())
      << "the premise: the direct form's Gamma is a multiple of X^T X";
  Certificate c = good;
  c.Y = s * good.Y;
  c.X = c.Y.inverse();
  c.Gamma = Mat(k * c.X.transpose() * c.X);
  c.Gamma_inv = Mat(c.Gamma.inverse());
  c.L_eigenvalue_min *= s;
  c.L_eigenvalue_max *= s;
  return c;
}

TEST(MutationsOfThePuma560Certificate, YScaledUpIsRefusedByBandwidth) {
  // 30% more Y: eig(L) reaches 1.3 x 18.1 rad/s, above the cap of 20 rad/s the certificate claims
  // (design left it 10% below, --cap-margin 0.1), while the decay rate, Gamma <= 2 alpha X^T M X and
  // eq 8 only gain room.
  const Certificate bad = WithYScaled(Fixture(), 1.3);
  KdlOracle kdl(Puma());
  double cap = 0.0;
  for (const Eigen::VectorXd& q : RandomStates(bad, kRandomStates)) {
    cap = std::max(cap, CapRatio(bad, KdlM(&kdl, q)));
  }
  ASSERT_GT(cap, 1.0) << "the premise: the cap fails at a sampled state";

  const VerifyReport report = TimedVerify(bad, kMutationBudgetSeconds, "Y x 1.3");
  const HypothesisResult h = ExpectRefusedBy(report, "bandwidth");
  EXPECT_NE(h.reason.find("the cap fails"), std::string::npos) << h.reason;
  ASSERT_GT(h.counterexample_q.size(), 0) << h.reason;
  ASSERT_TRUE(InBox(bad, h.counterexample_q, Eigen::VectorXd())) << h.reason;
  const double at = CapRatio(bad, KdlM(&kdl, h.counterexample_q));
  std::printf("[ puma560 ]   KDL at the counterexample: lambda_max(L) / omega = %.6g\n", at);
  EXPECT_GT(at, 1.0 + kMassTolerance);
}

// A section of the q-box at the shoulder angle q2: kSectionGrid points per joint over q3, q4, q5 (q1
// and q6 at the middle of their ranges: M depends on neither, verify/workspace_tree.h).
constexpr int kSectionGrid = 5;
std::vector<Eigen::VectorXd> ShoulderSection(const Certificate& c, double q2) {
  std::vector<Eigen::VectorXd> out;
  for (int s = 0; s < kSectionGrid * kSectionGrid * kSectionGrid; ++s) {
    Eigen::VectorXd q = QCentre(c);
    q(1) = q2;
    int index = s;
    for (int j = 2; j <= 4; ++j) {
      q(j) = c.q_min[j] + (c.q_max[j] - c.q_min[j]) * (index % kSectionGrid) / (kSectionGrid - 1);
      index /= kSectionGrid;
    }
    out.push_back(q);
  }
  return out;
}

double MaxCapRatioAtShoulder(KdlOracle* kdl, const Certificate& c, double q2) {
  double worst = 0.0;
  for (const Eigen::VectorXd& q : ShoulderSection(c, q2)) {
    worst = std::max(worst, CapRatio(c, KdlM(kdl, q)));
  }
  return worst;
}

TEST(MutationsOfThePuma560Certificate, WorkspaceEnlargedBeyondTheGainsCapIsRefusedByBandwidth) {
  // The shoulder's upper limit q2 = pi/4 moved up to 0.2 rad past where the gains' cap first fails
  // at the sampled sections (at about q2 = 1.16: the arm folded up, where L's largest eigenvalue
  // reaches 21 rad/s). The workspace bounds of the new box are what they were (checked at samples of
  // the added slab below: |dM/dt|_2 stays below the old supremum there, M_star above M, and m_min is
  // the least armature, a bound on every box), and the stated eig(L) range is restated for the new
  // box: only the gains are wrong. The gains do cover every other widening up to the model file's
  // mechanical ranges (q2 down to -225 deg, q3 up to 225, q4 up to 170, q5 to +-100 deg: at samples
  // the cap stays below 0.905 and the decay rate above 7.86 1/s there), so the mutation takes q2 past
  // its mechanical stop at 45 deg; verify knows no stops, only the certificate's workspace.
  const Certificate& good = Fixture();
  KdlOracle kdl(Puma());
  constexpr double kWalkStep = 0.01, kBeyondFirstFailure = 0.2, kFarthest = 1.5;  // [rad]
  double q2 = good.q_max[1];
  while (q2 < good.q_max[1] + kFarthest && MaxCapRatioAtShoulder(&kdl, good, q2) <= 1.0) q2 += kWalkStep;
  ASSERT_LT(q2, good.q_max[1] + kFarthest) << "the premise: the cap fails above q2 = pi/4";
  Certificate bad = good;
  bad.q_max[1] = q2 + kBeyondFirstFailure;

  // The added slab q2 in [pi/4, q_max'], at samples: the bounds still hold, eig(L) restated.
  double zeta = 0.0, star = kInf, mass = kInf, l_min = kInf, l_max = 0.0;
  const std::vector<Eigen::VectorXd> vertices = VelocityVertices(bad);
  std::vector<Eigen::VectorXd> slab;
  for (int i = 0; i < kSectionGrid; ++i) {
    const double at = good.q_max[1] + (bad.q_max[1] - good.q_max[1]) * i / (kSectionGrid - 1);
    for (const Eigen::VectorXd& q : ShoulderSection(bad, at)) slab.push_back(q);
  }
  for (const Eigen::VectorXd& q : slab) {
    const KdlMass m = EvaluateKdl(&kdl, q);
    for (const Eigen::VectorXd& v : vertices) zeta = std::max(zeta, LambdaMax(m.Mdot(v)));
    star = std::min(star, LambdaMin(bad.M_star - m.M));
    mass = std::min(mass, LambdaMin(m.M));
    const auto [lo, hi] = LRange(bad, m.M);
    l_min = std::min(l_min, lo);
    l_max = std::max(l_max, hi);
  }
  std::printf("[ puma560 ] q2 up to %.4f (cap first fails at %.4f): on the added slab max |dM/dt|_2 %.6g "
              "(zeta.lower %.6g), min lambda_min(M_star - M) %.6g, min lambda_min(M) %.6g, eig(L) in "
              "[%.6g, %.6g]\n",
              bad.q_max[1], q2, zeta, good.zeta_lower, star, mass, l_min, l_max);
  ASSERT_LT(zeta, good.zeta_lower) << "the premise: the supremum of |dM/dt|_2 is the old box's";
  ASSERT_GT(star, kMassTolerance) << "the premise: M_star >= M on the new box";
  ASSERT_LE(good.m_min, ArmatureLowerBound(Puma())) << "the premise: m_min holds on every box";
  ASSERT_GE(l_min, good.L_eigenvalue_min) << "the premise: the stated minimum of eig(L) still holds";
  bad.L_eigenvalue_max = std::max(good.L_eigenvalue_max, (1.0 + kLRangeRoom) * l_max);

  const VerifyReport report = TimedVerify(bad, kMutationBudgetSeconds, "q2 range widened");
  const HypothesisResult h = ExpectRefusedBy(report, "bandwidth");
  EXPECT_NE(h.reason.find("the cap fails"), std::string::npos) << h.reason;
  ASSERT_GT(h.counterexample_q.size(), 0) << h.reason;
  ASSERT_TRUE(InBox(bad, h.counterexample_q, Eigen::VectorXd())) << h.reason;
  // The state the gains do not cover lies in the added part of the workspace.
  EXPECT_GT(h.counterexample_q(1), good.q_max[1]);
  const double at = CapRatio(bad, KdlM(&kdl, h.counterexample_q));
  std::printf("[ puma560 ]   KDL at the counterexample q2 = %.4f: lambda_max(L) / omega = %.6g\n",
              h.counterexample_q(1), at);
  EXPECT_GT(at, 1.0 + kMassTolerance);
}

}  // namespace
}  // namespace wg2::testing
