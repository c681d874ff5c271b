// Properties the dynamics (observer/dynamics.h) must have whatever the implementation: the
// structure of the Euler-Lagrange equations (skew-symmetry of Mdot - 2C, symmetry of the
// Christoffel form, energy), WG2's symmetries, the textbook closed form of the planar two-link arm,
// and the forward kinematics against KDL. Each test computes its reference by another route.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/dense_eigen.h"
#include "observer/math/jet.h"
#include "observer/robot_model.h"
#include "tests/observer/dynamics_test_support.h"
#include "tests/testing/kdl_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2::testing {
namespace {

// The identities below hold exactly in real arithmetic; in double each side is a few hundred
// operations on terms of the size of the reference scale, so a correct implementation is within
// about 1e-15 of it. 1e-12 is three orders above that and far below any real defect (a wrong
// term is of the size of the scale itself).
constexpr double kIdentityTolerance = 1e-12;

constexpr int kInvariantStates = 300;

using DynamicsDataX = DynamicsData<double, Eigen::Dynamic>;

// ----------------------------------------------------------------------------------------------
// Structure of the Euler-Lagrange equations.

// Mdot - 2C is skew-symmetric, hence dq^T (Mdot - 2C) dq = 0 (docs/conventions.md section 6; the passivity
// property the observer's stability proof uses).
TEST(DynamicsInvariants, MdotMinusTwoCIsSkewSymmetric) {
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data(chain.dof());
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 21)) {
      ComputeDynamics(chain, s.q, s.dq, &data);
      const Eigen::MatrixXd S = data.Mdot - 2.0 * data.C;
      const double v = s.dq.cwiseAbs().maxCoeff();
      // Mdot and C are of size inertia * |dq|; the quadratic form of size inertia * |dq|^3.
      EXPECT_LE(RelativeError(S + S.transpose(), Eigen::MatrixXd::Zero(S.rows(), S.cols()),
                              scales.inertia * v),
                kIdentityTolerance)
          << model.name;
      EXPECT_LE(std::abs(s.dq.dot(S * s.dq)), kIdentityTolerance * scales.inertia * v * v * v)
          << model.name;
    }
  }
}

// C(q, x) y = C(q, y) x: the Christoffel form sum_ij Gamma_kij x_i y_j is symmetric in (x, y).
TEST(DynamicsInvariants, ChristoffelFormIsSymmetric) {
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data(chain.dof());
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    const std::vector<JointState> xs = RandomStates(model, kInvariantStates, kBeyondWorkspace, 22);
    const std::vector<JointState> ys = RandomStates(model, kInvariantStates, kBeyondWorkspace, 23);
    for (int k = 0; k < kInvariantStates; ++k) {
      const Eigen::VectorXd& q = xs[k].q;
      const Eigen::VectorXd& x = xs[k].dq;
      const Eigen::VectorXd& y = ys[k].dq;
      ComputeDynamics(chain, q, x, &data);
      const Eigen::VectorXd Cx_y = data.C * y;
      ComputeDynamics(chain, q, y, &data);
      const Eigen::VectorXd Cy_x = data.C * x;
      const double scale = scales.inertia * x.cwiseAbs().maxCoeff() * y.cwiseAbs().maxCoeff();
      EXPECT_LE(RelativeError(Cx_y, Cy_x, scale), kIdentityTolerance) << model.name;
    }
  }
}

// Our kinetic energy at s, 1/2 dq^T M(q) dq, equals `reference` (computed without our M) to
// kIdentityTolerance of the energy's scale, inertia |dq|_inf^2.
void ExpectKineticEnergy(const RobotModel& model, const ChainXd& chain, const JointState& s,
                         double reference, double inertia_scale, DynamicsDataX* data) {
  ComputeMassMatrix(chain, s.q, data);
  const double v = s.dq.cwiseAbs().maxCoeff();
  EXPECT_NEAR(0.5 * s.dq.dot(data->M * s.dq), reference, kIdentityTolerance * inertia_scale * v * v)
      << model.name;
}

// Kinetic energy by KDL: the twists of ChainFkSolverVel_recursive and each link's
// RigidBodyInertia. Neither M nor any Jacobian of ours is involved.
TEST(DynamicsInvariants, KineticEnergyMatchesKdlLinkTwists) {
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data(chain.dof());
    KdlOracle oracle(model);
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 24)) {
      ExpectKineticEnergy(model, chain, s, oracle.KineticEnergy(s.q, s.dq), scales.inertia, &data);
    }
  }
}

// Kinetic energy from the link poses alone: q(t) = q + t dq through ForwardKinematics in Jets
// gives each COM's velocity dp/dt and each link's angular velocity w from [w]x = dR/dt R^T;
// T = sum_i 1/2 m_i |v_i|^2 + 1/2 w_i^T R_i I_i R_i^T w_i.
TEST(DynamicsInvariants, KineticEnergyMatchesTimeDerivativeOfPoses) {
  for (const RobotModel& model : AllModels()) {
    DoubleAndJetChains<JetT> chains(model);
    auto& [chain, jet_chain, data, jet_data] = chains;
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 25)) {
      ForwardKinematics(jet_chain, JetsAlongDq(s.q, s.dq), &jet_data);
      double energy = 0.0;
      for (int i = 0; i < chain.dof(); ++i) {
        Eigen::Vector3d v;
        Eigen::Matrix3d R, dR;
        for (int r = 0; r < 3; ++r) {
          v(r) = jet_data.com[i](r).v(0);
          for (int c = 0; c < 3; ++c) {
            R(r, c) = jet_data.rotation[i](r, c).a;
            dR(r, c) = jet_data.rotation[i](r, c).v(0);
          }
        }
        const Eigen::Matrix3d W = dR * R.transpose();  // [w]x
        const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
        const JointSpec& joint = model.joints[i];
        Eigen::Matrix3d inertia;
        inertia << joint.link.ixx, joint.link.ixy, joint.link.ixz,  //
            joint.link.ixy, joint.link.iyy, joint.link.iyz,         //
            joint.link.ixz, joint.link.iyz, joint.link.izz;
        // The body's axes: a placed joint's chain frame is turned by A(u) from them (observer/chain.h).
        if (joint.placement) R = (R * internal::AxisAlignment<double>(joint.placement->axis).transpose()).eval();
        energy +=
            0.5 * joint.link.mass * v.squaredNorm() + 0.5 * w.dot(R * inertia * R.transpose() * w);
        energy += 0.5 * joint.armature * s.dq(i) * s.dq(i);  // the rotor, turning with joint i
      }
      ExpectKineticEnergy(model, chain, s, energy, scales.inertia, &data);
    }
  }
}

// G = dP/dq with P(q) = -sum_i m_i g . p_i(q), the COM positions of ForwardKinematics
// differentiated by Jets.
TEST(DynamicsInvariants, GravityIsTheGradientOfThePotentialEnergy) {
  for (const RobotModel& model : AllModels()) {
    DoubleAndJetChains<JetQ> chains(model);
    auto& [chain, jet_chain, data, jet_data] = chains;
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    const Eigen::Vector3d g(model.gravity[0], model.gravity[1], model.gravity[2]);
    ASSERT_LE(chain.dof(), kMaxDof);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 26)) {
      ForwardKinematics(jet_chain, JetsOfQ(s.q), &jet_data);
      JetQ potential(0.0);
      for (int i = 0; i < chain.dof(); ++i) {
        const double m = model.joints[i].link.mass;
        for (int r = 0; r < 3; ++r) potential -= JetQ(m * g(r)) * jet_data.com[i](r);
      }
      const Eigen::VectorXd gradient = potential.v.head(chain.dof());
      ComputeGravity(chain, s.q, &data);
      EXPECT_LE(RelativeError(data.G, gradient, scales.gravity), kIdentityTolerance) << model.name;
    }
  }
}

// M = M^T > 0 over the workspace: on a 41 x 41 grid of WG2's q box, and at random states of the
// other models' boxes (their first joint leaves M unchanged, the others are sampled).
TEST(DynamicsInvariants, MassMatrixIsSymmetricPositiveDefiniteOverTheWorkspace) {
  auto expect_spd = [](const RobotModel& model, const Eigen::MatrixXd& M, double inertia_scale) {
    EXPECT_LE(RelativeError(M, M.transpose(), inertia_scale), kIdentityTolerance) << model.name;
    const Eigen::VectorXd eigenvalues = SymmetricEigen(M, Eigen::EigenvaluesOnly).eigenvalues();
    EXPECT_GT(eigenvalues.minCoeff(), 0.0) << model.name << " M =\n" << M;
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success) << model.name;
  };
  const RobotModel wg2 = Wg2ModelFromSpec();
  const Chain2d chain = MakeChain<double, 2>(wg2);
  DynamicsData<double, 2> data(2);
  const double wg2_inertia = ScalesOf(wg2, 1.0).inertia;
  constexpr int kGrid = 41;
  for (int a = 0; a < kGrid; ++a) {
    for (int b = 0; b < kGrid; ++b) {
      const double t1 = static_cast<double>(a) / (kGrid - 1),
                   t2 = static_cast<double>(b) / (kGrid - 1);
      const Eigen::Vector2d q(
          wg2.joints[0].q_min + t1 * (wg2.joints[0].q_max - wg2.joints[0].q_min),
          wg2.joints[1].q_min + t2 * (wg2.joints[1].q_max - wg2.joints[1].q_min));
      ComputeMassMatrix(chain, q, &data);
      expect_spd(wg2, data.M, wg2_inertia);
    }
  }
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain_x = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data_x(chain_x.dof());
    const double inertia = ScalesOf(model, 1.0).inertia;
    for (const JointState& s : RandomStates(model, kInvariantStates, 1.0, 27)) {
      ComputeMassMatrix(chain_x, s.q, &data_x);
      expect_spd(model, data_x.M, inertia);
    }
  }
}

// ----------------------------------------------------------------------------------------------
// WG2's symmetries.

// d1 shifts the whole chain along z0, which is joint 1's axis and perpendicular to gravity (docs/conventions.md
// sections 1 and 3): neither the kinetic nor the potential energy changes, nor do M, C, G, Mdot.
// The armature is what makes a geared arm's M well conditioned (issue 14's figures): on the PUMA 560
// example, lambda(M) spreads over about 31 with it and about 1e5 without (wg2-model check's grid).
TEST(DynamicsInvariants, Puma560ArmatureConditionsTheMassMatrix) {
  RobotModel with = Puma560Example(), without = with;
  for (JointSpec& j : without.joints) j.armature = 0.0;
  const auto worst_ratio = [](const RobotModel& model) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data(chain.dof());
    double ratio = 0.0;
    for (const JointState& s : RandomStates(model, kInvariantStates, 1.0, 33)) {
      ComputeMassMatrix(chain, s.q, &data);
      const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(data.M).eigenvalues();
      ratio = std::max(ratio, eig.maxCoeff() / eig.minCoeff());
    }
    return ratio;
  };
  const double ratio_with = worst_ratio(with), ratio_without = worst_ratio(without);
  std::printf("[ puma560 ] worst cond(M) over %d workspace states: %.4g with armature, %.4g without\n",
              kInvariantStates, ratio_with, ratio_without);
  EXPECT_LT(ratio_with, 35.0);
  EXPECT_GT(ratio_without, 1e4);
}

// lambda_min(M(q)) >= min armature (observer/robot_model.h, ArmatureLowerBound): never crossed at
// states beyond the workspace, within 1% of the PUMA's smallest sampled eigenvalue; none claimed
// without armature on every joint, or for a link whose inertia is not positive definite.
TEST(DynamicsInvariants, ArmatureBoundsTheSmallestEigenvalueOfM) {
  const RobotModel puma = Puma560Example();
  const double floor = ArmatureLowerBound(puma);
  ASSERT_GT(floor, 0.0);
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(puma);
  DynamicsDataX data(chain.dof());
  double smallest = std::numeric_limits<double>::infinity();
  for (const JointState& s : RandomStates(puma, kInvariantStates, kBeyondWorkspace, 34)) {
    ComputeMassMatrix(chain, s.q, &data);
    smallest = std::min(smallest, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(data.M).eigenvalues()(0));
  }
  EXPECT_LE(floor, smallest);
  EXPECT_GT(floor, 0.99 * smallest);
  RobotModel one_without = puma;
  one_without.joints[2].armature = 0.0;
  EXPECT_EQ(ArmatureLowerBound(one_without), 0.0);
  RobotModel flat = puma;
  flat.joints[3].link.izz = 0.0;  // positive semidefinite at best: no claim
  EXPECT_EQ(ArmatureLowerBound(flat), 0.0);
  EXPECT_EQ(ArmatureLowerBound(Wg2ModelFromSpec()), 0.0);
}

// The largest change of M(q) entries when the last joint alone moves, relative to max |M|, over
// random states beyond the workspace and several moves of q_n.
double LastJointEffectOnM(const RobotModel& model) {
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsDataX data(chain.dof()), moved(chain.dof());
  double worst = 0.0;
  for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 35)) {
    ComputeMassMatrix(chain, s.q, &data);
    for (const double shift : {0.3, -1.1, 2.5}) {
      Eigen::VectorXd q = s.q;
      q(q.size() - 1) += shift;
      ComputeMassMatrix(chain, q, &moved);
      worst = std::max(worst, (moved.M - data.M).cwiseAbs().maxCoeff() / data.M.cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

// MassIndependentOfLastJoint (observer/robot_model.h): claimed for the PUMA 560, whose flange (link 6)
// is symmetric about z_5, and then M does not move with q_6 (to rounding); not claimed, and M does
// move, when the COM leaves the axis or the inertia loses its symmetry; not claimed for a tilted
// axis (alpha != 0) or a prismatic last joint.
TEST(DynamicsInvariants, MassIsIndependentOfTheLastJointExactlyWhenItsLinkIsSymmetric) {
  const RobotModel puma = Puma560Example();
  ASSERT_TRUE(MassIndependentOfLastJoint(puma));
  EXPECT_LT(LastJointEffectOnM(puma), 1e-14);
  RobotModel off_axis = puma;
  off_axis.joints[5].link.com[1] = 0.01;
  EXPECT_FALSE(MassIndependentOfLastJoint(off_axis));
  EXPECT_GT(LastJointEffectOnM(off_axis), 1e-6);
  RobotModel lopsided = puma;
  lopsided.joints[5].link.ixx = 2.0 * lopsided.joints[5].link.iyy;
  EXPECT_FALSE(MassIndependentOfLastJoint(lopsided));
  EXPECT_GT(LastJointEffectOnM(lopsided), 1e-6);
  RobotModel tilted = puma;
  tilted.joints[5].dh.alpha = 0.1;
  EXPECT_FALSE(MassIndependentOfLastJoint(tilted));
  RobotModel sliding = puma;
  sliding.joints[5].type = JointType::kPrismatic;
  EXPECT_FALSE(MassIndependentOfLastJoint(sliding));
}

TEST(DynamicsInvariants, Wg2DynamicsDoNotDependOnD1) {
  const RobotModel wg2 = Wg2ModelFromSpec();
  const Chain2d chain = MakeChain<double, 2>(wg2);
  DynamicsData<double, 2> reference(2), data(2);
  const ReferenceScales scales = ScalesOf(wg2, kBeyondWorkspace);
  for (const double d1 : {0.0, -0.3, 0.5, 2.0}) {
    RobotModel moved = wg2;
    moved.joints[0].dh.d = d1;
    const Chain2d moved_chain = MakeChain<double, 2>(moved);
    for (const JointState& s : RandomStates(wg2, kInvariantStates, kBeyondWorkspace, 28)) {
      const Eigen::Vector2d q = s.q, dq = s.dq;
      ComputeDynamics(chain, q, dq, &reference);
      ComputeDynamics(moved_chain, q, dq, &data);
      const double v = dq.cwiseAbs().maxCoeff();
      EXPECT_LE(RelativeError(data.M, reference.M, scales.inertia), kIdentityTolerance) << d1;
      EXPECT_LE(RelativeError(data.Mdot, reference.Mdot, scales.inertia * v), kIdentityTolerance);
      EXPECT_LE(RelativeError(data.C, reference.C, scales.inertia * v), kIdentityTolerance);
      EXPECT_LE(RelativeError(data.G, reference.G, scales.gravity), kIdentityTolerance) << d1;
    }
  }
}

// Turning the whole chain about joint 1's axis changes no distance or relative orientation, so M
// does not depend on q1 (true of any serial chain's first joint): dM/dq1 = 0.
TEST(DynamicsInvariants, Wg2MassMatrixDoesNotDependOnQ1) {
  const RobotModel wg2 = Wg2ModelFromSpec();
  const Chain2d chain = MakeChain<double, 2>(wg2);
  DynamicsData<double, 2> reference(2), data(2);
  const double inertia = ScalesOf(wg2, kBeyondWorkspace).inertia;
  for (const JointState& s : RandomStates(wg2, kInvariantStates, kBeyondWorkspace, 29)) {
    ComputeMassMatrixDerivatives(chain, Eigen::Vector2d(0.0, s.q(1)), &reference);
    ComputeMassMatrixDerivatives(chain, Eigen::Vector2d(s.q), &data);
    EXPECT_LE(RelativeError(data.M, reference.M, inertia), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.dM_dq[0], Eigen::Matrix2d::Zero(), inertia), kIdentityTolerance);
  }
}

// Link 1 only ever turns about joint 1's axis, which in frame {1} is -y1 (alpha1 = -pi/2) through
// the origin (a1 = 0): of its mass properties only Iyy, the mass and the COM's x and z enter the
// dynamics. Changing the others (within physical inertias) changes nothing, which is also why they
// cannot be identified from joint data.
TEST(DynamicsInvariants, Wg2DynamicsSeeOnlyIyyAndTheOffAxisComOfLink1) {
  const RobotModel wg2 = Wg2ModelFromSpec();
  RobotModel changed = wg2;
  LinkInertia& link1 = changed.joints[0].link;
  link1.ixx = 0.09;
  link1.izz = 0.08;
  link1.ixy = 0.004;
  link1.iyz = -0.002;
  link1.ixz = 0.01;
  link1.com[1] = -0.03;
  ASSERT_TRUE(ValidateRobotModel(changed).empty());
  const Chain2d chain = MakeChain<double, 2>(wg2);
  const Chain2d changed_chain = MakeChain<double, 2>(changed);
  DynamicsData<double, 2> reference(2), data(2);
  const ReferenceScales scales = ScalesOf(wg2, kBeyondWorkspace);
  for (const JointState& s : RandomStates(wg2, kInvariantStates, kBeyondWorkspace, 32)) {
    const Eigen::Vector2d q = s.q, dq = s.dq;
    ComputeDynamics(chain, q, dq, &reference);
    ComputeDynamics(changed_chain, q, dq, &data);
    EXPECT_LE(RelativeError(data.M, reference.M, scales.inertia), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.C_dq, reference.C_dq, scales.Coriolis(dq)), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.G, reference.G, scales.gravity), kIdentityTolerance);
  }
  // Whereas Iyy does enter: the test can fail.
  RobotModel iyy = wg2;
  iyy.joints[0].link.iyy *= 1.1;
  const Chain2d iyy_chain = MakeChain<double, 2>(iyy);
  ComputeMassMatrix(chain, Eigen::Vector2d(0.2, 0.3), &reference);
  ComputeMassMatrix(iyy_chain, Eigen::Vector2d(0.2, 0.3), &data);
  EXPECT_GT(RelativeError(data.M, reference.M, scales.inertia), 1e3 * kIdentityTolerance);
}

// ----------------------------------------------------------------------------------------------
// Closed form: the planar two-link arm (Spong, Hutchinson and Vidyasagar, sec. 7.4.1).

TEST(DynamicsInvariants, PlanarTwoLinkArmMatchesTheTextbookClosedForm) {
  const PlanarArmParameters p;
  const RobotModel model = PlanarTwoLinkArm(p);
  const Chain2d chain = MakeChain<double, 2>(model);
  DynamicsData<double, 2> data(2);
  const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
  for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 30)) {
    const double q1 = s.q(0), q2 = s.q(1), dq1 = s.dq(0), dq2 = s.dq(1);
    const double c2 = std::cos(q2), s2 = std::sin(q2);
    Eigen::Matrix2d M;
    M(0, 0) = p.m1 * p.lc1 * p.lc1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) +
              p.I1 + p.I2;
    M(0, 1) = M(1, 0) = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.I2;
    M(1, 1) = p.m2 * p.lc2 * p.lc2 + p.I2;
    const double h = -p.m2 * p.l1 * p.lc2 * s2;
    Eigen::Matrix2d C;
    C << h * dq2, h * dq2 + h * dq1,  //
        -h * dq1, 0.0;
    // dM11/dq2 = 2h, dM12/dq2 = h, everything else constant.
    Eigen::Matrix2d Mdot;
    Mdot << 2 * h * dq2, h * dq2,  //
        h * dq2, 0.0;
    const Eigen::Vector2d G(
        (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * std::cos(q1) + p.m2 * p.lc2 * p.g * std::cos(q1 + q2),
        p.m2 * p.lc2 * p.g * std::cos(q1 + q2));
    const Eigen::Vector2d q = s.q, dq = s.dq;
    ComputeDynamics(chain, q, dq, &data);
    const double v = dq.cwiseAbs().maxCoeff();
    EXPECT_LE(RelativeError(data.M, M, scales.inertia), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.C, C, scales.inertia * v), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.Mdot, Mdot, scales.inertia * v), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.C_dq, C * dq, scales.Coriolis(dq)), kIdentityTolerance);
    EXPECT_LE(RelativeError(data.G, G, scales.gravity), kIdentityTolerance);
  }
}

// ComputeObserverTerms' composite-body path against the Jacobian and Christoffel form: M, G and C dq to
// rounding, on every test model (revolute and prismatic joints, placed ones, armature) and the PUMA.
TEST(DynamicsInvariants, ObserverTermsEqualTheFullDynamics) {
  std::vector<RobotModel> models = AllModels();
  models.push_back(Puma560Example());
  for (const RobotModel& model : models) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX full(chain.dof()), terms(chain.dof());
    const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 47)) {
      ComputeDynamics(chain, s.q, s.dq, &full);
      // The composite-body path itself, also on the two-joint models (where ComputeObserverTerms
      // takes the Jacobian form).
      ForwardPoses(chain, s.q, &terms);
      internal::AccumulateCompositeBodyTerms(chain, s.dq, &terms);
      EXPECT_LE((terms.M - full.M).cwiseAbs().maxCoeff(), 1e-13 * scales.inertia) << model.name;
      EXPECT_LE((terms.G - full.G).cwiseAbs().maxCoeff(), 1e-13 * scales.gravity) << model.name;
      EXPECT_LE((terms.C_dq - full.C_dq).cwiseAbs().maxCoeff(), 1e-13 * scales.Coriolis(s.dq)) << model.name;
      ComputeObserverTerms(chain, s.q, s.dq, &terms);
      EXPECT_LE((terms.C_dq - full.C_dq).cwiseAbs().maxCoeff(), 1e-13 * scales.Coriolis(s.dq)) << model.name;
    }
  }
}

// ----------------------------------------------------------------------------------------------
// Forward kinematics against KDL's ChainFkSolverPos_recursive.

// Frames, to this many metres and radians: a chain of a few 3x3 products of order-1 numbers.
constexpr double kPoseTolerance = 1e-13;

TEST(DynamicsInvariants, ForwardKinematicsMatchesKdlFrames) {
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsDataX data(chain.dof());
    KdlOracle oracle(model);
    for (const JointState& s : RandomStates(model, kInvariantStates, kBeyondWorkspace, 31)) {
      ForwardKinematics(chain, s.q, &data);
      const std::vector<Eigen::Isometry3d> frames = oracle.LinkFrames(s.q);
      for (int i = 0; i < chain.dof(); ++i) {
        const JointSpec& joint = model.joints[i];
        // A placed joint's chain frame is its body frame turned by the axis alignment A(u)
        // (observer/chain.h), so that the joint moves about its z.
        const Eigen::Matrix3d alignment = joint.placement
                                              ? internal::AxisAlignment<double>(joint.placement->axis)
                                              : Eigen::Matrix3d::Identity();
        EXPECT_LE((data.rotation[i] - frames[i].linear() * alignment).cwiseAbs().maxCoeff(), kPoseTolerance)
            << model.name << " frame " << i + 1;
        EXPECT_LE((data.origin[i] - frames[i].translation()).cwiseAbs().maxCoeff(), kPoseTolerance)
            << model.name << " frame " << i + 1;
        const Eigen::Vector3d com_local(joint.link.com[0], joint.link.com[1], joint.link.com[2]);
        EXPECT_LE((data.com[i] - frames[i] * com_local).cwiseAbs().maxCoeff(), kPoseTolerance)
            << model.name << " link " << i + 1;
        // Joint i moves along direction_i z_{i-1} (DH), or along its axis in its placed frame.
        const Eigen::Matrix3d parent = i == 0 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity()) : Eigen::Matrix3d(frames[i - 1].linear());
        Eigen::Vector3d expected_axis = joint.direction * parent.col(2);
        if (joint.placement) {
          const auto& r = joint.placement->rotation;
          const Eigen::Matrix3d placement =
              (Eigen::Matrix3d() << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]).finished();
          expected_axis = parent * placement * Eigen::Vector3d(joint.placement->axis.data());
        }
        EXPECT_LE((data.axis[i] - expected_axis).cwiseAbs().maxCoeff(), kPoseTolerance)
            << model.name << " joint " << i + 1;
      }
    }
  }
}

}  // namespace
}  // namespace wg2::testing
