// Validation of the dynamic and friction models against a recorded log (paper Figure 5): the motor
// torque the model predicts from the log's positions and velocities,
//   tau_model = M(q) ddq + C(q, dq) dq + G(q) + tau_fri_hat(dq)                (paper eq 1, docs/conventions.md section 6)
// for each friction form of the model (original eqs 10-11, simplified eqs 12-13, smooth when the
// model has it), against the recorded motor torque, with the RMS difference per joint. The user
// must apply nothing during the log (tau_int = 0), as in the paper's experiment.
//
// ddq is not measured: it is the central difference of the logged dq, then a zero-phase
// (forward-backward) first-order low-pass at `acceleration_filter_hz`, offline.
#ifndef WG2_DRIVERS_MODEL_VALIDATION_H_
#define WG2_DRIVERS_MODEL_VALIDATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "drivers/analysis.h"
#include "observer/io/log_files.h"
#include "observer/robot_model.h"

namespace wg2 {

struct ModelTorqueOptions {
  double acceleration_filter_hz = 5.0;  // [Hz], > 0
};

struct FormPrediction {
  FrictionForm form = FrictionForm::kSimplified;
  Eigen::MatrixXd tau_model;       // joints x samples [N*m]
  std::vector<JointError> errors;  // tau_model against the recorded tau, per joint
};

struct ModelTorquePrediction {
  Eigen::MatrixXd ddq;           // joints x samples, the filtered acceleration [rad/s^2]
  Eigen::MatrixXd tau_rigid;     // M ddq + C dq + G, without friction [N*m]
  std::vector<FormPrediction> forms;  // original, simplified[, smooth]
};

// Throws InputError (log file, line, column) when the log has non-finite values or fewer than 3
// samples, or the model does not match its joint count.
ModelTorquePrediction PredictMotorTorque(const RobotModel& model, const RecordedLog& log,
                                         const ModelTorqueOptions& options = {});

}  // namespace wg2

#endif  // WG2_DRIVERS_MODEL_VALIDATION_H_
