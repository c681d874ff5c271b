// verify/branch_and_bound.h: the search's [lower, upper] brackets the minimum found by dense
// sampling (computed here in double), the reported state attains `upper`, thresholds are decided,
// and an exhausted budget still returns a valid (if loose) lower bound.
#include "verify/branch_and_bound.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::verify {
namespace {

constexpr int kGrid = 2001;

struct Case {
  RobotModel model;
  Eigen::VectorXd lo, hi, dq_max;
};

// The model's workspace: its position limits and velocity limits.
Case WorkspaceOf(const RobotModel& m) {
  const int n = m.dof();
  Case c{m, Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    c.lo(i) = m.joints[i].q_min;
    c.hi(i) = m.joints[i].q_max;
    c.dq_max(i) = m.joints[i].dq_max;
  }
  return c;
}

Case Wg2Case() { return WorkspaceOf(BuiltinWg2Model()); }

// min over q of lambda_min(M(q)) and max of |dM/dt|_2 over the vertices, sampled in double.
double SampledMinLambdaM(const Case& c) {
  double best = 1e300;
  for (int k = 0; k < kGrid; ++k) {
    Eigen::VectorXd q(2);
    q << 0.0, c.lo(1) + (c.hi(1) - c.lo(1)) * k / (kGrid - 1);
    best = std::min(best, testing::LambdaMin(testing::MassMatrix(c.model, q)));
  }
  return best;
}

TEST(BranchAndBound, BracketsTheSampledMinimum) {
  const Case c = Wg2Case();
  WorkspaceTree tree(c.model, c.lo, c.hi);
  AffineMatrixFunction m;
  m.mass_coefficient = 1.0;
  const AffineObjective objective(m, true);
  SearchOptions options;
  options.rel_gap = 1e-6;
  options.scale_gap = 0.0;
  const SearchResult r = Minimize(&tree, objective, c.dq_max, options);
  const double sampled = SampledMinLambdaM(c);
  EXPECT_LE(r.lower, sampled);
  EXPECT_GE(r.upper, r.lower);
  // The proven lower bound is below the sampled minimum (above), and the attained value, a real
  // state's, is within the requested gap of it; the search stops there, so its attained value
  // need not reach the finer grid's.
  EXPECT_LE(r.upper - r.lower, 2e-6 * std::fabs(r.upper));
  EXPECT_NEAR(testing::LambdaMin(testing::MassMatrix(c.model, r.argmin_q)), r.estimate,
              1e-12 * std::fabs(r.estimate));
}

TEST(BranchAndBound, DecidesThresholdsOnEitherSide) {
  const Case c = Wg2Case();
  AffineMatrixFunction m;
  m.mass_coefficient = 1.0;
  const AffineObjective objective(m, true);
  const double sampled = SampledMinLambdaM(c);
  {
    WorkspaceTree tree(c.model, c.lo, c.hi);
    SearchOptions options;
    options.thresholds = {sampled * (1.0 - 1e-5)};
    options.rel_gap = 1.0;
    const SearchResult r = Minimize(&tree, objective, c.dq_max, options);
    EXPECT_GT(r.lower, options.thresholds[0]) << "proven above a threshold just below the minimum";
  }
  {
    WorkspaceTree tree(c.model, c.lo, c.hi);
    SearchOptions options;
    options.thresholds = {sampled * (1.0 + 1e-5)};
    const SearchResult r = Minimize(&tree, objective, c.dq_max, options);
    EXPECT_LT(r.upper, options.thresholds[0]) << "refuted at a state, rigorously";
    EXPECT_TRUE(testing::InBox(testing::BuildTestCertificate(c.model), r.argmin_q, {}));
  }
}

TEST(BranchAndBound, VelocityObjectivesUseTheVertices) {
  const Case c = Wg2Case();
  WorkspaceTree tree(c.model, c.lo, c.hi);
  AffineMatrixFunction minus_mdot;
  minus_mdot.mdot_coefficient = -1.0;
  SearchOptions options;
  options.rel_gap = 1e-9;
  const SearchResult r = Minimize(&tree, AffineObjective(minus_mdot, true), c.dq_max, options);
  // max |dM/dt|_2 over q on a grid and over random interior velocities: never above -lower.
  double sampled = 0.0;
  for (int k = 0; k < kGrid; ++k) {
    Eigen::VectorXd q(2), dq(2);
    q << 0.0, c.lo(1) + (c.hi(1) - c.lo(1)) * k / (kGrid - 1);
    for (double s1 : {-1.0, -0.3, 0.5, 1.0}) {
      for (double s2 : {-1.0, 0.2, 1.0}) {
        dq << s1 * c.dq_max(0), s2 * c.dq_max(1);
        const Eigen::MatrixXd md = testing::MassMatrixDot(c.model, q, dq);
        sampled = std::max(sampled, std::max(testing::LambdaMax(md), -testing::LambdaMin(md)));
      }
    }
  }
  EXPECT_LE(sampled, -r.lower);
  EXPECT_NEAR(sampled, -r.upper, 1e-9 * sampled) << "the maximum is at q2 = q_max, on the grid";
  ASSERT_EQ(r.argmin_dq.size(), 2);
  EXPECT_EQ(std::fabs(r.argmin_dq(1)), c.dq_max(1)) << "the maximum is at a vertex";
}

TEST(BranchAndBound, AnExhaustedBudgetStillGivesAValidBound) {
  const Case c = Wg2Case();
  WorkspaceTree tree(c.model, c.lo, c.hi);
  AffineMatrixFunction m;
  m.mass_coefficient = 1.0;
  SearchOptions options;
  options.rel_gap = 0.0;
  options.deadline = std::chrono::steady_clock::now();
  const SearchResult r = Minimize(&tree, AffineObjective(m, true), c.dq_max, options);
  EXPECT_TRUE(r.budget_exhausted);
  EXPECT_LE(r.lower, SampledMinLambdaM(c));
}

// The tree's cells are bounded (WorkspaceTree::max_cells): a search that would pass the bound stops
// there, as at its time budget, with a valid bound and the tree within it.
TEST(BranchAndBound, AFullTreeStopsTheSearchWithAValidBound) {
  const Case c = Wg2Case();
  AffineMatrixFunction m;
  m.mass_coefficient = 1.0;
  SearchOptions options;
  options.rel_gap = 0.0;
  options.scale_gap = 0.0;
  WorkspaceTree tree(c.model, c.lo, c.hi);
  EXPECT_GT(tree.max_cells(), 100000) << "WG2's cells are small: about 4 GiB of them";
  tree.set_max_cells(40);
  const SearchResult r = Minimize(&tree, AffineObjective(m, true), c.dq_max, options);
  EXPECT_TRUE(r.tree_full);
  EXPECT_FALSE(r.budget_exhausted);
  EXPECT_LE(tree.node_count(), 40);
  EXPECT_GT(tree.node_count(), 40 - 2 * kBatchCells) << "the bound, not something else, stopped it";
  EXPECT_LE(r.lower, SampledMinLambdaM(c));
  // Without the bound the same search goes on (to its resolution floor at this zero gap).
  WorkspaceTree unbounded(c.model, c.lo, c.hi);
  options.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  const SearchResult longer = Minimize(&unbounded, AffineObjective(m, true), c.dq_max, options);
  EXPECT_FALSE(longer.tree_full);
  EXPECT_GT(unbounded.node_count(), 40);
  EXPECT_GE(longer.lower, r.lower);
}

TEST(BranchAndBound, WorksForThreeJointsWithAPrismaticOne) {
  const Case c = WorkspaceOf(testing::ThreeDofPrismaticArm());
  const RobotModel& model = c.model;
  WorkspaceTree tree(model, c.lo, c.hi);
  AffineMatrixFunction minus_mdot;
  minus_mdot.mdot_coefficient = -1.0;
  SearchOptions options;
  options.rel_gap = 1e-4;
  const SearchResult r = Minimize(&tree, AffineObjective(minus_mdot, true), c.dq_max, options);
  double sampled = 0.0;
  testing::TestCertificateOptions cert_options;
  cert_options.grid = 41;
  const Certificate cert = testing::BuildTestCertificate(model, cert_options);
  for (const Eigen::VectorXd& q : testing::QGrid(cert, 41)) {
    for (const Eigen::VectorXd& v : testing::VelocityVertices(cert)) {
      sampled = std::max(sampled, testing::LambdaMax(testing::MassMatrixDot(model, q, v)));
    }
  }
  EXPECT_LE(sampled, -r.lower);
  EXPECT_LE(-r.lower - sampled, 1e-3 * sampled);
}

// The search bounds a fixed batch of cells per round whatever the thread count (branch_and_bound.h),
// so 1 and 2 threads give the same bounds, states and cell counts, and a verification the same
// report but for its wall time.
TEST(BranchAndBound, ThreadCountsGiveTheSameSearchAndReport) {
  const Case c = WorkspaceOf(testing::ThreeDofPrismaticArm());
  AffineMatrixFunction minus_mdot;
  minus_mdot.mdot_coefficient = -1.0;
  std::vector<SearchResult> results;
  for (const int threads : {1, 2}) {
    WorkspaceTree tree(c.model, c.lo, c.hi);
    SearchOptions options;
    options.rel_gap = 1e-4;
    options.threads = threads;
    results.push_back(Minimize(&tree, AffineObjective(minus_mdot, true), c.dq_max, options));
  }
  EXPECT_EQ(results[0].lower, results[1].lower);
  EXPECT_EQ(results[0].upper, results[1].upper);
  EXPECT_EQ(results[0].cells, results[1].cells);
  EXPECT_EQ(results[0].argmin_q, results[1].argmin_q);

  const Certificate cert = testing::BuildTestCertificate(BuiltinWg2Model());
  std::vector<std::string> summaries;
  for (const int threads : {1, 2}) {
    VerifyOptions options;
    options.threads = threads;
    VerifyReport report = VerifyCertificate(BuiltinWg2Model(), cert, options);
    EXPECT_TRUE(report.AllProven()) << report.Summary();
    report.seconds = 0.0;
    summaries.push_back(report.Summary());
  }
  EXPECT_EQ(summaries[0], summaries[1]);
}

}  // namespace
}  // namespace wg2::verify
