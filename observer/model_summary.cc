#include "observer/model_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "observer/chain.h"
#include "observer/dynamics.h"

namespace wg2 {

namespace {

// Evaluates the eigenvalues of M(q) into *range, keeping the extremes and where they are.
class MassMatrixSampler {
 public:
  explicit MassMatrixSampler(const RobotModel& model)
      : n_(model.dof()), chain_(MakeChain<double, Eigen::Dynamic>(model)), data_(n_), solver_(n_) {
    range_.lambda_min = std::numeric_limits<double>::infinity();
    range_.lambda_max = -std::numeric_limits<double>::infinity();
  }

  void Evaluate(const Eigen::VectorXd& q) {
    ComputeMassMatrix(chain_, q, &data_);
    solver_.compute(data_.M, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& eig = solver_.eigenvalues();
    if (eig(0) < range_.lambda_min) {
      range_.lambda_min = eig(0);
      range_.q_at_min = q;
    }
    if (eig(n_ - 1) > range_.lambda_max) {
      range_.lambda_max = eig(n_ - 1);
      range_.q_at_max = q;
    }
    ++range_.grid_points;
  }

  MassMatrixRange& range() { return range_; }

 private:
  int n_;
  ChainXd chain_;
  DynamicsData<double, Eigen::Dynamic> data_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  MassMatrixRange range_;
};

}  // namespace

MassMatrixRange SampleMassMatrixRange(const RobotModel& model, int points_per_joint,
                                      int max_points, int sampled_states) {
  const int n = model.dof();
  const int free_dims = n - 1;
  MassMatrixSampler sampler(model);
  Eigen::VectorXd q(n);
  q(0) = 0.5 * (model.joints[0].q_min + model.joints[0].q_max);
  if (free_dims > 0 && std::pow(3.0, free_dims) > max_points) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < sampled_states; ++k) {
      for (int d = 1; d < n; ++d) {
        const JointSpec& joint = model.joints[d];
        q(d) = joint.q_min + (joint.q_max - joint.q_min) * unit(rng);
      }
      sampler.Evaluate(q);
    }
    sampler.range().points_per_joint = 0;
    return sampler.range();
  }
  int per_joint = std::max(2, points_per_joint);
  while (free_dims > 0 && per_joint > 2 && std::pow(per_joint, free_dims) > max_points) --per_joint;
  std::vector<int> index(std::max(free_dims, 0), 0);
  while (true) {
    for (int d = 0; d < free_dims; ++d) {
      const JointSpec& joint = model.joints[d + 1];
      q(d + 1) = joint.q_min + (joint.q_max - joint.q_min) * index[d] / (per_joint - 1);
    }
    sampler.Evaluate(q);
    int d = 0;
    while (d < free_dims && ++index[d] == per_joint) index[d++] = 0;
    if (d == free_dims) break;
  }
  sampler.range().points_per_joint = per_joint;
  return sampler.range();
}

}  // namespace wg2
