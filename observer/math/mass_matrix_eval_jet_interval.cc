// Jet<Interval, 1> instantiations of the dynamics (mass_matrix_eval.h): forward-mode derivatives
// carried in interval arithmetic, so that the Jet's derivative part encloses the derivative along
// the seeded joint over the whole box. Compiled with -frounding-math (target wg2_interval).
#include "observer/math/mass_matrix_eval.h"

namespace wg2 {

template class MassMatrixEvaluator<IntervalJet, 2>;
template class MassMatrixEvaluator<IntervalJet, Eigen::Dynamic>;

void MassMatrixSecondInterval::Enclose(const IntervalVector& q, int k,
                                       std::vector<IntervalMatrix>* d2M) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) {
    q_(i) = IntervalJet(q(i));
    if (i == k) q_(i).v(0) = Interval(1.0);
  }
  const DynamicsData<IntervalJet, Eigen::Dynamic>& data = evaluator_.Evaluate(q_);
  d2M->resize(n);
  for (int j = 0; j < n; ++j) {
    (*d2M)[j] = data.dM_dq[j].unaryExpr([](const IntervalJet& x) { return x.v(0); });
  }
}

}  // namespace wg2
