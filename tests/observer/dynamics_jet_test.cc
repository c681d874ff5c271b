// The derivatives the dynamics compute in closed form (dM/dq_k, Mdot) against automatic
// differentiation of M itself (the same templated code run on ceres::Jet) and against central
// differences; and the fixed-size and dynamic-size instantiations against each other, in double
// and in Jets.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/jet.h"
#include "observer/robot_model.h"
#include "tests/observer/dynamics_test_support.h"
#include "tests/testing/test_models.h"

namespace wg2::testing {
namespace {

// dM/dq_k and Mdot in closed form against the Jet derivative of M: both are exact derivatives
// evaluated in double, so they differ by rounding only (see dynamics_invariants_test.cc).
constexpr double kDerivativeTolerance = 1e-12;

// Central differences with step h have truncation error h^2/6 |M'''| and rounding error
// eps |M| / h; with M's derivatives of the size of M itself (angles in rad, lengths below 1 m),
// h = 1e-5 makes both about 1e-10 relative. 1e-8 is two orders above that.
constexpr double kCentralDifferenceStep = 1e-5;
constexpr double kCentralDifferenceTolerance = 1e-8;

// The same instantiation at a different size sums the same terms in the same order, but Eigen may
// vectorize fixed and dynamic sizes differently: allow a few eps of the scale.
constexpr double kSizeVariantTolerance = 1e-14;

constexpr int kJetStates = 200;

// Entry (r, c) of derivative k of a matrix of Jets.
template <int K>
Eigen::MatrixXd JetDerivative(
    const Eigen::Matrix<ceres::Jet<double, K>, Eigen::Dynamic, Eigen::Dynamic>& x, int k) {
  Eigen::MatrixXd d(x.rows(), x.cols());
  for (int r = 0; r < x.rows(); ++r) {
    for (int c = 0; c < x.cols(); ++c) d(r, c) = x(r, c).v(k);
  }
  return d;
}

TEST(DynamicsJet, MassMatrixDerivativesMatchJetAutodiff) {
  for (const RobotModel& model : AllModels()) {
    DoubleAndJetChains<JetQ> chains(model);
    auto& [chain, jet_chain, data, jet_data] = chains;
    const double inertia = ScalesOf(model, kBeyondWorkspace).inertia;
    const int n = chain.dof();
    ASSERT_LE(n, kMaxDof);
    for (const JointState& s : RandomStates(model, kJetStates, kBeyondWorkspace, 41)) {
      ComputeMassMatrixDerivatives(chain, s.q, &data);
      ComputeMassMatrix(jet_chain, JetsOfQ(s.q), &jet_data);
      for (int k = 0; k < n; ++k) {
        EXPECT_LE(RelativeError(data.dM_dq[k], JetDerivative(jet_data.M, k), inertia),
                  kDerivativeTolerance)
            << model.name << " dM/dq" << k + 1;
      }
    }
  }
}

TEST(DynamicsJet, MassMatrixDerivativesMatchCentralDifferences) {
  for (const RobotModel& model : AllModels()) {
    const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
    DynamicsData<double, Eigen::Dynamic> data(chain.dof()), plus(chain.dof()), minus(chain.dof());
    const double inertia = ScalesOf(model, kBeyondWorkspace).inertia;
    const int n = chain.dof();
    for (const JointState& s : RandomStates(model, kJetStates, kBeyondWorkspace, 42)) {
      ComputeMassMatrixDerivatives(chain, s.q, &data);
      for (int k = 0; k < n; ++k) {
        const Eigen::VectorXd step = kCentralDifferenceStep * Eigen::VectorXd::Unit(n, k);
        ComputeMassMatrix(chain, Eigen::VectorXd(s.q + step), &plus);
        ComputeMassMatrix(chain, Eigen::VectorXd(s.q - step), &minus);
        const Eigen::MatrixXd difference = (plus.M - minus.M) / (2 * kCentralDifferenceStep);
        EXPECT_LE(RelativeError(data.dM_dq[k], difference, inertia), kCentralDifferenceTolerance)
            << model.name << " dM/dq" << k + 1;
      }
    }
  }
}

// Mdot = dM(q + t dq)/dt at t = 0: one Jet direction along dq, no partial derivatives involved.
TEST(DynamicsJet, MdotMatchesJetTimeDerivativeAlongDq) {
  for (const RobotModel& model : AllModels()) {
    DoubleAndJetChains<JetT> chains(model);
    auto& [chain, jet_chain, data, jet_data] = chains;
    const double inertia = ScalesOf(model, kBeyondWorkspace).inertia;
    for (const JointState& s : RandomStates(model, kJetStates, kBeyondWorkspace, 43)) {
      ComputeDynamics(chain, s.q, s.dq, &data);
      ComputeMassMatrix(jet_chain, JetsAlongDq(s.q, s.dq), &jet_data);
      EXPECT_LE(RelativeError(data.Mdot, JetDerivative(jet_data.M, 0),
                              inertia * s.dq.cwiseAbs().maxCoeff()),
                kDerivativeTolerance)
          << model.name;
    }
  }
}

// The fixed-size N = 2 path and the Eigen::Dynamic path give the same results, in double.
void ExpectFixedAndDynamicAgree(const RobotModel& model) {
  const Chain2d fixed_chain = MakeChain<double, 2>(model);
  const ChainXd dynamic_chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, 2> fixed(2);
  DynamicsData<double, Eigen::Dynamic> dynamic(2);
  const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
  for (const JointState& s : RandomStates(model, kJetStates, kBeyondWorkspace, 44)) {
    const Eigen::Vector2d q = s.q, dq = s.dq;
    ComputeDynamics(fixed_chain, q, dq, &fixed);
    ComputeDynamics(dynamic_chain, s.q, s.dq, &dynamic);
    const double v = dq.cwiseAbs().maxCoeff();
    EXPECT_LE(RelativeError(fixed.M, dynamic.M, scales.inertia), kSizeVariantTolerance);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(RelativeError(fixed.dM_dq[k], dynamic.dM_dq[k], scales.inertia),
                kSizeVariantTolerance);
    }
    EXPECT_LE(RelativeError(fixed.Mdot, dynamic.Mdot, scales.inertia * v), kSizeVariantTolerance);
    EXPECT_LE(RelativeError(fixed.C, dynamic.C, scales.inertia * v), kSizeVariantTolerance);
    EXPECT_LE(RelativeError(fixed.C_dq, dynamic.C_dq, scales.Coriolis(dq)), kSizeVariantTolerance);
    EXPECT_LE(RelativeError(fixed.G, dynamic.G, scales.gravity), kSizeVariantTolerance);
  }
}

TEST(DynamicsJet, FixedAndDynamicSizeAgreeInDouble) {
  ExpectFixedAndDynamicAgree(Wg2ModelFromSpec());
  ExpectFixedAndDynamicAgree(FastHeavyArm());
  ExpectFixedAndDynamicAgree(PlanarTwoLinkArm());
}

// The whole of ComputeDynamics compiles for Jets at N = 2 and at Eigen::Dynamic, and the two agree
// in values and derivatives; the values also equal the double computation.
TEST(DynamicsJet, FixedAndDynamicSizeAgreeInJets) {
  using Jet2 = ceres::Jet<double, 2>;
  const RobotModel model = Wg2ModelFromSpec();
  const ChainTpl<Jet2, 2> fixed_chain = MakeChain<Jet2, 2>(model);
  const ChainTpl<Jet2, Eigen::Dynamic> dynamic_chain = MakeChain<Jet2, Eigen::Dynamic>(model);
  const Chain2d double_chain = MakeChain<double, 2>(model);
  DynamicsData<Jet2, 2> fixed(2);
  DynamicsData<Jet2, Eigen::Dynamic> dynamic(2);
  DynamicsData<double, 2> reference(2);
  const ReferenceScales scales = ScalesOf(model, kBeyondWorkspace);
  for (const JointState& s : RandomStates(model, kJetStates, kBeyondWorkspace, 45)) {
    VectorN<Jet2, 2> q, dq;
    for (int i = 0; i < 2; ++i) {
      q(i) = Jet2(s.q(i), i);
      dq(i) = Jet2(s.dq(i));
    }
    const VectorN<Jet2, Eigen::Dynamic> q_x = q, dq_x = dq;
    ComputeDynamics(fixed_chain, q, dq, &fixed);
    ComputeDynamics(dynamic_chain, q_x, dq_x, &dynamic);
    ComputeDynamics(double_chain, Eigen::Vector2d(s.q), Eigen::Vector2d(s.dq), &reference);
    const double v = s.dq.cwiseAbs().maxCoeff();
    for (int r = 0; r < 2; ++r) {
      EXPECT_NEAR(fixed.G(r).a, reference.G(r), kSizeVariantTolerance * scales.gravity);
      EXPECT_NEAR(fixed.C_dq(r).a, reference.C_dq(r),
                  kSizeVariantTolerance * scales.Coriolis(s.dq));
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(fixed.G(r).v(k), dynamic.G(r).v(k), kSizeVariantTolerance * scales.gravity);
        EXPECT_NEAR(fixed.C_dq(r).v(k), dynamic.C_dq(r).v(k),
                    kSizeVariantTolerance * scales.Coriolis(s.dq));
      }
      for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(fixed.M(r, c).a, reference.M(r, c), kSizeVariantTolerance * scales.inertia);
        EXPECT_NEAR(fixed.Mdot(r, c).a, reference.Mdot(r, c),
                    kSizeVariantTolerance * scales.inertia * v);
        for (int k = 0; k < 2; ++k) {
          EXPECT_NEAR(fixed.M(r, c).v(k), dynamic.M(r, c).v(k),
                      kSizeVariantTolerance * scales.inertia);
          // The Jet derivative of M is dM/dq_k, which the double path has in closed form.
          EXPECT_NEAR(fixed.M(r, c).v(k), reference.dM_dq[k](r, c),
                      kDerivativeTolerance * scales.inertia);
        }
      }
    }
  }
}

}  // namespace
}  // namespace wg2::testing
