#include "drivers/robot_driver.h"

namespace wg2 {

const std::vector<std::string>& RobotDriver::extra_columns() const {
  static const std::vector<std::string> kNone;
  return kNone;
}

void RobotDriver::Publish(const NdoOutputXd& /*output*/) {}

RobotSample MakeSample(const RobotDriver& driver) {
  const int n = driver.dof();
  RobotSample sample;
  sample.q = Eigen::VectorXd::Zero(n);
  sample.dq = Eigen::VectorXd::Zero(n);
  sample.tau = Eigen::VectorXd::Zero(n);
  sample.extra = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(driver.extra_columns().size()));
  return sample;
}

}  // namespace wg2
