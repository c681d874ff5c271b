// The dense decompositions of Eigen::MatrixXd that design/, verify/ and the tests use, instantiated
// once (observer/math/dense_eigen.cc). Each of Eigen's solvers costs 8-25 s of compile time at -O3,
// and three to four times that with the sanitizers, in every translation unit that constructs one;
// a caller of these functions pays only for the class definitions. Each function is the solver's
// own constructor (or Eigen's MatrixBase::eigenvalues()) on the same matrix, so results are
// identical to calling Eigen directly.
#ifndef WG2_OBSERVER_MATH_DENSE_EIGEN_H_
#define WG2_OBSERVER_MATH_DENSE_EIGEN_H_

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace wg2 {

using SymmetricEigenSolver = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;
using GeneralizedSymmetricEigenSolver = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>;
using SingularValueDecomposition = Eigen::JacobiSVD<Eigen::MatrixXd>;

// Eigen-decomposition of the symmetric matrix whose lower triangle is that of `a` (Eigen reads only
// the lower triangle); eigenvalues ascending.
SymmetricEigenSolver SymmetricEigen(const Eigen::MatrixXd& a, int options = Eigen::ComputeEigenvectors);

// a v = lambda b v for symmetric a and symmetric positive definite b (lower triangles read).
GeneralizedSymmetricEigenSolver GeneralizedSymmetricEigen(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                          int options = Eigen::ComputeEigenvectors |
                                                                        Eigen::Ax_lBx);

// The eigenvalues of a general square matrix (Eigen::EigenSolver, no eigenvectors).
Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& a);

// Singular values descending; `options` as Eigen's (Eigen::ComputeThinU | ...), none by default.
SingularValueDecomposition Svd(const Eigen::MatrixXd& a, unsigned int options = 0);

}  // namespace wg2

#endif  // WG2_OBSERVER_MATH_DENSE_EIGEN_H_
