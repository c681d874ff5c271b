// The simulated WG2 (drivers/simulated_robot.h): the plant conserves energy when nothing acts on it,
// the sensors are the real robot's (encoder counts, filtered difference), the controller saturates,
// the truth columns are what the plant felt, and a run is reproducible from its seed.
#include "drivers/simulated_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/observer_loop.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/friction.h"
#include "observer/math/constants.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

RobotModel Wg2() { return testing::Wg2ModelFromSpec(); }

// The default options (the paper-like sinusoid, the real robot's sensors) for a run of `duration`
// seconds.
SimulatedRobotOptions OptionsFor(double duration) {
  SimulatedRobotOptions options;
  options.duration = duration;
  return options;
}

// Every sample of a run.
RecordedLog SimulateLog(const RobotModel& model, const SimulatedRobotOptions& options) {
  SimulatedRobot robot(model, model.rate_hz, options);
  return RunObserver(&robot, nullptr).log;
}

int Extra(const RecordedLog& log, const std::string& name) {
  const int c = log.FindExtra(name);
  EXPECT_GE(c, 0) << name;
  return c;
}

double KineticPlusPotential(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(model.dof());
  ComputeMassMatrix(chain, q, &data);
  double potential = 0.0;  // -sum m_i g . p_i
  const Eigen::Vector3d g(model.gravity[0], model.gravity[1], model.gravity[2]);
  for (int i = 0; i < model.dof(); ++i) potential -= model.joints[i].link.mass * g.dot(data.com[i]);
  return 0.5 * dq.dot(data.M * dq) + potential;
}

TEST(SimulatedRobot, ConservesEnergyWithoutControlFrictionOrUser) {
  // kp = kd = 0, no friction, no user: the RK4 plant alone, released from a tilted pose with a
  // push. Energy drift over 5 s stays at RK4's level (h = 0.1 ms).
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(5.0);
  options.kp = {0.0, 0.0};
  options.kd = {0.0, 0.0};
  options.true_friction = TrueFriction::kNone;
  options.trajectory.kind = TrajectoryKind::kSinusoid;
  options.trajectory.amplitude = {0.3, 0.2};
  options.trajectory.frequency = {0.5, 0.7};
  options.trajectory.phase = {0.0, 0.0};  // starts at the centre with velocity
  SimulatedRobot robot(model, model.rate_hz, options);
  RobotSample sample = MakeSample(robot);
  ASSERT_TRUE(robot.Read(&sample));
  const double e0 = KineticPlusPotential(model, robot.q_true(), robot.dq_true());
  double worst = 0.0, motion = 0.0;
  while (robot.Read(&sample)) {
    worst = std::max(worst, std::abs(KineticPlusPotential(model, robot.q_true(), robot.dq_true()) - e0));
    motion = std::max(motion, robot.dq_true().cwiseAbs().maxCoeff());
    EXPECT_EQ(sample.tau, Eigen::Vector2d::Zero());
  }
  std::printf("[ energy ] drift %.3e J over 5 s (kinetic scale %.3e J)\n", worst,
              0.5 * 0.0343 * motion * motion);
  EXPECT_GT(motion, 0.3);
  EXPECT_LT(worst, 1e-9);
}

TEST(SimulatedRobot, EncoderQuantizesToCountsOfTheMotor) {
  const RobotModel model = Wg2();
  const RecordedLog log = SimulateLog(model, OptionsFor(1.0));
  for (int i = 0; i < 2; ++i) {
    const double counts_per_rad = 4096.0 * model.joints[i].gear_ratio / (2 * kPi);
    // Every measured position is phase + whole counts: differences are whole counts.
    for (int k = 1; k < log.samples(); ++k) {
      const double counts = (log.q(i, k) - log.q(i, 0)) * counts_per_rad;
      ASSERT_NEAR(counts, std::round(counts), 1e-6) << "joint " << i + 1 << ", sample " << k;
    }
  }
}

TEST(SimulatedRobot, VelocityIsTheFilteredBackwardDifference) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(0.5);
  options.velocity_filter_hz = 25.0;
  const RecordedLog log = SimulateLog(model, options);
  const double h = 1.0 / model.rate_hz;
  const double a = 1.0 - std::exp(-2 * kPi * 25.0 * h);
  for (int i = 0; i < 2; ++i) {
    double y = log.dq(i, 0);
    for (int k = 1; k < log.samples(); ++k) {
      y += a * ((log.q(i, k) - log.q(i, k - 1)) / h - y);
      ASSERT_NEAR(log.dq(i, k), y, 1e-9);
    }
  }
}

TEST(SimulatedRobot, SaturatesTheMotorTorque) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(1.0);
  options.kp = {500.0, 500.0};  // far too stiff: the step to the start of the sinusoid saturates
  options.trajectory.phase = {0.0, 0.0};
  options.trajectory.kind = TrajectoryKind::kSinusoid;
  // At the joints' velocity limit (2 rad/s at the default amplitudes pi/4 and pi/6), not beyond (the
  // reference stays within the model's limits), and the user pushes harder than the motors can hold.
  options.trajectory.frequency = {2.0 / (2.0 * kPi * kPi / 4.0), 2.0 / (2.0 * kPi * kPi / 6.0)};
  options.profile = TorqueProfile({0.0, 1.0}, Eigen::MatrixXd{{3.0, 3.0}, {1.5, 1.5}});
  const RecordedLog log = SimulateLog(model, options);
  for (int i = 0; i < 2; ++i) {
    const double limit = model.joints[i].torque_limit;
    EXPECT_LE(log.tau.row(i).cwiseAbs().maxCoeff(), limit);
    EXPECT_EQ(log.tau.row(i).cwiseAbs().maxCoeff(), limit) << "joint " << i + 1 << " never saturated";
  }
}

TEST(SimulatedRobot, TruthColumnsAreWhatThePlantFelt) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(2.0);
  options.profile = TorqueProfile({0.0, 1.0, 2.0}, Eigen::MatrixXd{{0.0, 0.2, 0.0}, {0.1, 0.1, -0.1}});
  const RecordedLog log = SimulateLog(model, options);
  SimulatedRobot robot(model, model.rate_hz, options);
  const std::vector<double> viscous = robot.options().viscous;
  EXPECT_NEAR(viscous[0], 0.1 * 0.1346, 1e-12);  // 10% of the simplified friction at 1 rad/s
  EXPECT_NEAR(viscous[1], 0.1 * 0.0450, 1e-12);
  for (int k = 0; k < log.samples(); k += 97) {
    const double t = log.t[k];
    EXPECT_NEAR(log.extra(Extra(log, "tau_int1"), k), t <= 1.0 ? 0.2 * t : 0.2 * (2.0 - t), 1e-12);
    for (int i = 0; i < 2; ++i) {
      const double dq = log.extra(Extra(log, "dq_true" + std::to_string(i + 1)), k);
      const double expected =
          FrictionTorque(model.joints[i].friction, FrictionForm::kSimplified, dq) + viscous[i] * dq;
      EXPECT_NEAR(log.extra(Extra(log, "tau_fri" + std::to_string(i + 1)), k), expected, 1e-15);
    }
  }
}

TEST(SimulatedRobot, TracksThePaperLikeSinusoid) {
  const RobotModel model = Wg2();
  const RecordedLog log = SimulateLog(model, OptionsFor(10.0));
  // The default: amplitude half the half-range, peak velocity half the limit.
  for (int i = 0; i < 2; ++i) {
    double worst = 0.0;
    const int ref = Extra(log, "q_ref" + std::to_string(i + 1));
    for (int k = 0; k < log.samples(); ++k) worst = std::max(worst, std::abs(log.q(i, k) - log.extra(ref, k)));
    const double amplitude = 0.25 * (model.joints[i].q_max - model.joints[i].q_min);
    std::printf("[ tracking ] joint %d: max |q - q_ref| %.4f rad of amplitude %.3f rad\n", i + 1, worst, amplitude);
    EXPECT_LT(worst, 0.1 * amplitude);
    const int dq_true = Extra(log, "dq_true" + std::to_string(i + 1));
    EXPECT_NEAR(log.extra.row(dq_true).cwiseAbs().maxCoeff(), 0.5 * model.joints[i].dq_max,
                0.1 * model.joints[i].dq_max);
  }
}

TEST(SimulatedRobot, ConstantVelocityRunsHoldTheirSpeed) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(8.0);
  options.trajectory.kind = TrajectoryKind::kConstantVelocity;
  options.trajectory.velocity = {0.8, 0.0};  // joint 1 only; joint 2 holds
  const RecordedLog log = SimulateLog(model, options);
  const int dq1 = Extra(log, "dq_true1"), dq2 = Extra(log, "dq_true2");
  int cruising = 0;
  for (int k = 0; k < log.samples(); ++k) {
    const double v = log.extra(dq1, k);
    if (std::abs(std::abs(v) - 0.8) < 0.02) ++cruising;
    EXPECT_LT(std::abs(log.extra(dq2, k)), 0.05);
  }
  // Legs of 2 * 0.8 * (pi/2) = 2.51 rad at 0.8 rad/s take 3.3 s, turnarounds 0.4 s.
  EXPECT_GT(cruising, log.samples() / 2) << cruising << " of " << log.samples();
}

// A negative velocity is the same run mirrored about the offset: from the top of the travel down
// first, so that its first plateau is at the negative speed.
TEST(SimulatedRobot, NegativeConstantVelocityIsTheMirroredRun) {
  const RobotModel model = Wg2();
  TrajectoryOptions up;
  up.kind = TrajectoryKind::kConstantVelocity;
  up.velocity = {0.3, 0.0};
  TrajectoryOptions down = up;
  down.velocity = {-0.3, 0.0};
  const ReferenceTrajectory a(model, up, 1), b(model, down, 1);
  const double offset = a.options().offset[0];
  Eigen::VectorXd qa(2), dqa(2), qb(2), dqb(2);
  for (int k = 0; k < 20000; k += 7) {
    a.Evaluate(k * 1e-3, &qa, &dqa);
    b.Evaluate(k * 1e-3, &qb, &dqb);
    EXPECT_NEAR(qb(0) - offset, -(qa(0) - offset), 1e-12) << k;
    EXPECT_EQ(dqb(0), -dqa(0)) << k;
    EXPECT_EQ(qb(1), qa(1));
  }
  b.Evaluate(2.0, &qb, &dqb);  // past the first turnaround (0.2 s at the default 1.5 rad/s^2)
  EXPECT_DOUBLE_EQ(dqb(0), -0.3);
  EXPECT_DOUBLE_EQ(b.options().acceleration[0], 1.5);  // 5 |velocity| per second
}

TEST(SimulatedRobot, RunsAreReproducibleFromTheSeed) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(1.0);
  options.torque_noise = 0.002;
  options.trajectory.kind = TrajectoryKind::kExciting;
  const RecordedLog a = SimulateLog(model, options), b = SimulateLog(model, options);
  EXPECT_TRUE(a.q == b.q && a.dq == b.dq && a.tau == b.tau && a.extra == b.extra);
  options.seed = 2;
  const RecordedLog c = SimulateLog(model, options);
  EXPECT_FALSE(a.tau == c.tau);
  EXPECT_FALSE(a.q == c.q);
}

TEST(SimulatedRobot, ExcitingTrajectoryStaysWithinTheVelocityLimit) {
  const RobotModel model = Wg2();
  SimulatedRobotOptions options = OptionsFor(30.0);
  options.trajectory.kind = TrajectoryKind::kExciting;
  SimulatedRobot robot(model, model.rate_hz, options);
  Eigen::VectorXd q(2), dq(2);
  double vmax = 0.0, span = 0.0;
  for (int k = 0; k < 30000; ++k) {
    robot.trajectory().Evaluate(k * 1e-3, &q, &dq);
    vmax = std::max(vmax, dq.cwiseAbs().maxCoeff());
    span = std::max(span, std::abs(q(0)));
  }
  EXPECT_LE(vmax, 0.9 * 2.0 + 1e-12);
  EXPECT_GT(vmax, 0.3);
  EXPECT_LE(span, 0.5 * kPi / 2 + 1e-12);
}

TEST(SimulatedRobot, RefusesBadOptionsNamingThem) {
  const RobotModel model = Wg2();
  auto message = [&](const SimulatedRobotOptions& o) -> std::string {
    try {
      SimulatedRobot robot(model, 1000.0, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  SimulatedRobotOptions o;
  o.kp = {1.0};
  EXPECT_NE(message(o).find("kp: needs 2 values"), std::string::npos) << message(o);
  o = {};
  o.substeps = 0;
  EXPECT_NE(message(o).find("substeps"), std::string::npos);
  o = {};
  o.trajectory.kind = TrajectoryKind::kConstantVelocity;
  o.trajectory.velocity = {5.0, 1.0};
  o.trajectory.acceleration = {1.0, 1.0};
  EXPECT_NE(message(o).find("amplitude[1]"), std::string::npos) << message(o);
  o = {};
  o.true_friction = TrueFriction::kSmooth;
  EXPECT_NE(message(o).find("smooth"), std::string::npos);
  o = {};
  o.trajectory.frequency = {0.0, 1.0};
  EXPECT_NE(message(o).find("frequency[1]"), std::string::npos);
}

}  // namespace
}  // namespace wg2
