// Rigorous eigenvalue bounds of symmetric interval matrices (design/interval_linalg.h), and the
// Jet<Interval> enclosure of the second derivatives of M (observer/math/mass_matrix_eval.h) that the
// branch-and-bound relies on, beyond what tests/observer/interval_dynamics_test.cc covers.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "design/interval_linalg.h"
#include "observer/math/dense_eigen.h"
#include "observer/math/mass_matrix_eval.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMatrices = 400;
constexpr int kMembersPerMatrix = 50;
// A point matrix: the certified bound is within this many eps times |A| of the true eigenvalue.
constexpr double kPointTightnessUlps = 1e3;

Eigen::MatrixXd RandomSymmetric(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = normal(rng);
  return a;
}

TEST(LambdaMaxUpper, BoundsEveryMemberOfRandomIntervalMatrices) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < kMatrices; ++trial) {
    const int n = 1 + trial % 5;
    const Eigen::MatrixXd centre = RandomSymmetric(n, rng);
    const double radius = std::pow(10.0, -8.0 * unit(rng));
    IntervalMatrix a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = Interval(centre(i, j) - radius, centre(i, j) + radius);
    const double upper = LambdaMaxUpper(a);
    const double lower = LambdaMinLower(a);
    const double norm = SpectralNormUpper(a);
    for (int m = 0; m < kMembersPerMatrix; ++m) {
      Eigen::MatrixXd s(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
          // Corners of the box are where eigenvalues are extreme; mix corners and interior points.
          const double u = (m % 2 == 0) ? (unit(rng) < 0.5 ? 0.0 : 1.0) : unit(rng);
          s(i, j) = s(j, i) = a(i, j).lower() + u * (a(i, j).upper() - a(i, j).lower());
        }
      SymmetricEigenSolver eig = SymmetricEigen(s, Eigen::EigenvaluesOnly);
      EXPECT_GE(upper, eig.eigenvalues().maxCoeff()) << "trial " << trial;
      EXPECT_LE(lower, eig.eigenvalues().minCoeff()) << "trial " << trial;
      EXPECT_GE(norm, eig.eigenvalues().cwiseAbs().maxCoeff()) << "trial " << trial;
    }
  }
}

// With `enough` (a branch-and-bound box's bound so far): a result above it is the one without it,
// to the bit; at or below it, it is still an upper bound, and the one without it is too.
TEST(LambdaMaxUpper, StopsAtEnoughWithoutChangingABoundAboveIt) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int stopped = 0, unchanged = 0;
  for (int trial = 0; trial < kMatrices; ++trial) {
    const int n = 2 + trial % 5;
    const Eigen::MatrixXd centre = RandomSymmetric(n, rng);
    const double radius = std::pow(10.0, -1.0 - 5.0 * unit(rng));
    IntervalMatrix a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = Interval(centre(i, j) - radius, centre(i, j) + radius);
    const double full = LambdaMaxUpper(a);
    SymmetricEigenSolver eig = SymmetricEigen(centre, Eigen::EigenvaluesOnly);
    const double attained = eig.eigenvalues().maxCoeff();
    // Targets around the bound: below what is attained, between, and above it.
    for (const double enough : {attained - 1.0, attained, 0.5 * (attained + full), full, full + 1.0}) {
      const double bound = LambdaMaxUpper(a, enough);
      EXPECT_GE(bound, attained) << "trial " << trial;
      if (bound > enough) {
        EXPECT_EQ(bound, full) << "trial " << trial << ", enough " << enough;
        ++unchanged;
      } else {
        EXPECT_LE(full, enough) << "trial " << trial;
        EXPECT_GE(bound, full) << "trial " << trial << ": a stopped refinement is not tighter";
        ++stopped;
      }
    }
  }
  EXPECT_GT(stopped, kMatrices) << "the targets at and above the bound stop the refinement";
  EXPECT_GT(unchanged, kMatrices) << "the targets below the bound leave it as it is";
}

TEST(LambdaMaxUpper, IsTightOnPointMatrices) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < kMatrices; ++trial) {
    const int n = 1 + trial % 6;
    const Eigen::MatrixXd s = RandomSymmetric(n, rng);
    const double exact = LambdaMax(s);
    const double upper = LambdaMaxUpper(ToInterval(s));
    EXPECT_GE(upper, exact);
    EXPECT_LE(upper - exact, kPointTightnessUlps * kEps * s.cwiseAbs().maxCoeff() * n);
  }
}

TEST(LambdaMaxUpper, UsesAnisotropicRadius) {
  // Large uncertain entry next to a small sharp one: Weyl alone would lose 1e-3 on lambda_min.
  IntervalMatrix a(2, 2);
  a(0, 0) = Interval(2.0 - 1e-3, 2.0 + 1e-3);
  a(0, 1) = a(1, 0) = Interval(0.0);
  a(1, 1) = Interval(0.006);
  EXPECT_GT(LambdaMinLower(a), 0.006 - 1e-5);
  EXPECT_LE(LambdaMinLower(a), 0.006);
}

TEST(CertainlyPositiveDefinite, RefusesIndefiniteAndAcceptsDefinite) {
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_FALSE(CertainlyPositiveDefinite(ToInterval(indefinite)));
  Eigen::Matrix2d definite;
  definite << 2.0, 1.0, 1.0, 2.0;
  EXPECT_TRUE(CertainlyPositiveDefinite(ToInterval(definite)));
  // Singular: lambda_min = 0 exactly, not certainly positive.
  Eigen::Matrix2d singular;
  singular << 1.0, 1.0, 1.0, 1.0;
  EXPECT_FALSE(CertainlyPositiveDefinite(ToInterval(singular)));
}

// d/dq_k dM/dq_j: Jet<Interval> over random boxes encloses Jet<double> at random points of the box
// (where the frame invariance makes it exactly 0, Jet<double> is 0 to rounding), and Jet<double>
// agrees with central differences of dM/dq_j.
TEST(MassMatrixSecondInterval, EnclosesPointSecondDerivativesOnRandomBoxes) {
  constexpr int kBoxes = 30, kPoints = 10;
  for (const RobotModel& model :
       {testing::Wg2ModelFromSpec(), testing::ThreeDofPrismaticArm(), testing::FastHeavyArm()}) {
    const int n = model.dof();
    MassMatrixSecondInterval enclose(model);
    MassMatrixSecondDouble point(model);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int b = 0; b < kBoxes; ++b) {
      Eigen::VectorXd lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        const JointSpec& joint = model.joints[i];
        const double w = std::pow(1e-5, unit(rng)) * (joint.q_max - joint.q_min);
        lo(i) = joint.q_min + (joint.q_max - joint.q_min - w) * unit(rng);
        hi(i) = lo(i) + w;
      }
      IntervalVector box(n);
      for (int i = 0; i < n; ++i) box(i) = Interval(lo(i), hi(i));
      for (int k = 0; k < n; ++k) {
        std::vector<IntervalMatrix> d2_box;
        enclose.Enclose(box, k, &d2_box);
        for (int p = 0; p < kPoints; ++p) {
          Eigen::VectorXd q(n);
          for (int i = 0; i < n; ++i) q(i) = lo(i) + (hi(i) - lo(i)) * unit(rng);
          std::vector<Eigen::MatrixXd> d2;
          point.Evaluate(q, k, &d2);
          for (int j = 0; j < n; ++j) {
            const double scale = 1.0 + d2[j].cwiseAbs().maxCoeff();
            for (int r = 0; r < n; ++r) {
              for (int c = 0; c < n; ++c) {
                const std::string where = model.name + " k " + std::to_string(k) + " j " + std::to_string(j) +
                                          " entry " + std::to_string(r) + "," + std::to_string(c);
                if (std::min(j, k) <= std::min(r, c)) {
                  // M_rc does not depend on q_0..q_min(r,c) (frame invariance, mass_matrix_eval.h):
                  // the enclosure is the exact 0, and the double dynamics, in base axes, are at
                  // rounding distance from it.
                  EXPECT_TRUE(d2_box[j](r, c).lower() == 0.0 && d2_box[j](r, c).upper() == 0.0) << where;
                  EXPECT_NEAR(d2[j](r, c), 0.0, 1e-12 * scale) << where;
                } else {
                  EXPECT_TRUE(Contains(d2_box[j](r, c), d2[j](r, c))) << where;
                }
              }
            }
          }
        }
      }
    }
  }
}

// The frame invariance the interval evaluator relies on (mass_matrix_eval.h): in double, M_ij does
// not move when q_0..q_min(i,j) do, on chains with DH rows, URDF placements, prismatic joints and
// armature; and over a box where only q_0..q_k vary, the enclosures of the entries with
// min(i, j) >= k are points (to rounding), and still enclose M at points of the box.
TEST(MassMatrixInterval, EntriesIgnoreTheJointsBeforeThem) {
  for (const RobotModel& model : {testing::Puma560Example(), testing::PlacedFiveDofArm(),
                                  testing::ThreeDofPrismaticArm()}) {
    const int n = model.dof();
    MassMatrixDouble value(model);
    MassMatrixInterval enclose(model);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const testing::JointState& state : testing::RandomStates(model, 10, 1.0, 9)) {
      Eigen::MatrixXd M;
      value.Evaluate(state.q, &M, nullptr);
      const double scale = M.cwiseAbs().maxCoeff();
      for (int k = 0; k < n; ++k) {
        const std::string where = model.name + " k " + std::to_string(k);
        // q_0..q_k moved anywhere in their ranges: M_ij, min(i, j) >= k, unchanged.
        Eigen::VectorXd moved = state.q;
        for (int m = 0; m <= k; ++m) {
          moved(m) = model.joints[m].q_min + (model.joints[m].q_max - model.joints[m].q_min) * unit(rng);
        }
        Eigen::MatrixXd M_moved;
        value.Evaluate(moved, &M_moved, nullptr);
        EXPECT_LT((M_moved - M).bottomRightCorner(n - k, n - k).cwiseAbs().maxCoeff(), 1e-12 * scale) << where;
        // The box: q_0..q_k over their whole ranges, the others at the state.
        IntervalVector box(n);
        for (int m = 0; m < n; ++m) {
          box(m) = m <= k ? Interval(model.joints[m].q_min, model.joints[m].q_max) : Interval(state.q(m));
        }
        IntervalMatrix M_box;
        std::vector<IntervalMatrix> dM_box;
        enclose.Enclose(box, &M_box, &dM_box);
        for (int i = k; i < n; ++i) {
          for (int j = k; j < n; ++j) {
            EXPECT_LT(M_box(i, j).width(), 1e-12 * scale) << where << " entry " << i << "," << j;
            EXPECT_TRUE(Contains(M_box(i, j), M_moved(i, j))) << where << " entry " << i << "," << j;
          }
        }
        std::vector<Eigen::MatrixXd> dM_moved;
        value.Evaluate(moved, nullptr, &dM_moved);
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            EXPECT_TRUE(Contains(M_box(i, j), M_moved(i, j))) << where;
            for (int m = 0; m < n; ++m) {
              if (m <= std::min(i, j)) {  // exactly 0, and the double dynamics at rounding from it
                EXPECT_TRUE(dM_box[m](i, j).lower() == 0.0 && dM_box[m](i, j).upper() == 0.0) << where;
                EXPECT_NEAR(dM_moved[m](i, j), 0.0, 1e-12 * scale) << where;
              } else {
                EXPECT_TRUE(Contains(dM_box[m](i, j), dM_moved[m](i, j))) << where << " dM/dq_" << m;
              }
            }
          }
        }
      }
    }
  }
}

TEST(MassMatrixSecondDouble, MatchesCentralDifferencesOfFirstDerivatives) {
  constexpr double kStep = 1e-6, kTolerance = 1e-6;
  for (const RobotModel& model :
       {testing::Wg2ModelFromSpec(), testing::ThreeDofPrismaticArm(), testing::FastHeavyArm()}) {
    const int n = model.dof();
    MassMatrixDouble value(model);
    MassMatrixSecondDouble second(model);
    for (const testing::JointState& state : testing::RandomStates(model, 20, 1.0, 5)) {
      for (int k = 0; k < n; ++k) {
        std::vector<Eigen::MatrixXd> d2, plus, minus;
        second.Evaluate(state.q, k, &d2);
        Eigen::VectorXd qp = state.q, qm = state.q;
        qp(k) += kStep;
        qm(k) -= kStep;
        value.Evaluate(qp, nullptr, &plus);
        value.Evaluate(qm, nullptr, &minus);
        const double scale = testing::ScalesOf(model, 1.0).inertia;
        for (int j = 0; j < n; ++j) {
          const Eigen::MatrixXd fd = (plus[j] - minus[j]) / (2.0 * kStep);
          EXPECT_LT((fd - d2[j]).cwiseAbs().maxCoeff(), kTolerance * scale) << model.name;
        }
      }
    }
  }
}

}  // namespace
}  // namespace wg2
