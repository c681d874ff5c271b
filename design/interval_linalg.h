// Rigorous eigenvalue bounds for symmetric interval matrices: the building block of every certified
// bound in design/ (zeta >= |dM/dt|_2, M_* >= M(q), m_min, the bandwidth cap, the card's LMI eq 9).
//
// Method: midpoint-radius enclosure plus a proof by interval LDL^T.
//   Let A be a symmetric interval matrix (the entries enclose a real symmetric matrix S), Ac its
//   midpoint and Ar >= 0 a radius with |S - Ac| <= Ar entrywise for every such S.
//   1. Weyl's inequality: lambda_max(S) <= lambda_max(Ac) + |S - Ac|_2.
//   2. |S - Ac|_2 <= || |S - Ac| ||_2 <= |Ar|_2 <= |Ar|_inf: the spectral norm of a matrix is at most
//      that of its entrywise absolute value, the spectral norm is monotone on non-negative matrices
//      (Perron-Frobenius), and the spectral radius is at most any induced norm. |Ar|_inf is summed
//      with upward rounding.
//   3. lambda_max(Ac) < mu is proven, not computed: mu = lambda~ + eta with lambda~ from an
//      ordinary (double) eigen-solver and a small eta, and the matrix mu I - Ac (a point matrix, its
//      entries evaluated in interval arithmetic) is shown positive definite by an LDL^T
//      factorization carried out in interval arithmetic with all pivots certainly positive. For any
//      real matrix P in an interval matrix, the exact LDL^T of P runs through numbers enclosed by the
//      interval factorization (inclusion isotonicity of every operation), so every pivot of P is
//      positive and P is positive definite (Sylvester). If the proof fails, eta grows geometrically;
//      as a last resort the Gershgorin bound (also rounded upward) is returned, which is always
//      valid, only looser.
//   Hence lambda_max(S) <= mu + |Ar|_inf (rounded upward) for every S in A. The bound is as tight
//   as the double eigenvalue (a few ulps of |Ac|) plus the radius term.
//   4. Weyl treats the radius as isotropic. The bound is then sharpened by bisection on mu between
//   lambda_max(Ac) and the bound of 3, each step a direct proof that mu I - S is positive definite
//   for EVERY S in A (the same interval LDL^T, on the interval matrix itself, pivoting the largest
//   diagonal first so that a large uncertain block reaches small pivots only through small
//   multipliers). Sound for the same reason as 3; it matters when a large, uncertain entry sits
//   next to a small, sharp one (M of the 3-DOF arm: M_11 ~ 2.6, lambda_min ~ 0.006).
// Symmetry: the entries (i, j) and (j, i) of A each enclose S_ij = S_ji, so their intersection does
// too; Symmetrized() (observer/math/interval_matrix.h) uses it. The conversions, the intersection
// policy and the directed rounding are the shared plumbing of observer/math/interval_matrix.h.
#ifndef WG2_DESIGN_INTERVAL_LINALG_H_
#define WG2_DESIGN_INTERVAL_LINALG_H_

#include <Eigen/Core>

#include "observer/math/constants.h"
#include "observer/math/interval.h"
#include "observer/math/interval_matrix.h"

namespace wg2 {

// Certified: true only if every symmetric matrix enclosed by `a` is positive definite (interval
// LDL^T with certainly positive pivots; `a` is symmetrized first).
bool CertainlyPositiveDefinite(const IntervalMatrix& a);

// Certified upper bound of lambda_max(S) over the symmetric S enclosed by `a` (file comment). Its
// refinement stops once the bound is at or below `enough`, for a caller that only needs to know
// that (a branch-and-bound box's member below the box's bound so far): a result above `enough` is
// the one without it.
double LambdaMaxUpper(const IntervalMatrix& a, double enough = -kInf);
// Certified lower bound of lambda_min(S): -LambdaMaxUpper(-a).
double LambdaMinLower(const IntervalMatrix& a);
// Certified upper bound of |S|_2 = max(lambda_max(S), -lambda_min(S)).
double SpectralNormUpper(const IntervalMatrix& a);

// Double-precision extreme eigenvalues of a symmetric matrix (not certified: for lower bounds from
// real evaluations and for choosing shifts).
double LambdaMax(const Eigen::MatrixXd& s);
double LambdaMin(const Eigen::MatrixXd& s);

}  // namespace wg2

#endif  // WG2_DESIGN_INTERVAL_LINALG_H_
