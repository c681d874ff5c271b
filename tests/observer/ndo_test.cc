// The run-time NDO (observer/ndo.h): the backward-Euler recursion against its defining equation,
// convergence at the certified rate and the ultimate bound on exact signals, the status bits, reset,
// the friction placements, and the gating of its construction.
//
// Exact signals: a closed-form joint trajectory q(t) = c + A sin(w t) and a chosen disturbance; the
// motor torque is what the robot needs for them, tau = M ddq + C dq + G - tau_d (docs/conventions.md section 6),
// with tau_d = tau_int - tau_fri(dq) and the model's own friction as the truth. The observer's model is
// then exact, so its error obeys e_k = (I + h L_k)^-1 e_{k-1} up to the O(h) of the difference
// quotient hidden in eq 7.
#include "observer/ndo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/friction.h"
#include "observer/math/constants.h"
#include "tests/testing/ndo_test_support.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kOmegaMax = 20.0;  // [rad/s], the default bandwidth cap (docs/design.md)
// Rounding of the recursion's few flops on numbers of order 1.
constexpr double kRoundingTolerance = 1e-12;

// The gate cannot be bypassed by ordinary code: no public constructor from numbers.
static_assert(!std::is_constructible_v<CertifiedGains, RobotModel, Certificate>);
static_assert(!std::is_default_constructible_v<CertifiedGains>);
static_assert(!std::is_constructible_v<Ndo2, Certificate>);
static_assert(!std::is_constructible_v<Ndo2, RobotModel, Certificate>);

RobotModel Wg2() { return testing::Wg2ModelFromSpec(); }

// The WG2 without friction: tau_d = tau_int whatever the placement.
RobotModel Wg2WithoutFriction() {
  RobotModel model = Wg2();
  for (JointSpec& j : model.joints) {
    for (PiecewiseLinearFriction* f : {&j.friction.original, &j.friction.simplified}) {
      std::fill(f->slopes.begin(), f->slopes.end(), 0.0);
      std::fill(f->intercepts.begin(), f->intercepts.end(), 0.0);
    }
  }
  return model;
}

// The suites run for each friction placement (docs/conventions.md section 6), named as in the model file.
const auto kBothPlacements =
    ::testing::Values(FrictionPlacement::kInside, FrictionPlacement::kAfter);
std::string PlacementName(const ::testing::TestParamInfo<FrictionPlacement>& info) {
  return std::string(ToString(info.param));
}

// The default options but for the friction placement.
NdoOptions WithPlacement(FrictionPlacement placement) {
  NdoOptions options;
  options.friction_placement = placement;
  return options;
}

struct Sample {
  double t;
  Eigen::Vector2d q, dq, tau, tau_int, tau_d;
};

// Samples at rate_hz of q(t) = c + A sin(w t) over [0, duration] with the user torque tau_int(t).
std::vector<Sample> ExactSignals(const RobotModel& model, double rate_hz, double duration,
                                 const std::function<Eigen::Vector2d(double)>& tau_int) {
  const Chain2d chain = MakeChain<double, 2>(model);
  DynamicsData<double, 2> data(2);
  const Eigen::Vector2d c(0.1, -0.2), A(0.6, 0.4), w(2 * kPi * 0.3, 2 * kPi * 0.45);
  std::vector<Sample> samples;
  const int count = static_cast<int>(std::round(duration * rate_hz)) + 1;
  for (int k = 0; k < count; ++k) {
    Sample s;
    s.t = k / rate_hz;
    Eigen::Vector2d ddq;
    for (int i = 0; i < 2; ++i) {
      s.q(i) = c(i) + A(i) * std::sin(w(i) * s.t);
      s.dq(i) = A(i) * w(i) * std::cos(w(i) * s.t);
      ddq(i) = -A(i) * w(i) * w(i) * std::sin(w(i) * s.t);
    }
    ComputeDynamics(chain, s.q, s.dq, &data);
    s.tau_int = tau_int(s.t);
    Eigen::Vector2d tau_fri;
    for (int i = 0; i < 2; ++i) {
      tau_fri(i) = FrictionTorque(model.joints[i].friction, model.friction_form, s.dq(i));
    }
    s.tau_d = s.tau_int - tau_fri;
    s.tau = data.M * ddq + data.C_dq + data.G - s.tau_d;
    samples.push_back(s);
  }
  return samples;
}

// V = e^T X^T M(q) X e, the Lyapunov function of docs/design.md.
double Lyapunov(const Chain2d& chain, const Eigen::Matrix2d& X, const Eigen::Vector2d& q,
                const Eigen::Vector2d& e) {
  DynamicsData<double, 2> data(2);
  ComputeMassMatrix(chain, q, &data);
  return e.dot(X.transpose() * data.M * X * e);
}

TEST(NdoBackwardEuler, SolvesTheImplicitEulerStepOfEq3) {
  // (I + h L) z_k = z_{k-1} + h L r with L = Y M^-1, solved here with explicit inverses.
  const Eigen::Matrix2d M{{0.0343, 0.0002}, {0.0002, 0.0013}};
  const Eigen::Matrix2d Y{{0.62, 0.004}, {0.004, 0.025}};
  const Eigen::Vector2d z_prev(0.3, -0.07), r(-0.12, 0.05);
  for (double h : {1e-4, 1e-3, 1e-1, 10.0}) {
    NdoBackwardEuler<2> be(Y, h);
    be.set_z(z_prev);
    ASSERT_TRUE(be.Advance(M, r));
    const Eigen::Matrix2d L = Y * M.inverse();
    const Eigen::Vector2d expected =
        (Eigen::Matrix2d::Identity() + h * L).inverse() * (z_prev + h * L * r);
    EXPECT_LT((be.z() - expected).norm(), kRoundingTolerance * (1.0 + expected.norm())) << "h = " << h;
    // Dynamic size: the same numbers.
    NdoBackwardEuler<Eigen::Dynamic> dyn(Eigen::MatrixXd(Y), h);
    dyn.set_z(Eigen::VectorXd(z_prev));
    ASSERT_TRUE(dyn.Advance(Eigen::MatrixXd(M), Eigen::VectorXd(r)));
    EXPECT_LT((dyn.z() - Eigen::VectorXd(be.z())).norm(), kRoundingTolerance);
  }
}

TEST(NdoBackwardEuler, ContractsWithoutOvershootForAnyStep) {
  // Constant M and r: z_k - r = (I + h L)^-1 (z_{k-1} - r), eigenvalues 1 / (1 + h lambda) in (0, 1):
  // the M^-1-weighted distance to r shrinks every step and no mode changes sign.
  const Eigen::Matrix2d M{{0.0343, 0.0002}, {0.0002, 0.0013}};
  const Eigen::Matrix2d Y = 20.0 * M;
  const Eigen::Vector2d r(0.2, -0.1);
  const Eigen::Matrix2d Minv = M.inverse();
  for (double h : {1e-3, 0.5, 100.0}) {
    NdoBackwardEuler<2> be(Y, h);
    be.set_z(Eigen::Vector2d(-0.3, 0.4));
    double distance = (be.z() - r).dot(Minv * (be.z() - r));
    const Eigen::Vector2d start = be.z() - r;
    for (int k = 0; k < 50; ++k) {
      ASSERT_TRUE(be.Advance(M, r));
      const Eigen::Vector2d d = be.z() - r;
      const double next = d.dot(Minv * d);
      EXPECT_TRUE(next < distance || distance == 0.0) << "h = " << h << ", step " << k;
      // Y = 20 M makes L = 20 I: each coordinate keeps its sign.
      EXPECT_GE(d(0) * start(0), 0.0);
      EXPECT_GE(d(1) * start(1), 0.0);
      distance = next;
    }
  }
}

TEST(NdoBackwardEuler, ReportsANonFiniteResultAndKeepsItsState) {
  NdoBackwardEuler<2> be(Eigen::Matrix2d::Identity(), 1e-3);
  be.set_z(Eigen::Vector2d(1.0, 2.0));
  Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
  M(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(be.Advance(M, Eigen::Vector2d::Zero()));
  EXPECT_EQ(be.z(), Eigen::Vector2d(1.0, 2.0));
}

class NdoConvergence : public ::testing::TestWithParam<FrictionPlacement> {};

// docs/design.md: V decays at 2 alpha for a constant disturbance; the figure: the error at
// t = 5 / alpha is below 1% of the error at the start.
TEST_P(NdoConvergence, ConstantDisturbanceAtTheCertifiedRate) {
  const FrictionPlacement placement = GetParam();
  // "after" estimates tau_d = tau_int - tau_fri(dq), constant only without friction.
  const RobotModel model = placement == FrictionPlacement::kAfter ? Wg2WithoutFriction() : Wg2();
  const Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  Ndo2 ndo(testing::NdoTestAccess::Gains(model, cert), WithPlacement(placement));
  const double alpha = cert.alpha;
  ASSERT_GT(alpha, 10.0);
  const Eigen::Vector2d disturbance(0.25, -0.08);  // [N*m], constant tau_int
  const std::vector<Sample> samples =
      ExactSignals(model, cert.rate_hz, 6.0 / alpha, [&](double) { return disturbance; });
  const Chain2d chain = MakeChain<double, 2>(model);
  const Eigen::Matrix2d X = cert.X;
  const double h = 1.0 / cert.rate_hz;

  // The observer starts at tau_d_hat = 0 (Reset's default): e_0 = tau_d(0).
  double e0 = 0.0, V0 = 0.0, e_at_1 = -1.0, e_at_5 = -1.0;
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    const Ndo2::Output& out = ndo.Step(s.t, s.q, s.dq, s.tau);
    ASSERT_EQ(out.status, NdoStatus::kOk) << NdoStatusToString(out.status) << " at t = " << s.t;
    const Eigen::Vector2d estimate = placement == FrictionPlacement::kInside ? out.tau_int_hat : out.tau_d_hat;
    const Eigen::Vector2d truth = placement == FrictionPlacement::kInside ? s.tau_int : s.tau_d;
    const Eigen::Vector2d e = truth - estimate;
    const double V = Lyapunov(chain, X, s.q, e);
    if (k == 0) {
      e0 = e.norm();
      V0 = V;
      // tau_d_hat starts at 0: the inside estimate tau_int_hat starts at tau_fri_hat.
      const Eigen::Vector2d start =
          placement == FrictionPlacement::kInside ? out.tau_fri_hat : Eigen::Vector2d::Zero();
      EXPECT_LT((estimate - start).norm(), kRoundingTolerance);
      continue;
    }
    // The discrete decay of V at the certified rate, (1 + h alpha)^-2 per step, with room for the
    // O(h) bias of the moving trajectory (below 1e-4 of the start).
    EXPECT_LE(V, V0 * std::pow(1.0 + h * alpha, -2.0 * k) + 1e-8 * V0) << "t = " << s.t;
    if (e_at_1 < 0.0 && s.t >= 1.0 / alpha) e_at_1 = e.norm();
    if (e_at_5 < 0.0 && s.t >= 5.0 / alpha) e_at_5 = e.norm();
  }
  ASSERT_GT(e_at_5, -0.5);
  std::printf("[ convergence ] %s: alpha %.3f 1/s, |e(0)| %.4f N*m, |e(1/alpha)|/|e(0)| %.4f, "
              "|e(5/alpha)|/|e(0)| %.5f\n",
              ToString(placement), alpha, e0, e_at_1 / e0, e_at_5 / e0);
  EXPECT_LT(e_at_5, 0.01 * e0);
  // And not faster than the bandwidth cap allows: eig(L) <= omega_max.
  EXPECT_GT(e_at_1, 0.5 * std::exp(-kOmegaMax / alpha) * e0);
}

INSTANTIATE_TEST_SUITE_P(Placements, NdoConvergence, kBothPlacements, PlacementName);

// docs/design.md: for |d tau_d/dt| <= kappa the error stays within ultimate_bound_per_kappa * kappa
// (from a zero start error). The bound is loose (cond(X) ~ 28 for WG2); the observer is also held to
// the first-order figure kappa / lambda_min(L), the lag of a filter of its slowest bandwidth.
TEST(NdoUltimateBound, SlowlyVaryingDisturbanceStaysInsideTheCertifiedBound) {
  const RobotModel model = Wg2();
  const Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  Ndo2 ndo(testing::NdoTestAccess::Gains(model, cert));
  ASSERT_EQ(ndo.friction_placement(), FrictionPlacement::kInside);
  const Eigen::Vector2d amplitude(0.2, 0.06), offset(0.05, -0.02);  // [N*m]
  const Eigen::Vector2d w(2 * kPi * 0.5, 2 * kPi * 0.8);               // [rad/s]
  auto tau_int = [&](double t) {
    return Eigen::Vector2d(offset(0) + amplitude(0) * std::sin(w(0) * t),
                           offset(1) + amplitude(1) * std::sin(w(1) * t));
  };
  const double kappa = amplitude.cwiseProduct(w).norm();  // >= |d tau_int/dt|_2
  const double bound = cert.ultimate_bound_per_kappa * kappa;
  const std::vector<Sample> samples = ExactSignals(model, cert.rate_hz, 6.0, tau_int);
  // Start on the truth: tau_d_hat(0) = tau_d(0).
  ndo.Reset(samples.front().tau_d);
  double worst = 0.0;
  Eigen::Vector2d worst_joint = Eigen::Vector2d::Zero();
  for (const Sample& s : samples) {
    const Ndo2::Output& out = ndo.Step(s.t, s.q, s.dq, s.tau);
    ASSERT_EQ(out.status & NdoStatus::kFaultMask, 0u);
    const Eigen::Vector2d e = s.tau_int - out.tau_int_hat;
    worst = std::max(worst, e.norm());
    worst_joint = worst_joint.cwiseMax(e.cwiseAbs());
  }
  std::printf("[ ultimate bound ] kappa %.4f N*m/s, certified bound %.4f N*m, max |e| %.5f N*m "
              "(joint 1 %.5f, joint 2 %.5f), first-order figure kappa/lambda_min(L) %.5f N*m\n",
              kappa, bound, worst, worst_joint(0), worst_joint(1), kappa / cert.L_eigenvalue_min);
  EXPECT_LE(worst, bound);
  EXPECT_LE(worst, 1.5 * kappa / cert.L_eigenvalue_min);
  EXPECT_GT(worst, 0.0);
}

// A fixture with an observer that has seen a few valid samples of the exact signals.
class NdoStatusTest : public ::testing::Test {
 protected:
  NdoStatusTest()
      : model_(Wg2()),
        cert_(testing::SampledCertificate(model_, kOmegaMax)),
        ndo_(testing::NdoTestAccess::Gains(model_, cert_)),
        reference_(testing::NdoTestAccess::Gains(model_, cert_)),
        samples_(ExactSignals(model_, cert_.rate_hz, 0.2,
                              [](double t) { return Eigen::Vector2d(0.1 + t, -0.05); })) {}

  // Steps both observers through samples [from, to).
  void Feed(int from, int to) {
    for (int k = from; k < to; ++k) {
      const Sample& s = samples_[k];
      ASSERT_EQ(ndo_.Step(s.t, s.q, s.dq, s.tau).status & NdoStatus::kFaultMask, 0u);
      ASSERT_EQ(reference_.Step(s.t, s.q, s.dq, s.tau).status & NdoStatus::kFaultMask, 0u);
    }
  }

  // A faulty sample at k: the right bit, the last good output held, and the observer resumes at
  // k + 1 exactly as one that never saw the bad sample.
  void ExpectHeldAndResumes(int k, const Eigen::Vector2d& q, const Eigen::Vector2d& dq,
                            const Eigen::Vector2d& tau, std::uint32_t bit, double t_offset = 0.0) {
    Feed(0, k);
    const Ndo2::Output before = ndo_.output();
    const Ndo2::Output& out = ndo_.Step(samples_[k].t + t_offset, q, dq, tau);
    EXPECT_TRUE(out.status & bit) << NdoStatusToString(out.status);
    EXPECT_EQ(out.tau_d_hat, before.tau_d_hat);
    EXPECT_EQ(out.tau_fri_hat, before.tau_fri_hat);
    EXPECT_EQ(out.tau_int_hat, before.tau_int_hat);
    EXPECT_TRUE(out.tau_int_hat.allFinite() && out.tau_d_hat.allFinite());
    // Resume with the next valid sample.
    const Sample& next = samples_[k + 1];
    const Ndo2::Output& resumed = ndo_.Step(next.t, next.q, next.dq, next.tau);
    EXPECT_EQ(resumed.status, NdoStatus::kOk) << NdoStatusToString(resumed.status);
    // (Without a timestamp: the reference's last one is two periods back.)
    const Ndo2::Output& expected = reference_.Step(next.q, next.dq, next.tau);
    EXPECT_EQ(resumed.tau_int_hat, expected.tau_int_hat);
  }

  const RobotModel model_;
  const Certificate cert_;
  Ndo2 ndo_;
  Ndo2 reference_;  // never sees a bad sample (it skips it)
  const std::vector<Sample> samples_;
};

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST_F(NdoStatusTest, NanPositionHoldsTheEstimate) {
  const Sample& s = samples_[10];
  ExpectHeldAndResumes(10, Eigen::Vector2d(kNan, s.q(1)), s.dq, s.tau, NdoStatus::kNonFiniteInput);
}

TEST_F(NdoStatusTest, NanVelocityHoldsTheEstimate) {
  const Sample& s = samples_[10];
  ExpectHeldAndResumes(10, s.q, Eigen::Vector2d(s.dq(0), kNan), s.tau, NdoStatus::kNonFiniteInput);
}

TEST_F(NdoStatusTest, InfTorqueHoldsTheEstimate) {
  const Sample& s = samples_[10];
  ExpectHeldAndResumes(10, s.q, s.dq, Eigen::Vector2d(-kInf, s.tau(1)), NdoStatus::kNonFiniteInput);
}

TEST_F(NdoStatusTest, NonFiniteTimestampHoldsTheEstimate) {
  const Sample& s = samples_[10];
  ExpectHeldAndResumes(10, s.q, s.dq, s.tau, NdoStatus::kNonFiniteInput, kNan);
}

TEST_F(NdoStatusTest, AbsurdVelocityIsASanityFault) {
  const Sample& s = samples_[10];
  const double absurd = 10.5 * cert_.dq_max[1];
  ExpectHeldAndResumes(10, s.q, Eigen::Vector2d(s.dq(0), absurd), s.tau, NdoStatus::kInputOutOfRange);
}

TEST_F(NdoStatusTest, AbsurdTorqueIsASanityFault) {
  const Sample& s = samples_[10];
  const double absurd = 10.5 * model_.joints[0].torque_limit;
  ExpectHeldAndResumes(10, s.q, s.dq, Eigen::Vector2d(absurd, s.tau(1)), NdoStatus::kInputOutOfRange);
}

TEST_F(NdoStatusTest, PositionFarOutsideTheWorkspaceIsASanityFault) {
  const Sample& s = samples_[10];
  const double width = cert_.q_max[0] - cert_.q_min[0];
  ExpectHeldAndResumes(10, Eigen::Vector2d(cert_.q_max[0] + 1.1 * width, s.q(1)), s.dq, s.tau,
                       NdoStatus::kInputOutOfRange);
}

TEST_F(NdoStatusTest, LateSampleIsATimeStepFault) {
  const Sample& s = samples_[10];
  // Half a period late: the step from the previous sample is 1.5 h. The next sample's step, from
  // the late one, is 0.5 h: also refused; the one after resumes.
  Feed(0, 10);
  const Ndo2::Output before = ndo_.output();
  const double h = 1.0 / cert_.rate_hz;
  const Ndo2::Output& late = ndo_.Step(s.t + 0.5 * h, s.q, s.dq, s.tau);
  EXPECT_TRUE(late.status & NdoStatus::kTimeStepMismatch);
  EXPECT_EQ(late.tau_int_hat, before.tau_int_hat);
  const Sample& s11 = samples_[11];
  EXPECT_TRUE(ndo_.Step(s11.t, s11.q, s11.dq, s11.tau).status & NdoStatus::kTimeStepMismatch);
  const Sample& s12 = samples_[12];
  EXPECT_EQ(ndo_.Step(s12.t, s12.q, s12.dq, s12.tau).status, NdoStatus::kOk);
}

// Issue 15: after a NaN timestamp the next time was not checked, so a time going back right after
// it was integrated as a good sample (status 0), and only the sample after that was flagged.
TEST_F(NdoStatusTest, ATimeGoingBackIsAFaultAlsoRightAfterANanTime) {
  Feed(0, 10);
  const Ndo2::Output before = ndo_.output();
  const Sample& s = samples_[10];
  EXPECT_TRUE(ndo_.Step(kNan, s.q, s.dq, s.tau).status & NdoStatus::kNonFiniteInput);
  const Sample& s11 = samples_[11];
  const Ndo2::Output& back = ndo_.Step(samples_[3].t, s11.q, s11.dq, s11.tau);
  EXPECT_TRUE(back.status & NdoStatus::kTimeStepMismatch);
  EXPECT_EQ(back.tau_int_hat, before.tau_int_hat);  // held
  // The same time again is no step either; the next time after the last valid one resumes (its
  // step is not checked: the NaN sample's time is unknown).
  EXPECT_TRUE(ndo_.Step(samples_[9].t, s11.q, s11.dq, s11.tau).status & NdoStatus::kTimeStepMismatch);
  const Sample& s12 = samples_[12];
  EXPECT_EQ(ndo_.Step(s12.t, s12.q, s12.dq, s12.tau).status, NdoStatus::kOk);
  // A time going back is not the reference for the next sample: 13 follows 12 by h and is good.
  EXPECT_TRUE(ndo_.Step(samples_[5].t, s12.q, s12.dq, s12.tau).status & NdoStatus::kTimeStepMismatch);
  const Sample& s13 = samples_[13];
  EXPECT_EQ(ndo_.Step(s13.t, s13.q, s13.dq, s13.tau).status, NdoStatus::kOk);
}

TEST_F(NdoStatusTest, SampleWithinTheTimeToleranceIsAccepted) {
  Feed(0, 10);
  const Sample& s = samples_[10];
  const double h = 1.0 / cert_.rate_hz;
  EXPECT_EQ(ndo_.Step(s.t + 0.04 * h, s.q, s.dq, s.tau).status, NdoStatus::kOk);
}

TEST_F(NdoStatusTest, OutsideTheWorkspaceSetsItsBitAndStillEstimates) {
  Feed(0, 10);
  const Sample& s = samples_[10];
  // Just beyond the certified box (position of joint 1, velocity of joint 2), within sanity.
  const Eigen::Vector2d q(cert_.q_max[0] + 0.05, s.q(1));
  const Eigen::Vector2d dq(s.dq(0), 1.2 * cert_.dq_max[1]);
  const Ndo2::Output before = ndo_.output();
  const Ndo2::Output& out = ndo_.Step(s.t, q, dq, s.tau);
  EXPECT_EQ(out.status, NdoStatus::kOutsideWorkspace) << NdoStatusToString(out.status);
  // Computed, not held: the reference observer given the same sample agrees exactly.
  const Ndo2::Output& expected = reference_.Step(s.t, q, dq, s.tau);
  EXPECT_EQ(out.tau_int_hat, expected.tau_int_hat);
  EXPECT_NE(out.tau_int_hat, before.tau_int_hat);
  // Back inside: the bit clears.
  const Sample& next = samples_[11];
  EXPECT_EQ(ndo_.Step(next.t, next.q, next.dq, next.tau).status, NdoStatus::kOk);
}

TEST_F(NdoStatusTest, FaultBeforeTheFirstValidSampleLeavesItUninitialised) {
  const Sample& s = samples_[0];
  const Ndo2::Output& out = ndo_.Step(s.t, Eigen::Vector2d(kNan, 0.0), s.dq, s.tau);
  EXPECT_EQ(out.status, NdoStatus::kNonFiniteInput | NdoStatus::kNotInitialised);
  EXPECT_EQ(out.tau_int_hat, Eigen::Vector2d::Zero());
  EXPECT_EQ(out.tau_d_hat, Eigen::Vector2d::Zero());
  const Sample& s1 = samples_[1];
  EXPECT_EQ(ndo_.Step(s1.t, s1.q, s1.dq, s1.tau).status, NdoStatus::kOk);
}

TEST_F(NdoStatusTest, GarbageNeverReachesTheOutput) {
  // Random mixtures of NaN, Inf, huge and valid values: every output stays finite, and every output
  // of a faulty sample equals the previous output.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, 5);
  const double values[] = {kNan, kInf, -kInf, 1e300, -1e9, 0.0};
  Ndo2::Output previous = ndo_.output();
  for (int k = 0; k < 2000; ++k) {
    const Sample& s = samples_[k % samples_.size()];
    Eigen::Vector2d q = s.q, dq = s.dq, tau = s.tau;
    if (k % 3 == 0) q(k % 2) = values[pick(rng)];
    if (k % 5 == 0) dq(k % 2) = values[pick(rng)];
    if (k % 7 == 0) tau(k % 2) = values[pick(rng)];
    const Ndo2::Output& out = ndo_.Step(q, dq, tau);
    ASSERT_TRUE(out.tau_d_hat.allFinite() && out.tau_fri_hat.allFinite() && out.tau_int_hat.allFinite());
    if (out.status & NdoStatus::kFaultMask) {
      EXPECT_EQ(out.tau_int_hat, previous.tau_int_hat);
    }
    previous = out;
  }
}

TEST(NdoDynamicSize, WrongSizedInputIsASanityFault) {
  const RobotModel model = Wg2();
  NdoXd ndo(testing::SampledGains(model, kOmegaMax));
  const Eigen::VectorXd three = Eigen::VectorXd::Zero(3), two = Eigen::VectorXd::Zero(2);
  const NdoXd::Output& out = ndo.Step(three, two, two);
  EXPECT_TRUE(out.status & NdoStatus::kInputOutOfRange);
  EXPECT_EQ(out.tau_int_hat.size(), 2);
}

TEST(NdoDynamicSize, AgreesWithTheFixedSizeObserver) {
  const RobotModel model = Wg2();
  const Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  Ndo2 fixed(testing::NdoTestAccess::Gains(model, cert));
  NdoXd dynamic(testing::NdoTestAccess::Gains(model, cert));
  const std::vector<Sample> samples =
      ExactSignals(model, cert.rate_hz, 1.0, [](double t) { return Eigen::Vector2d(std::sin(t), 0.1); });
  for (const Sample& s : samples) {
    const Ndo2::Output& a = fixed.Step(s.t, s.q, s.dq, s.tau);
    const NdoXd::Output& b = dynamic.Step(s.t, Eigen::VectorXd(s.q), Eigen::VectorXd(s.dq),
                                          Eigen::VectorXd(s.tau));
    ASSERT_EQ(a.status, b.status);
    ASSERT_LT((Eigen::VectorXd(a.tau_int_hat) - b.tau_int_hat).norm(), kRoundingTolerance);
  }
}

class NdoPlacement : public ::testing::TestWithParam<FrictionPlacement> {};

TEST_P(NdoPlacement, ResetStartsTauDHatAtTheGivenValue) {
  const RobotModel model = Wg2();
  Ndo2 ndo(testing::SampledGains(model, kOmegaMax), WithPlacement(GetParam()));
  const std::vector<Sample> samples =
      ExactSignals(model, 1000.0, 0.05, [](double) { return Eigen::Vector2d(0.1, 0.2); });
  for (int k = 0; k < 20; ++k) ndo.Step(samples[k].q, samples[k].dq, samples[k].tau);
  const Eigen::Vector2d start(-0.3, 0.07);
  ndo.Reset(start);
  EXPECT_EQ(ndo.output().status, NdoStatus::kNotInitialised);
  EXPECT_EQ(ndo.output().tau_d_hat, start);
  const Sample& s = samples[20];
  const Ndo2::Output& out = ndo.Step(s.q, s.dq, s.tau);
  EXPECT_EQ(out.status, NdoStatus::kOk);
  EXPECT_LT((out.tau_d_hat - start).norm(), kRoundingTolerance);
  ndo.Reset();
  EXPECT_LT(ndo.Step(s.q, s.dq, s.tau).tau_d_hat.norm(), kRoundingTolerance);
}

TEST_P(NdoPlacement, OutputsRelateThroughTheFrictionModel) {
  // docs/conventions.md section 6: tau_d_hat = tau_int_hat - tau_fri_hat(dq) in both placements, with tau_fri_hat
  // the model's friction at the measured dq.
  const RobotModel model = Wg2();
  NdoOptions options = WithPlacement(GetParam());
  options.friction_form = FrictionForm::kOriginal;
  Ndo2 ndo(testing::SampledGains(model, kOmegaMax), options);
  const std::vector<Sample> samples =
      ExactSignals(model, 1000.0, 2.0, [](double t) { return Eigen::Vector2d(0.1 * t, -0.1); });
  for (const Sample& s : samples) {
    const Ndo2::Output& out = ndo.Step(s.q, s.dq, s.tau);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(out.tau_fri_hat(i), FrictionTorque(model.joints[i].friction, FrictionForm::kOriginal, s.dq(i)));
    }
    EXPECT_LT((out.tau_d_hat - (out.tau_int_hat - out.tau_fri_hat)).norm(), kRoundingTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(Placements, NdoPlacement, kBothPlacements, PlacementName);

TEST(NdoPlacementEquivalence, WithoutFrictionBothPlacementsAgree) {
  const RobotModel model = Wg2WithoutFriction();
  const Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  Ndo2 a(testing::NdoTestAccess::Gains(model, cert), WithPlacement(FrictionPlacement::kInside));
  Ndo2 b(testing::NdoTestAccess::Gains(model, cert), WithPlacement(FrictionPlacement::kAfter));
  for (const Sample& s :
       ExactSignals(model, 1000.0, 1.0, [](double t) { return Eigen::Vector2d(std::cos(3 * t), 0.2); })) {
    EXPECT_EQ(a.Step(s.q, s.dq, s.tau).tau_int_hat, b.Step(s.q, s.dq, s.tau).tau_int_hat);
  }
}

TEST(NdoPlacementEquivalence, InsideEstimatesTheInteractionDirectly) {
  // With the true friction equal to the model's, "inside" converges to tau_int and "after" to
  // tau_d = tau_int - tau_fri(dq), each tracking its own target.
  const RobotModel model = Wg2();
  const Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  Ndo2 a(testing::NdoTestAccess::Gains(model, cert), WithPlacement(FrictionPlacement::kInside));
  Ndo2 b(testing::NdoTestAccess::Gains(model, cert), WithPlacement(FrictionPlacement::kAfter));
  const std::vector<Sample> samples =
      ExactSignals(model, 1000.0, 3.0, [](double) { return Eigen::Vector2d(0.15, -0.05); });
  double worst_inside = 0.0;
  for (const Sample& s : samples) {
    const Ndo2::Output& out = a.Step(s.q, s.dq, s.tau);
    b.Step(s.q, s.dq, s.tau);
    if (s.t > 1.0) worst_inside = std::max(worst_inside, (out.tau_int_hat - s.tau_int).norm());
  }
  std::printf("[ placement ] inside: max |tau_int_hat - tau_int| after 1 s = %.2e N*m\n", worst_inside);
  EXPECT_LT(worst_inside, 1e-3);
}

TEST(NdoConfiguration, RefusesBadOptionsAndMismatchedSizes) {
  const RobotModel model = Wg2();
  const CertifiedGains gains = testing::SampledGains(model, kOmegaMax);
  NdoOptions bad;
  bad.velocity_sanity_factor = 0.5;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("velocity_sanity_factor"), std::string::npos);
  EXPECT_THROW(Ndo2(gains, bad), std::invalid_argument);
  NdoOptions tolerance;
  tolerance.time_step_tolerance = 1.5;
  EXPECT_THROW(Ndo2(gains, tolerance), std::invalid_argument);
  // Beyond the jitter the discrete proof covers, though below one step.
  tolerance.time_step_tolerance = 2.0 * kTimeStepTolerance;
  EXPECT_FALSE(tolerance.IsValid(&why));
  EXPECT_NE(why.find("discrete proof"), std::string::npos) << why;
  tolerance.time_step_tolerance = kTimeStepTolerance;
  EXPECT_TRUE(tolerance.IsValid());
  // Smooth friction asked for, absent from the model.
  NdoOptions smooth;
  smooth.friction_form = FrictionForm::kSmooth;
  EXPECT_THROW(Ndo2(gains, smooth), std::invalid_argument);
  // A 3-joint certificate in a 2-joint observer.
  const RobotModel arm = testing::ThreeDofPrismaticArm();
  EXPECT_THROW(Ndo2(testing::SampledGains(arm, kOmegaMax)), std::invalid_argument);
  EXPECT_NO_THROW(NdoXd(testing::SampledGains(arm, kOmegaMax)));
}

TEST(NdoConfiguration, CertifiedGainsRefuseInconsistentNumbers) {
  const RobotModel model = Wg2();
  Certificate cert = testing::SampledCertificate(model, kOmegaMax);
  cert.rate_hz = 0.0;
  EXPECT_THROW(testing::NdoTestAccess::Gains(model, cert), std::invalid_argument);
  cert = testing::SampledCertificate(model, kOmegaMax);
  cert.Y(0, 1) = kNan;
  EXPECT_THROW(testing::NdoTestAccess::Gains(model, cert), std::invalid_argument);
  cert = testing::SampledCertificate(model, kOmegaMax);
  EXPECT_THROW(testing::NdoTestAccess::Gains(testing::ThreeDofPrismaticArm(), cert), std::invalid_argument);
}

TEST(NdoStatusNames, NameEveryBit) {
  EXPECT_EQ(NdoStatusToString(NdoStatus::kOk), "ok");
  EXPECT_EQ(NdoStatusToString(NdoStatus::kNonFiniteInput | NdoStatus::kNotInitialised),
            "non-finite-input|not-initialised");
  EXPECT_EQ(NdoStatusToString(NdoStatus::kOutsideWorkspace), "outside-workspace");
  EXPECT_EQ(NdoStatusToString(1u << 20), "unknown(1048576)");
}

TEST(NdoRate, LargeStepsStayStable) {
  // Backward Euler needs no step limit: at 50 Hz (h L up to 0.4) and 5 Hz (up to 4) the observer
  // still converges to a constant disturbance, monotonically. The robot holds still here, so that
  // no difference-quotient error of a fast motion blurs the figure.
  const RobotModel model = Wg2();
  const Chain2d chain = MakeChain<double, 2>(model);
  DynamicsData<double, 2> data(2);
  const Eigen::Vector2d q(0.3, -0.4), dq = Eigen::Vector2d::Zero(), d(0.2, 0.05);
  ComputeGravity(chain, q, &data);
  const Eigen::Vector2d tau = data.G - d;  // holding torque minus the user's push
  for (double rate : {50.0, 5.0}) {
    Ndo2 ndo(testing::SampledGains(model, kOmegaMax, rate));
    double previous = d.norm();
    for (int k = 0; k <= static_cast<int>(3.0 * rate); ++k) {
      const double e = (d - ndo.Step(k / rate, q, dq, tau).tau_int_hat).norm();
      EXPECT_LE(e, previous * (1.0 + 1e-12)) << rate << " Hz, step " << k;
      previous = e;
    }
    std::printf("[ large steps ] %g Hz: |e(3 s)| = %.2e N*m\n", rate, previous);
    EXPECT_LT(previous, 1e-3 * d.norm());
  }
}

}  // namespace
}  // namespace wg2
