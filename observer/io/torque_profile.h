// The torque a simulated user applies at the joints, tau_int(t) [N*m]: the rows of a profile CSV
// (`t,tau_int1,tau_int2`, docs/conventions.md section 8) with linear interpolation between rows. Before the first
// row the first row's values hold, after the last row the last row's. An empty profile is zero.
#ifndef WG2_OBSERVER_IO_TORQUE_PROFILE_H_
#define WG2_OBSERVER_IO_TORQUE_PROFILE_H_

#include <vector>

#include <Eigen/Core>

namespace wg2 {

class TorqueProfile {
 public:
  TorqueProfile() = default;
  // times [s], strictly increasing; values: one column per time, one row per joint [N*m]. Throws
  // std::invalid_argument otherwise (the CSV reader reports file and line first).
  TorqueProfile(std::vector<double> times, Eigen::MatrixXd values);

  bool empty() const { return times_.empty(); }
  int dof() const { return static_cast<int>(values_.rows()); }
  const std::vector<double>& times() const { return times_; }
  const Eigen::MatrixXd& values() const { return values_; }

  // tau_int(t) into *out (sized by the caller; zero for an empty profile). No allocation.
  void Evaluate(double t, Eigen::VectorXd* out) const;
  // max_t |tau_int_joint(t)| (the peak of a piecewise-linear profile is at a row).
  double Peak(int joint) const;

 private:
  std::vector<double> times_;
  Eigen::MatrixXd values_;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_TORQUE_PROFILE_H_
