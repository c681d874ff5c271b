#include "observer/io/torque_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace wg2 {

TorqueProfile::TorqueProfile(std::vector<double> times, Eigen::MatrixXd values)
    : times_(std::move(times)), values_(std::move(values)) {
  if (static_cast<Eigen::Index>(times_.size()) != values_.cols()) {
    throw std::invalid_argument("torque profile: " + std::to_string(times_.size()) + " times for " +
                                std::to_string(values_.cols()) + " rows of values");
  }
  for (size_t k = 0; k < times_.size(); ++k) {
    if (!std::isfinite(times_[k])) throw std::invalid_argument("torque profile: time not finite");
    if (k > 0 && !(times_[k] > times_[k - 1])) {
      throw std::invalid_argument("torque profile: times must increase strictly (row " +
                                  std::to_string(k + 1) + ")");
    }
  }
  if (!values_.allFinite()) throw std::invalid_argument("torque profile: values must be finite");
}

void TorqueProfile::Evaluate(double t, Eigen::VectorXd* out) const {
  if (times_.empty()) {
    out->setZero();
    return;
  }
  if (!(t > times_.front())) {
    *out = values_.col(0);
    return;
  }
  if (!(t < times_.back())) {
    *out = values_.col(values_.cols() - 1);
    return;
  }
  // First row strictly after t: t lies in [times_[k-1], times_[k]).
  const size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  const double s = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  *out = (1.0 - s) * values_.col(static_cast<Eigen::Index>(k - 1)) + s * values_.col(static_cast<Eigen::Index>(k));
}

double TorqueProfile::Peak(int joint) const {
  if (times_.empty()) return 0.0;
  return values_.row(joint).cwiseAbs().maxCoeff();
}

}  // namespace wg2
