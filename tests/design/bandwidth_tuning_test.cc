// Choosing the bandwidth from recordings (design/bandwidth_tuning.h) on simulated WG2 logs without user
// torque: a faster certified observer shows more of the sensors' noise and less lag (the attenuation
// of a first-order filter at its rate, checked in closed form); the recommendation is the largest cap
// within the target per joint; a cap the rate cannot carry is never used.
#include "design/bandwidth_tuning.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/io/input_error.h"
#include "observer/math/constants.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

RobotModel Wg2Model() { return testing::Wg2ModelFromSpec(); }

RecordedLog SimulatedLog(TrajectoryKind kind, const std::string& name) {
  const RobotModel model = Wg2Model();
  SimulatedRobotOptions options;
  options.duration = 2.0;
  options.trajectory.kind = kind;
  options.torque_noise = 0.002;
  SimulatedRobot robot(model, model.rate_hz, options);
  RecordedLog log = RunObserver(&robot, nullptr).log;
  log.source = name;
  return log;
}

class BandwidthTuningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    logs_ = new std::vector<RecordedLog>{SimulatedLog(TrajectoryKind::kHold, "rest"),
                                         SimulatedLog(TrajectoryKind::kSinusoid, "moving")};
    BandwidthTuningOptions options;
    options.omega_grid = {5.0, 20.0, 80.0, 300.0};
    tuning_ = new BandwidthTuning(TuneBandwidth(Wg2Model(), *logs_, options));
  }
  static void TearDownTestSuite() {
    delete tuning_;
    delete logs_;
  }
  static std::vector<RecordedLog>* logs_;
  static BandwidthTuning* tuning_;
};
std::vector<RecordedLog>* BandwidthTuningTest::logs_ = nullptr;
BandwidthTuning* BandwidthTuningTest::tuning_ = nullptr;

TEST_F(BandwidthTuningTest, AFasterObserverShowsMoreNoiseAndLessLag) {
  const std::vector<CapTuning>& grid = tuning_->grid;
  ASSERT_EQ(grid.size(), 4u);
  for (int c = 0; c < 3; ++c) ASSERT_TRUE(grid[c].certified) << grid[c].refusal;
  const double w = 2.0 * kPi * 0.5;
  for (int i = 0; i < 2; ++i) {
    for (int c = 0; c < 3; ++c) {
      const JointTuning& j = grid[c].joints[i];
      // The joint's rate is its cap's, within what the coupling of M leaves (eig(L) in (0, cap]).
      EXPECT_GT(j.rate, 0.8 * grid[c].omega_max[i]) << "joint " << i << " cap " << grid[c].omega_max[i];
      EXPECT_LT(j.rate, 1.05 * grid[c].omega_max[i]);
      EXPECT_DOUBLE_EQ(j.time_constant, 1.0 / j.rate);
      EXPECT_NEAR(j.attenuation, j.rate / std::sqrt(j.rate * j.rate + w * w), 1e-12);
      EXPECT_GT(j.noise_rms, 0.0);
      EXPECT_GE(j.noise_peak, j.noise_rms);
      ASSERT_EQ(j.log_rms.size(), 2u);
      EXPECT_EQ(j.noise_rms, std::max(j.log_rms[0], j.log_rms[1]));
      if (c > 0) {
        // At rest the estimate is the sensors' noise, which a faster observer passes more of. (Moving,
        // it is what the models miss, which a slower observer may show more of: it lags their error.)
        const JointTuning& slower = grid[c - 1].joints[i];
        EXPECT_GT(j.log_rms[0], slower.log_rms[0]) << "joint " << i << " cap " << grid[c].omega_max[i];
        EXPECT_LT(j.time_constant, slower.time_constant);
        EXPECT_GT(j.attenuation, slower.attenuation);
      }
    }
  }
  // At 5 rad/s a 0.5 Hz torque shows at 85%; at 80 rad/s at 99.8%.
  EXPECT_NEAR(grid[0].joints[0].attenuation, 0.85, 0.05);
  EXPECT_GT(grid[2].joints[0].attenuation, 0.99);
}

TEST_F(BandwidthTuningTest, ACapBeyondTheRatesLimitIsNeverUsed) {
  // 300 rad/s at 1 kHz: the fastest mode must stay below 107 rad/s (docs/design.md section 5).
  const CapTuning& fast = tuning_->grid[3];
  EXPECT_FALSE(fast.certified);
  EXPECT_NE(fast.refusal.find("discrete"), std::string::npos) << fast.refusal;
  EXPECT_TRUE(fast.joints.empty());
}

TEST_F(BandwidthTuningTest, RecommendsTheLargestCapWithinTheTargetPerJoint) {
  // Targets between the noise at 20 and at 80 rad/s for joint 1, above the noise at 80 for joint 2.
  const std::vector<CapTuning>& grid = tuning_->grid;
  BandwidthTuningOptions options;
  options.noise_target = {std::sqrt(grid[1].joints[0].noise_rms * grid[2].joints[0].noise_rms),
                          2.0 * grid[2].joints[1].noise_rms};
  BandwidthTuning tuning = *tuning_;  // the grid evaluated once, by the fixture
  Recommend(Wg2Model(), *logs_, options, &tuning);
  ASSERT_TRUE(tuning.recommended.has_value());
  const CapTuning& r = *tuning.recommended;
  ASSERT_TRUE(r.certified) << r.refusal;
  EXPECT_EQ(r.omega_max, (std::vector<double>{20.0, 80.0}));
  EXPECT_TRUE(tuning.unmet.empty());
  // Designed together, each joint keeps about the noise it had with a uniform cap.
  EXPECT_LT(r.joints[0].noise_rms, 1.2 * options.noise_target[0]);
  EXPECT_LT(r.joints[1].noise_rms, 1.2 * options.noise_target[1]);
  const std::string summary = TuningSummary(Wg2Model(), tuning, options);
  EXPECT_NE(summary.find("recommended: wg2-design-gains --omega-max 20,80"), std::string::npos) << summary;
  EXPECT_NE(summary.find("    ps: noise rms"), std::string::npos) << summary;
  // A target below every cap's noise: said, and the smallest cap used.
  options.noise_target = {1e-9};
  Recommend(Wg2Model(), *logs_, options, &tuning);
  EXPECT_EQ(tuning.unmet, (std::vector<std::string>{"ps", "fe"}));
  ASSERT_TRUE(tuning.recommended.has_value());
  EXPECT_EQ(tuning.recommended->omega_max, (std::vector<double>{5.0, 5.0}));
}

TEST(BandwidthTuning, RefusesBadOptionsAndALogAtAnotherRate) {
  BandwidthTuningOptions options;
  std::string why;
  options.noise_target = {1.0, 2.0, 3.0};
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("noise_target"), std::string::npos) << why;
  options.noise_target.clear();
  options.omega_grid = {10.0, -1.0};
  EXPECT_FALSE(options.IsValid(2, &why));
  EXPECT_NE(why.find("omega_grid"), std::string::npos) << why;
  RecordedLog log = SimulatedLog(TrajectoryKind::kHold, "rest500.csv");
  for (double& t : log.t) t *= 2.0;  // a 500 Hz log for the 1 kHz model
  options.omega_grid = {10.0};
  try {
    TuneBandwidth(Wg2Model(), {log}, options);
    ADD_FAILURE() << "tuned on a log at another rate";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "rest500.csv");
    EXPECT_NE(e.reason().find("(500 Hz)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wg2
