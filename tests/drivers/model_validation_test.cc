// Validation of the models against a log (drivers/model_validation.h, the paper's Figure 5): with
// ideal sensors and the true friction equal to the model's, the prediction reproduces the motor
// torque; with the robot's sensors the original (discontinuous) friction model errs more than the
// simplified one, as the paper reports.
#include "drivers/model_validation.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/io/input_error.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

RecordedLog SimulatedLog(bool ideal_sensors, TrueFriction friction) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  SimulatedRobotOptions options;
  options.duration = 10.0;
  options.true_friction = friction;
  options.quantize = !ideal_sensors;
  options.exact_velocity = ideal_sensors;
  SimulatedRobot robot(model, model.rate_hz, options);
  return RunObserver(&robot, nullptr).log;
}

TEST(ModelValidation, ReproducesTheMotorTorqueOfAnExactModel) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  const ModelTorquePrediction p = PredictMotorTorque(model, SimulatedLog(true, TrueFriction::kSimplified));
  ASSERT_EQ(p.forms.size(), 2u);
  EXPECT_EQ(p.forms[1].form, FrictionForm::kSimplified);
  for (int i = 0; i < 2; ++i) {
    const JointError& e = p.forms[1].errors[i];
    std::printf("[ validation ] ideal sensors, simplified truth: joint %d rms %.5f N*m (%.2f%% of peak %.4f)\n",
                i + 1, e.rms_error, e.percent_of_peak(), e.peak_reference);
    EXPECT_LT(e.percent_of_peak(), 3.0);
  }
}

TEST(ModelValidation, OriginalFrictionModelErrsMoreWithRealSensors) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  const ModelTorquePrediction p =
      PredictMotorTorque(model, SimulatedLog(false, TrueFriction::kSimplifiedPlusViscous));
  for (int i = 0; i < 2; ++i) {
    const double original = p.forms[0].errors[i].rms_error, simplified = p.forms[1].errors[i].rms_error;
    std::printf("[ validation ] robot sensors: joint %d rms original %.5f, simplified %.5f N*m\n", i + 1,
                original, simplified);
    EXPECT_GT(original, simplified);
  }
}

TEST(ModelValidation, RefusesLogsItCannotUse) {
  const RobotModel model = testing::Wg2ModelFromSpec();
  RecordedLog log = SimulatedLog(true, TrueFriction::kSimplified);
  log.dq(0, 5) = std::numeric_limits<double>::quiet_NaN();
  try {
    PredictMotorTorque(model, log);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), log.lines[5]);
  }
  RecordedLog tiny = SimulatedLog(true, TrueFriction::kSimplified);
  tiny.t.resize(2);
  tiny.q = tiny.q.leftCols(2).eval();
  tiny.dq = tiny.dq.leftCols(2).eval();
  tiny.tau = tiny.tau.leftCols(2).eval();
  EXPECT_THROW(PredictMotorTorque(model, tiny), InputError);
}

}  // namespace
}  // namespace wg2
