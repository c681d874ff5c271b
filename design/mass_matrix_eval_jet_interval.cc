// Jet<Interval, 1> instantiation of the dynamics for design/ (mass_matrix_eval.h): forward-mode
// derivatives carried in interval arithmetic, so that the Jet's derivative part encloses
// d/dq_k (dM/dq_j) over the whole box. Compiled with -frounding-math (target wg2_interval).
#include "design/mass_matrix_eval.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/interval.h"
#include "observer/math/jet.h"

namespace wg2 {

using JetInterval = ceres::Jet<Interval, 1>;

struct MassMatrixSecondInterval::Impl {
  explicit Impl(const RobotModel& model)
      : chain(MakeChain<JetInterval, Eigen::Dynamic>(model)), data(model.dof()), q(model.dof()) {}
  ChainTpl<JetInterval, Eigen::Dynamic> chain;
  DynamicsData<JetInterval, Eigen::Dynamic> data;
  VectorN<JetInterval, Eigen::Dynamic> q;
};

MassMatrixSecondInterval::MassMatrixSecondInterval(const RobotModel& model)
    : impl_(std::make_unique<Impl>(model)) {}
MassMatrixSecondInterval::~MassMatrixSecondInterval() = default;

void MassMatrixSecondInterval::Enclose(const IntervalVector& q, int k,
                                       std::vector<IntervalMatrix>* d2M) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) {
    impl_->q(i) = JetInterval(q(i));
    if (i == k) impl_->q(i).v(0) = Interval(1.0);
  }
  ComputeMassMatrixDerivatives(impl_->chain, impl_->q, &impl_->data);
  d2M->resize(n);
  for (int j = 0; j < n; ++j) {
    (*d2M)[j] = impl_->data.dM_dq[j].unaryExpr([](const JetInterval& x) { return x.v(0); });
  }
}

}  // namespace wg2
