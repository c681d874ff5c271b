// Double and Jet<double, 1> instantiations of the dynamics (mass_matrix_eval.h).
#include "observer/math/mass_matrix_eval.h"

namespace wg2 {

template class MassMatrixEvaluator<double, 2>;
template class MassMatrixEvaluator<double, Eigen::Dynamic>;
template class MassMatrixEvaluator<DoubleJet, Eigen::Dynamic>;

void MassMatrixDouble::Evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* M,
                                std::vector<Eigen::MatrixXd>* dM_dq) {
  const DynamicsData<double, Eigen::Dynamic>& data = evaluator_.Evaluate(q);
  if (M != nullptr) *M = data.M;
  if (dM_dq != nullptr) {
    dM_dq->resize(data.dM_dq.size());
    for (std::size_t k = 0; k < dM_dq->size(); ++k) (*dM_dq)[k] = data.dM_dq[k];
  }
}

void MassMatrixSecondDouble::Evaluate(const Eigen::VectorXd& q, int k,
                                      std::vector<Eigen::MatrixXd>* d2M) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) q_(i) = (i == k) ? DoubleJet(q(i), 0) : DoubleJet(q(i));
  const DynamicsData<DoubleJet, Eigen::Dynamic>& data = evaluator_.Evaluate(q_);
  d2M->resize(n);
  for (int j = 0; j < n; ++j) {
    (*d2M)[j] = data.dM_dq[j].unaryExpr([](const DoubleJet& x) { return x.v(0); });
  }
}

}  // namespace wg2
