// verify/workspace_tree.h: the enclosures of M and dM/dq_k over cells contain the double dynamics at
// every point of the cell, the centred form overestimates at second order, and the reduction that
// fixes q_1 is valid (M does not depend on q_1).
#include "verify/workspace_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::verify {
namespace {

constexpr int kCells = 40;
constexpr int kPointsPerCell = 25;
// M(q_1 + s, ...) = M(q) up to rounding: relative to |M|.
constexpr double kInvarianceTolerance = 1e-13;

std::vector<RobotModel> Models() {
  return {BuiltinWg2Model(), testing::ThreeDofPrismaticArm(), testing::FastHeavyArm(),
          testing::PlanarTwoLinkArm()};
}

Eigen::VectorXd Lo(const RobotModel& m) {
  Eigen::VectorXd v(m.dof());
  for (int i = 0; i < m.dof(); ++i) v(i) = m.joints[i].q_min;
  return v;
}
Eigen::VectorXd Hi(const RobotModel& m) {
  Eigen::VectorXd v(m.dof());
  for (int i = 0; i < m.dof(); ++i) v(i) = m.joints[i].q_max;
  return v;
}

TEST(WorkspaceTree, MassMatrixDoesNotDependOnTheFirstJoint) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const RobotModel& model : Models()) {
    for (const testing::JointState& s : testing::RandomStates(model, 50, 3.0, 22)) {
      Eigen::VectorXd shifted = s.q;
      shifted(0) += 5.0 * unit(rng);
      const Eigen::MatrixXd a = testing::MassMatrix(model, s.q);
      const Eigen::MatrixXd b = testing::MassMatrix(model, shifted);
      EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kInvarianceTolerance * a.cwiseAbs().maxCoeff())
          << model.name;
      const Eigen::MatrixXd da = testing::MassMatrixDot(model, s.q, s.dq);
      const Eigen::MatrixXd db = testing::MassMatrixDot(model, shifted, s.dq);
      EXPECT_LE((da - db).cwiseAbs().maxCoeff(), kInvarianceTolerance * (1.0 + da.cwiseAbs().maxCoeff()))
          << model.name;
    }
  }
}

// Random cells reached by random descents of the tree: every enclosure contains the double values
// at random points of the cell (with q_1 anywhere in its range), for M, dM/dq_k and affine
// functions of them at random velocities.
TEST(WorkspaceTree, EnclosuresContainTheDoubleDynamicsEverywhereInTheCell) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const RobotModel& model : Models()) {
    WorkspaceTree tree(model, Lo(model), Hi(model));
    const int n = model.dof();
    AffineMatrixFunction f;
    f.constant = ToInterval(Eigen::MatrixXd::Identity(n, n));
    f.mass_coefficient = -3.0;
    f.mdot_coefficient = 0.7;
    for (int c = 0; c < kCells; ++c) {
      int node = WorkspaceTree::kRoot;
      const int depth = c % 12;
      for (int d = 0; d < depth && tree.Splittable(node); ++d) {
        const auto [a, b] = tree.Children(node);
        node = unit(rng) < 0.5 ? a : b;
      }
      const CellEnclosure& cell = tree.cell(node);
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i) v(i) = model.joints[i].dq_max * (2.0 * unit(rng) - 1.0);
      const IntervalMatrix fe = f.Enclose(cell, v);
      for (int p = 0; p < kPointsPerCell; ++p) {
        Eigen::VectorXd q(n);
        q(0) = model.joints[0].q_min + unit(rng) * (model.joints[0].q_max - model.joints[0].q_min);
        for (int i = 1; i < n; ++i) q(i) = cell.lo(i) + unit(rng) * (cell.hi(i) - cell.lo(i));
        if (p == 0) q.tail(n - 1) = cell.lo.tail(n - 1);
        if (p == 1) q.tail(n - 1) = cell.hi.tail(n - 1);
        const Eigen::MatrixXd M = testing::MassMatrix(model, q);
        const Eigen::MatrixXd Md = testing::MassMatrixDot(model, q, v);
        const Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n, n) - 3.0 * M + 0.7 * Md;
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            ASSERT_TRUE(Contains(cell.naive.M(i, j), M(i, j))) << model.name << " M naive";
            ASSERT_TRUE(Contains(fe(i, j), F(i, j)))
                << model.name << " F(" << i << "," << j << ") = " << F(i, j) << " not in " << fe(i, j);
          }
        }
      }
    }
  }
}

// The centred form's overestimation of the range of an entry shrinks at second order: over cells of
// width w around a point, (enclosure width - sampled range) / w^2 stays bounded as w -> 0, while
// the naive enclosure's overestimation is first order.
TEST(WorkspaceTree, CentredFormOverestimatesAtSecondOrder) {
  const RobotModel& model = BuiltinWg2Model();
  AffineMatrixFunction m;
  m.mass_coefficient = 1.0;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(2);
  double previous = 0.0;
  for (double w : {0.2, 0.02, 0.002}) {
    Eigen::VectorXd lo(2), hi(2);
    lo << 0.0, 0.3 - w / 2;
    hi << 0.0, 0.3 + w / 2;
    WorkspaceTree tree(model, lo, hi);
    const IntervalMatrix e = m.Enclose(tree.cell(WorkspaceTree::kRoot), v);
    double lo12 = 1e300, hi12 = -1e300;
    for (int k = 0; k <= 200; ++k) {
      Eigen::VectorXd q(2);
      q << 0.0, lo(1) + w * k / 200;
      const double x = testing::MassMatrix(model, q)(0, 1);
      lo12 = std::min(lo12, x);
      hi12 = std::max(hi12, x);
    }
    const double over = e(0, 1).width() - (hi12 - lo12);
    EXPECT_GE(over, -1e-18);
    const double scaled = over / (w * w);
    if (previous > 0.0) {
      EXPECT_LT(scaled, 3.0 * previous + 1e-12) << "w = " << w;
    }
    previous = std::max(scaled, 1e-300);
  }
}

TEST(WorkspaceTree, RefusesABoxOfTheWrongSize) {
  EXPECT_THROW(WorkspaceTree(BuiltinWg2Model(), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace wg2::verify
