// Each stage's Ipopt optimum (design/gain_design.h, through the LL^T NLP of design/sdp.h) against
// csdp on the same sample set, to 1e-6 relative in the objective: WG2 at omega_max 10, 20 and 60
// (the final cutting-plane sample set of the design), the 3-DOF arm and the fast heavy arm (a grid).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "design/gain_design.h"
#include "observer/math/mass_matrix_eval.h"
#include "design/matrix_family.h"
#include "design/sdp.h"
#include "design/workspace_bounds.h"
#include "tests/design/csdp_oracle.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kAgreement = 1e-6;  // relative, in the objective

// M(q) at the samples, computed here through the double dynamics.
std::vector<Eigen::MatrixXd> MassAt(const RobotModel& model, const std::vector<Eigen::VectorXd>& qs) {
  MassMatrixDouble mass(model);
  std::vector<Eigen::MatrixXd> out;
  for (const Eigen::VectorXd& q : qs) {
    Eigen::MatrixXd M;
    mass.Evaluate(q, &M, nullptr);
    out.push_back(0.5 * (M + M.transpose()));
  }
  return out;
}

void ExpectStagesAgreeWithCsdp(const GainSdpInput& in, const RateStages& ipopt, const std::string& name) {
  ASSERT_TRUE(ipopt.ok) << name << ": " << ipopt.stage1.status << " / " << ipopt.stage2.status;
  const double alpha = testing::CsdpStage1Alpha(in.zeta, in.M_star, in.omega, in.M_samples,
                                                testing::ScratchPrefix(name + "_stage1"));
  ASSERT_TRUE(std::isfinite(alpha)) << name << ": csdp failed on stage 1";
  EXPECT_NEAR(ipopt.alpha_star, alpha, kAgreement * std::fabs(alpha)) << name << " stage 1";
  const double trace = testing::CsdpStage2Trace(in.zeta, in.M_star, in.omega, in.M_samples,
                                                ipopt.alpha_floor, testing::ScratchPrefix(name + "_stage2"));
  ASSERT_TRUE(std::isfinite(trace)) << name << ": csdp failed on stage 2";
  EXPECT_NEAR(ipopt.trace, trace, kAgreement * std::fabs(trace)) << name << " stage 2";
  EXPECT_GE(ipopt.alpha, ipopt.alpha_floor * (1.0 - 1e-9)) << name;
}

class Wg2Stages : public ::testing::TestWithParam<double> {};

TEST_P(Wg2Stages, IpoptMatchesCsdpOnTheFinalSampleSet) {
  const double omega = GetParam();
  const RobotModel model = testing::Wg2ModelFromSpec();
  const WorkspaceBounds bounds = CertifyWorkspaceBounds(model);
  DesignOptions options;
  options.omega_max = {omega};
  const GainSdpResult sdp = SolveGainSdp(model, bounds, Eigen::Vector2d(omega, omega), options);
  ASSERT_TRUE(sdp.ok) << sdp.message;
  GainSdpInput in = sdp.input;
  in.M_samples = MassAt(model, sdp.samples);  // recomputed here, not taken from the design
  ExpectStagesAgreeWithCsdp(in, sdp.rate, "wg2_" + std::to_string(static_cast<int>(omega)));
}

INSTANTIATE_TEST_SUITE_P(OmegaMax, Wg2Stages, ::testing::Values(10.0, 20.0, 60.0));

// The other models on a 5-point grid per coordinate M depends on (ζ and M_* certified here).
TEST(OtherModelStages, IpoptMatchesCsdpOnAGrid) {
  struct Case {
    RobotModel model;
    double omega;      // above zeta / (2 m_min): 28.9 rad/s and 60.7 rad/s
    bool caps_bind;    // the sampled caps, not zeta and M_* alone, set stage 1's optimum
  };
  for (const Case& c : {Case{testing::ThreeDofPrismaticArm(), 40.0, true}, Case{testing::FastHeavyArm(), 100.0, false}}) {
    const RobotModel& model = c.model;
    const int n = model.dof();
    const std::vector<int> dependent = DependentCoordinates(model);
    const CertifiedBound zeta = CertifyZeta(model, dependent, WorkspaceBoundsOptions{});
    Eigen::VectorXd lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      lo(i) = model.joints[i].q_min;
      hi(i) = model.joints[i].q_max;
    }
    Eigen::MatrixXd M_c = MassAt(model, {0.5 * (lo + hi)})[0];
    const CertifiedBound rho = CertifyMassShift(model, dependent, M_c, WorkspaceBoundsOptions{});
    GainSdpInput in;
    in.zeta = zeta.upper;
    in.M_star = M_c + rho.upper * Eigen::MatrixXd::Identity(n, n);
    in.omega = Eigen::VectorXd::Constant(n, c.omega);
    std::vector<Eigen::VectorXd> grid;
    const int g = 5;
    int total = 1;
    for (std::size_t s = 0; s < dependent.size(); ++s) total *= g;
    for (int index = 0; index < total; ++index) {
      Eigen::VectorXd q = 0.5 * (lo + hi);
      int rest = index;
      for (int k : dependent) {
        q(k) = lo(k) + (hi(k) - lo(k)) * (rest % g) / (g - 1);
        rest /= g;
      }
      grid.push_back(q);
    }
    in.M_samples = MassAt(model, grid);
    ExpectStagesAgreeWithCsdp(in, SolveRateStages(in, IpoptOptions{}), model.name);
    // A cutting-plane round's solve, started near the optimum on fewer samples (a corner of the
    // grid alone, whose optimum the rest cuts off), reaches the same optimum.
    GainSdpInput fewer = in;
    fewer.M_samples.resize(1);
    const RateStages earlier = SolveRateStages(fewer, IpoptOptions{});
    ASSERT_TRUE(earlier.stage1.ok) << model.name;
    const RateStages warm = SolveRateStages(in, IpoptOptions{}, &earlier.stage1.x);
    EXPECT_TRUE(warm.warm_started) << model.name << ": stage 1 started near the earlier optimum";
    if (c.caps_bind) {
      EXPECT_GT(earlier.alpha_star, warm.alpha_star * (1.0 + 1e-6)) << model.name << ": the premise, a cut optimum";
    }
    ExpectStagesAgreeWithCsdp(in, warm, model.name + "_warm");
  }
}

TEST(PaperStage, IpoptMatchesCsdpOnWg2) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  const WorkspaceBounds bounds = CertifyWorkspaceBounds(model);
  DesignOptions options;
  options.objective = DesignObjective::kPaper;
  const GainSdpResult sdp = SolveGainSdp(model, bounds, Eigen::Vector2d(20.0, 20.0), options);
  ASSERT_TRUE(sdp.ok) << sdp.message;
  GainSdpInput in = sdp.input;
  in.M_samples = MassAt(model, sdp.samples);
  const double margin = testing::CsdpPaperMargin(in.zeta, in.M_star, in.omega, in.M_samples,
                                                 testing::ScratchPrefix("wg2_paper"));
  ASSERT_TRUE(std::isfinite(margin));
  EXPECT_NEAR(sdp.paper.margin, margin, kAgreement * std::fabs(margin));
}

// Maximize t s.t. [[1, t], [t, 1]] >= 0: t = 1 (x0 unset).
Sdp LargestOffDiagonalSdp() {
  Sdp sdp;
  sdp.c = Eigen::VectorXd::Constant(1, -1.0);
  LmiBlock block;
  block.F0 = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d off;
  off << 0.0, 1.0, 1.0, 0.0;
  block.F.push_back({0, off});
  sdp.blocks.push_back(block);
  return sdp;
}

// The NLP itself on an SDP with a closed form: LargestOffDiagonalSdp, and minimize x s.t. x >= 2
// (a 1 x 1 block).
TEST(SolveSdpWithIpopt, SolvesSmallClosedFormProblems) {
  Sdp sdp = LargestOffDiagonalSdp();
  sdp.x0 = Eigen::VectorXd::Zero(1);
  const SdpSolution s = SolveSdpWithIpopt(sdp);
  ASSERT_TRUE(s.ok) << s.status;
  EXPECT_NEAR(s.x(0), 1.0, 1e-7);
  Sdp scalar;
  scalar.c = Eigen::VectorXd::Ones(1);
  LmiBlock bound;
  bound.F0 = Eigen::MatrixXd::Constant(1, 1, -2.0);
  bound.F.push_back({0, Eigen::MatrixXd::Ones(1, 1)});
  scalar.blocks.push_back(bound);
  scalar.x0 = Eigen::VectorXd::Constant(1, 5.0);
  const SdpSolution t = SolveSdpWithIpopt(scalar);
  ASSERT_TRUE(t.ok) << t.status;
  EXPECT_NEAR(t.x(0), 2.0, 1e-8);
  EXPECT_GT(t.iterations, 0);
}

// The limited-memory second solve (sdp.h): an exact-Hessian attempt given no time at all ends
// Maximum_CpuTime_Exceeded, and the L-BFGS solve still reaches the closed-form optimum, stopped once
// its objective stalled at a feasible point, and says how it got there.
TEST(SolveSdpWithIpopt, FallsBackToALimitedMemoryHessian) {
  Sdp sdp = LargestOffDiagonalSdp();
  LmiBlock big;  // a 3 x 3 block as well: diag(2 - x, 1, 1) >= 0 is slack at the optimum x = 1
  big.F0 = Eigen::Vector3d(2.0, 1.0, 1.0).asDiagonal();
  big.F.push_back({0, Eigen::MatrixXd(Eigen::Vector3d(-1.0, 0.0, 0.0).asDiagonal())});
  sdp.blocks.push_back(big);
  sdp.x0 = Eigen::VectorXd::Zero(1);
  IpoptOptions options;
  options.exact_hessian_seconds = 1e-12;
  options.max_seconds = 60.0;
  const SdpSolution s = SolveSdpWithIpopt(sdp, options);
  ASSERT_TRUE(s.ok) << s.status;
  EXPECT_NE(s.status.find("limited-memory Hessian, after Maximum_CpuTime_Exceeded"), std::string::npos) << s.status;
  EXPECT_NEAR(s.x(0), 1.0, 1e-6);
  EXPECT_GE(s.min_block_eigenvalue, -1e-7);
  // An infeasible SDP is not retried: x >= 1 and x <= 0.
  Sdp infeasible;
  infeasible.c = Eigen::VectorXd::Ones(1);
  LmiBlock above, below;
  above.F0 = Eigen::MatrixXd::Constant(1, 1, -1.0);
  above.F.push_back({0, Eigen::MatrixXd::Ones(1, 1)});
  below.F0 = Eigen::MatrixXd::Zero(1, 1);
  below.F.push_back({0, -Eigen::MatrixXd::Ones(1, 1)});
  infeasible.blocks = {above, below};
  infeasible.x0 = Eigen::VectorXd::Zero(1);
  const SdpSolution t = SolveSdpWithIpopt(infeasible);
  EXPECT_FALSE(t.ok) << t.status;
  EXPECT_EQ(t.status.find("limited-memory"), std::string::npos) << t.status;
}

// Progress: with no interval, a call after every iteration, labelled, in order, ending at the
// solution's iteration count with the solution's objective.
TEST(SolveSdpWithIpopt, ReportsProgressAfterIterations) {
  Sdp sdp = LargestOffDiagonalSdp();
  sdp.x0 = Eigen::VectorXd::Zero(1);
  IpoptOptions options;
  options.label = "closed form";
  options.progress_interval_seconds = 0.0;
  std::vector<int> iterations;
  std::vector<double> objectives;
  options.on_progress = [&](const SdpIteration& it) {
    EXPECT_EQ(it.label, "closed form");
    EXPECT_GE(it.seconds, 0.0);
    iterations.push_back(it.iteration);
    objectives.push_back(it.objective);
  };
  const SdpSolution s = SolveSdpWithIpopt(sdp, options);
  ASSERT_TRUE(s.ok) << s.status;
  ASSERT_EQ(static_cast<int>(iterations.size()), s.iterations + 1);  // iteration 0 is the start
  for (std::size_t k = 0; k < iterations.size(); ++k) EXPECT_EQ(iterations[k], static_cast<int>(k));
  EXPECT_NEAR(objectives.back(), s.objective, 1e-9);
}

}  // namespace
}  // namespace wg2
