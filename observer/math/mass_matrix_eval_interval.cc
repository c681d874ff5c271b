// Interval instantiations of the dynamics (mass_matrix_eval.h). Compiled with -frounding-math
// (target wg2_interval), as observer/math/interval.h requires.
#include "observer/math/mass_matrix_eval.h"

namespace wg2 {

template class MassMatrixEvaluator<Interval, 2>;
template class MassMatrixEvaluator<Interval, Eigen::Dynamic>;

void MassMatrixInterval::Enclose(const IntervalVector& q, IntervalMatrix* M,
                                 std::vector<IntervalMatrix>* dM_dq) {
  const DynamicsData<Interval, Eigen::Dynamic>& data = evaluator_.Evaluate(q);
  if (M != nullptr) *M = data.M;
  if (dM_dq != nullptr) {
    dM_dq->resize(data.dM_dq.size());
    for (std::size_t k = 0; k < dM_dq->size(); ++k) (*dM_dq)[k] = data.dM_dq[k];
  }
}

}  // namespace wg2
