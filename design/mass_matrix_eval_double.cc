// Double and Jet<double, 1> instantiations of the dynamics for design/ (mass_matrix_eval.h).
#include <utility>

#include "design/mass_matrix_eval.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/jet.h"

namespace wg2 {

struct MassMatrixDouble::Impl {
  explicit Impl(const RobotModel& model)
      : chain(MakeChain<double, Eigen::Dynamic>(model)), data(model.dof()) {}
  ChainTpl<double, Eigen::Dynamic> chain;
  DynamicsData<double, Eigen::Dynamic> data;
};

MassMatrixDouble::MassMatrixDouble(const RobotModel& model) : impl_(std::make_unique<Impl>(model)) {}
MassMatrixDouble::~MassMatrixDouble() = default;

void MassMatrixDouble::Evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* M,
                                std::vector<Eigen::MatrixXd>* dM_dq) {
  ComputeMassMatrixDerivatives(impl_->chain, q, &impl_->data);
  if (M != nullptr) *M = impl_->data.M;
  if (dM_dq != nullptr) {
    dM_dq->resize(impl_->data.dM_dq.size());
    for (std::size_t k = 0; k < dM_dq->size(); ++k) (*dM_dq)[k] = impl_->data.dM_dq[k];
  }
}

using Jet1 = ceres::Jet<double, 1>;

struct MassMatrixSecondDouble::Impl {
  explicit Impl(const RobotModel& model)
      : chain(MakeChain<Jet1, Eigen::Dynamic>(model)), data(model.dof()), q(model.dof()) {}
  ChainTpl<Jet1, Eigen::Dynamic> chain;
  DynamicsData<Jet1, Eigen::Dynamic> data;
  VectorN<Jet1, Eigen::Dynamic> q;
};

MassMatrixSecondDouble::MassMatrixSecondDouble(const RobotModel& model)
    : impl_(std::make_unique<Impl>(model)) {}
MassMatrixSecondDouble::~MassMatrixSecondDouble() = default;

void MassMatrixSecondDouble::Evaluate(const Eigen::VectorXd& q, int k,
                                      std::vector<Eigen::MatrixXd>* d2M) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) impl_->q(i) = (i == k) ? Jet1(q(i), 0) : Jet1(q(i));
  ComputeMassMatrixDerivatives(impl_->chain, impl_->q, &impl_->data);
  d2M->resize(n);
  for (int j = 0; j < n; ++j) {
    (*d2M)[j] = impl_->data.dM_dq[j].unaryExpr([](const Jet1& x) { return x.v(0); });
  }
}

}  // namespace wg2
