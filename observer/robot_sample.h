// One sample of what the robot measures: the row of a recorded log (observer/io/log_files.h) and
// what a driver (drivers/robot_driver.h) hands the observer at each step.
#ifndef WG2_OBSERVER_ROBOT_SAMPLE_H_
#define WG2_OBSERVER_ROBOT_SAMPLE_H_

#include <Eigen/Core>

namespace wg2 {

// One sample of what the robot measures (docs/conventions.md section 8's log columns).
struct RobotSample {
  double t = 0.0;         // [s]
  Eigen::VectorXd q;      // joint positions [rad or m]
  Eigen::VectorXd dq;     // joint velocities [rad/s or m/s]
  Eigen::VectorXd tau;    // motor torque at the joints [N*m]
  Eigen::VectorXd extra;  // values of the driver's extra_columns() (e.g. a simulation's truth)
};

}  // namespace wg2

#endif  // WG2_OBSERVER_ROBOT_SAMPLE_H_
