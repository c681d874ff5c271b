// The dynamics (observer/dynamics.h) against an independent implementation: KDL's ChainDynParam
// (Featherstone's CRBA for M, recursive Newton-Euler for C dq and G) on the same chains, built by
// tests/testing/kdl_oracle.cc. First the KDL conventions the oracle relies on are checked against
// closed forms, then M, C dq and G are compared at random states in and beyond the workspace, for a
// fixed joint count and for Eigen::Dynamic.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/robot_model.h"
#include "tests/observer/dynamics_test_support.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

using testing::JointState;
using testing::kBeyondWorkspace;
using testing::KdlDynamics;
using testing::KdlOracle;
using testing::RelativeError;

// Agreement with KDL, for each quantity x in {M, C dq, G} at each state:
//   |x_ours - x_KDL|_inf <= kKdlRelativeTolerance * max(|x_KDL|_inf, scale_x)
// (max norm over all entries). The floor scale_x is the quantity's own size over the run (KdlScales
// below), so that a state where it is (nearly) zero, an off-diagonal entry of M crossing zero, G at
// a balanced pose, C dq at small speed, is held to the rounding error of the terms both
// implementations sum rather than to a relative accuracy no floating-point sum can give. Two
// correct double-precision implementations that sum terms in a different order differ by a few
// hundred eps at most on chains this short; 1e-10 leaves room for that and for cancellation in
// near-singular states far outside the workspace, and is still six orders of magnitude below any
// modelling error (a wrong sign of a 1 kg*cm^2 product of inertia is a 1e-3 relative error on WG2).
constexpr double kKdlRelativeTolerance = 1e-10;

// Closed-form checks of KDL's conventions: a handful of operations on numbers of order 1.
constexpr double kConventionTolerance = 1e-14;

// Random states per comparison: enough to visit every quadrant of the joint space of a 3-DOF chain
// many times, few enough to keep the test fast.
constexpr int kStatesPerRun = 400;
// The certified workspace (1) and a box three times as wide (kBeyondWorkspace), reaching far outside it.
constexpr double kInWorkspace = 1.0;

// ----------------------------------------------------------------------------------------------
// KDL conventions (dependencies notes, "KDL conventions"), each against a closed form.

TEST(KdlConventions, RotationalInertiaTakesIxxIyyIzzIxyIxzIyz) {
  const KDL::RotationalInertia inertia(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
  // The tensor [[Ixx Ixy Ixz] [Ixy Iyy Iyz] [Ixz Iyz Izz]] = [[1 4 5] [4 2 6] [5 6 3]].
  const KDL::Vector col_x = inertia * KDL::Vector(1, 0, 0);
  const KDL::Vector col_y = inertia * KDL::Vector(0, 1, 0);
  const KDL::Vector col_z = inertia * KDL::Vector(0, 0, 1);
  EXPECT_EQ(col_x, KDL::Vector(1, 4, 5));
  EXPECT_EQ(col_y, KDL::Vector(4, 2, 6));
  EXPECT_EQ(col_z, KDL::Vector(5, 6, 3));
}

TEST(KdlConventions, FrameDhIsRzTzTxRx) {
  const double a = 0.3, alpha = -0.7, d = 0.2, theta = 1.1;
  const KDL::Frame expected = KDL::Frame(KDL::Rotation::RotZ(theta)) *
                              KDL::Frame(KDL::Vector(0, 0, d)) * KDL::Frame(KDL::Vector(a, 0, 0)) *
                              KDL::Frame(KDL::Rotation::RotX(alpha));
  EXPECT_TRUE(KDL::Equal(KDL::Frame::DH(a, alpha, d, theta), expected, kConventionTolerance));
}

TEST(KdlConventions, JointScaleMultipliesPositionAndVelocity) {
  const KDL::Joint rot(KDL::Joint::RotZ, -1.0, 0.0);
  EXPECT_TRUE(
      KDL::Equal(rot.pose(0.4), KDL::Frame(KDL::Rotation::RotZ(-0.4)), kConventionTolerance));
  EXPECT_TRUE(KDL::Equal(rot.twist(2.0), KDL::Twist(KDL::Vector::Zero(), KDL::Vector(0, 0, -2.0)),
                         kConventionTolerance));
  const KDL::Joint slide(KDL::Joint::TransZ, -1.0, 0.0);
  EXPECT_TRUE(
      KDL::Equal(slide.pose(0.4), KDL::Frame(KDL::Vector(0, 0, -0.4)), kConventionTolerance));
}

// One revolute joint about z0, tip frame Frame::DH(a, 0, 0, 0), point-like link at c in the tip
// frame with inertia Izz about its COM: M = m ((a + cx)^2 + cy^2) + Izz. A c measured from the
// joint instead of the tip, or an inertia about the tip origin, would give something else.
TEST(KdlConventions, RigidBodyInertiaIsAboutTheComWithComFromTheTipFrame) {
  const double m = 2.0, a = 0.5, cx = 0.1, cy = -0.2, cz = 0.3, izz = 0.05;
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(
      KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a, 0, 0, 0),
      KDL::RigidBodyInertia(m, KDL::Vector(cx, cy, cz), KDL::RotationalInertia(0.04, 0.03, izz))));
  KDL::ChainDynParam dynamics(chain, KDL::Vector(0, -9.81, 0));
  KDL::JntArray q(1);
  q(0) = 0.0;
  KDL::JntSpaceInertiaMatrix mass(1);
  ASSERT_GE(dynamics.JntToMass(q, mass), 0);
  EXPECT_NEAR(mass(0, 0), m * ((a + cx) * (a + cx) + cy * cy) + izz, kConventionTolerance);
}

// Same link at q = 0 with gravity -g y0: holding it takes the torque +m g (a + cx) about z0, so
// ChainDynParam takes the gravity vector itself and JntToGravity returns the holding torque G.
TEST(KdlConventions, ChainDynParamTakesGravityVectorAndReturnsHoldingTorque) {
  const double m = 2.0, a = 0.5, cx = 0.1, g = 9.81;
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(
      KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a, 0, 0, 0),
      KDL::RigidBodyInertia(m, KDL::Vector(cx, 0, 0), KDL::RotationalInertia(0.01, 0.01, 0.01))));
  KDL::ChainDynParam dynamics(chain, KDL::Vector(0, -g, 0));
  KDL::JntArray q(1), gravity(1);
  q(0) = 0.0;
  ASSERT_GE(dynamics.JntToGravity(q, gravity), 0);
  EXPECT_NEAR(gravity(0), m * g * (a + cx), 10 * kConventionTolerance);
}

// Spong's planar two-link arm: with h = -m2 l1 lc2 sin q2 the Coriolis/centrifugal vector is
// (h dq2^2 + 2 h dq1 dq2, -h dq1^2). JntToCoriolis returns that vector, without gravity.
TEST(KdlConventions, JntToCoriolisIsTheVectorCTimesDq) {
  const testing::PlanarArmParameters p;
  KdlOracle oracle(testing::PlanarTwoLinkArm(p));
  Eigen::VectorXd q(2), dq(2);
  q << 0.3, -1.1;
  dq << 0.7, -1.9;
  const double h = -p.m2 * p.l1 * p.lc2 * std::sin(q(1));
  const KdlDynamics kdl = oracle.Evaluate(q, dq);
  EXPECT_NEAR(kdl.C_dq(0), h * dq(1) * dq(1) + 2 * h * dq(0) * dq(1), kConventionTolerance);
  EXPECT_NEAR(kdl.C_dq(1), -h * dq(0) * dq(0), kConventionTolerance);
}

// ----------------------------------------------------------------------------------------------
// Agreement with KDL.

struct MaxErrors {
  double M = 0.0, C_dq = 0.0, G = 0.0;
  double Largest() const { return std::max({M, C_dq, G}); }
};

// The floors of the relative errors, from KDL's values over the run's states:
//   M:    max_s |M(q_s)|_inf [kg*m^2];  G: max_s |G(q_s)|_inf [N*m];
//   C dq: kappa |dq|_inf^2 with the Coriolis coefficient kappa = max_s |C(q_s, dq_s) dq_s|_inf /
//         |dq_s|_inf^2 [kg*m^2] (C dq is quadratic in dq, so the floor scales with the state's
//         speed).
// The largest terms either implementation sums are of these sizes, so its rounding error is a small
// multiple of eps times them. (Model-derived sizes such as sum m r^2 + tr I are far too large for
// WG2's C dq, whose terms are small differences: |dM/dt| is 4e-4 against |M| = 0.1.)
struct KdlScales {
  double M = 0.0, G = 0.0, coriolis_coefficient = 0.0;
  double Cdq(const Eigen::VectorXd& dq) const {
    const double v = dq.cwiseAbs().maxCoeff();
    return coriolis_coefficient * v * v;
  }
};

KdlScales ScalesOverRun(const std::vector<JointState>& states,
                        const std::vector<KdlDynamics>& kdl) {
  KdlScales scales;
  for (std::size_t s = 0; s < states.size(); ++s) {
    scales.M = std::max(scales.M, kdl[s].M.cwiseAbs().maxCoeff());
    scales.G = std::max(scales.G, kdl[s].G.cwiseAbs().maxCoeff());
    const double v = states[s].dq.cwiseAbs().maxCoeff();
    if (v > 0.0) {
      scales.coriolis_coefficient =
          std::max(scales.coriolis_coefficient, kdl[s].C_dq.cwiseAbs().maxCoeff() / (v * v));
    }
  }
  return scales;
}

// Our dynamics (fixed N or Eigen::Dynamic) against KDL at kStatesPerRun random states of the box
// stretched by `box_scale`. `oracle_model` builds KDL's chain, `model` ours: they differ only in
// the test that proves this comparison can fail.
template <int N>
MaxErrors CompareWithKdl(const RobotModel& model, const RobotModel& oracle_model, double box_scale,
                         std::uint64_t seed) {
  KdlOracle oracle(oracle_model);
  const ChainTpl<double, N> chain = MakeChain<double, N>(model);
  DynamicsData<double, N> data(chain.dof());
  const std::vector<JointState> states =
      testing::RandomStates(oracle_model, kStatesPerRun, box_scale, seed);
  std::vector<KdlDynamics> kdl;
  for (const JointState& state : states) kdl.push_back(oracle.Evaluate(state.q, state.dq));
  const KdlScales scales = ScalesOverRun(states, kdl);
  MaxErrors errors;
  for (std::size_t s = 0; s < states.size(); ++s) {
    const VectorN<double, N> q = states[s].q, dq = states[s].dq;
    ComputeDynamics(chain, q, dq, &data);
    errors.M = std::max(errors.M, RelativeError(data.M, kdl[s].M, scales.M));
    errors.C_dq =
        std::max(errors.C_dq, RelativeError(data.C_dq, kdl[s].C_dq, scales.Cdq(states[s].dq)));
    errors.G = std::max(errors.G, RelativeError(data.G, kdl[s].G, scales.G));
  }
  return errors;
}

template <int N>
void ExpectAgreesWithKdl(const RobotModel& model, double box_scale, std::uint64_t seed) {
  const MaxErrors errors = CompareWithKdl<N>(model, model, box_scale, seed);
  // The observed maxima go to the log (the report quotes them).
  std::printf("[ KDL max rel err ] %s N=%s box x%g: M %.3g  C_dq %.3g  G %.3g\n",
              model.name.c_str(), N == Eigen::Dynamic ? "Dynamic" : std::to_string(N).c_str(),
              box_scale, errors.M, errors.C_dq, errors.G);
  EXPECT_LE(errors.M, kKdlRelativeTolerance) << model.name;
  EXPECT_LE(errors.C_dq, kKdlRelativeTolerance) << model.name;
  EXPECT_LE(errors.G, kKdlRelativeTolerance) << model.name;
}

TEST(DynamicsKdl, Wg2FixedSizeMatchesInWorkspace) {
  ExpectAgreesWithKdl<2>(testing::Wg2ModelFromSpec(), kInWorkspace, 1);
}
TEST(DynamicsKdl, Wg2FixedSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<2>(testing::Wg2ModelFromSpec(), kBeyondWorkspace, 2);
}
TEST(DynamicsKdl, Wg2DynamicSizeMatchesInWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::Wg2ModelFromSpec(), kInWorkspace, 3);
}
TEST(DynamicsKdl, Wg2DynamicSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::Wg2ModelFromSpec(), kBeyondWorkspace, 4);
}
TEST(DynamicsKdl, ThreeDofPrismaticArmDynamicSizeMatchesInWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::ThreeDofPrismaticArm(), kInWorkspace, 5);
}
TEST(DynamicsKdl, ThreeDofPrismaticArmDynamicSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::ThreeDofPrismaticArm(), kBeyondWorkspace, 6);
}
TEST(DynamicsKdl, ThreeDofPrismaticArmFixedSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<3>(testing::ThreeDofPrismaticArm(), kBeyondWorkspace, 7);
}
TEST(DynamicsKdl, GearedThreeDofArmWithArmatureMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::GearedThreeDofArm(), kBeyondWorkspace, 12);
}
TEST(DynamicsKdl, Puma560ExampleMatchesInWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::Puma560Example(), kInWorkspace, 13);
}
TEST(DynamicsKdl, Puma560ExampleFixedSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<6>(testing::Puma560Example(), kBeyondWorkspace, 14);
}
TEST(DynamicsKdl, FastHeavyArmFixedSizeMatchesInWorkspace) {
  ExpectAgreesWithKdl<2>(testing::FastHeavyArm(), kInWorkspace, 8);
}
TEST(DynamicsKdl, FastHeavyArmFixedSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<2>(testing::FastHeavyArm(), kBeyondWorkspace, 9);
}
TEST(DynamicsKdl, FastHeavyArmDynamicSizeMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<Eigen::Dynamic>(testing::FastHeavyArm(), kBeyondWorkspace, 10);
}
TEST(DynamicsKdl, PlanarTwoLinkArmMatchesBeyondWorkspace) {
  ExpectAgreesWithKdl<2>(testing::PlanarTwoLinkArm(), kBeyondWorkspace, 11);
}

// The comparison can fail: one flipped sign in our copy of the model, each in a place a
// transcription or convention slip would put it, is seen far above the tolerance.
TEST(DynamicsKdl, ComparisonDetectsASignSlipInTheModel) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  // Link 2's Ixz, -2 kg*cm^2. (Link 1's products of inertia would not do: link 1 only ever turns
  // about joint 1's axis, which is -y1 in frame {1}, so of its tensor only Iyy enters M.)
  RobotModel product_of_inertia = wg2;
  product_of_inertia.joints[1].link.ixz = -product_of_inertia.joints[1].link.ixz;
  RobotModel direction = wg2;  // theta2 = +q2 - pi/2 instead of -q2 - pi/2
  direction.joints[1].direction = 1.0;
  RobotModel com = wg2;  // link 2's COM z, 53.3 mm
  com.joints[1].link.com[2] = -com.joints[1].link.com[2];
  RobotModel prismatic = testing::ThreeDofPrismaticArm();  // d2 = 0.15 + q2 instead of 0.15 - q2
  prismatic.joints[1].direction = 1.0;
  // Errors of order 1e-3 or more; 1e3 times the tolerance still leaves a wide margin.
  constexpr double kDetected = 1e3 * kKdlRelativeTolerance;
  EXPECT_GT((CompareWithKdl<2>(product_of_inertia, wg2, kInWorkspace, 12).M), kDetected);
  EXPECT_GT((CompareWithKdl<2>(direction, wg2, kInWorkspace, 13).Largest()), kDetected);
  EXPECT_GT((CompareWithKdl<2>(com, wg2, kInWorkspace, 14).G), kDetected);
  EXPECT_GT(
      (CompareWithKdl<Eigen::Dynamic>(prismatic, testing::ThreeDofPrismaticArm(), kInWorkspace, 15)
           .Largest()),
      kDetected);
}

}  // namespace
}  // namespace wg2
