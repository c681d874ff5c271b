// Interval instantiation of the dynamics for design/ (mass_matrix_eval.h). Compiled with
// -frounding-math (target wg2_interval), as observer/math/interval.h requires.
#include "design/mass_matrix_eval.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/interval.h"

namespace wg2 {

struct MassMatrixInterval::Impl {
  explicit Impl(const RobotModel& model)
      : chain(MakeChain<Interval, Eigen::Dynamic>(model)), data(model.dof()) {}
  ChainTpl<Interval, Eigen::Dynamic> chain;
  DynamicsData<Interval, Eigen::Dynamic> data;
};

MassMatrixInterval::MassMatrixInterval(const RobotModel& model)
    : impl_(std::make_unique<Impl>(model)) {}
MassMatrixInterval::~MassMatrixInterval() = default;

void MassMatrixInterval::Enclose(const IntervalVector& q, IntervalMatrix* M,
                                 std::vector<IntervalMatrix>* dM_dq) {
  ComputeMassMatrixDerivatives(impl_->chain, q, &impl_->data);
  if (M != nullptr) *M = impl_->data.M;
  if (dM_dq != nullptr) {
    dM_dq->resize(impl_->data.dM_dq.size());
    for (std::size_t k = 0; k < dM_dq->size(); ++k) (*dM_dq)[k] = impl_->data.dM_dq[k];
  }
}

}  // namespace wg2
