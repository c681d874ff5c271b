#include "observer/math/dense_eigen.h"

namespace wg2 {

SymmetricEigenSolver SymmetricEigen(const Eigen::MatrixXd& a, int options) {
  return SymmetricEigenSolver(a, options);
}

GeneralizedSymmetricEigenSolver GeneralizedSymmetricEigen(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                          int options) {
  return GeneralizedSymmetricEigenSolver(a, b, options);
}

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& a) { return a.eigenvalues(); }

SingularValueDecomposition Svd(const Eigen::MatrixXd& a, unsigned int options) {
  return SingularValueDecomposition(a, options);
}

}  // namespace wg2
