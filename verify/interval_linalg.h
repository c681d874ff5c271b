// Rigorous linear algebra on interval matrices (observer/math/interval_matrix.h), the primitives
// verify/'s proofs rest on. An interval matrix A stands for the set of real matrices A' with A'_ij in A_ij; a
// "symmetric enclosure" is an interval matrix that contains the symmetric matrix of interest.
//
// Positive definiteness, two arguments:
//  1. Point (or nearly point) matrices: interval LDL^T without pivoting,
//       d_j = a_jj - sum_{k<j} l_jk^2 d_k,   l_ij = (a_ij - sum_{k<j} l_ik l_jk d_k) / d_j  (i > j),
//     run in interval arithmetic on the lower triangle. Each interval contains the value the exact
//     algorithm computes for every real symmetric A' in A (inclusion isotonicity of interval
//     arithmetic; divisions only by pivots already shown to be certainly positive). When every pivot
//     d_j is certainly positive, every such A' = L D L^T with D > 0, so A' is positive definite
//     (equivalently: the leading principal minors d_1 ... d_j are positive, Sylvester's criterion).
//  2. Wide interval matrices: Weyl's inequality around the midpoint C = mid(A),
//       lambda_min(A') >= lambda_min(C) - ||A' - C||_2 >= t - max_i sum_j rad(A)_ij,
//     where t <= lambda_min(C) is proven by 1 on the point matrix C - t I, and the spectral norm of
//     the symmetric A' - C is at most its infinity norm (any induced norm bounds the spectral radius),
//     which is at most the largest row sum of the entry radii. LDL^T on a wide matrix suffers from
//     dependency (each a_ij is used as if independent); Weyl's bound does not, and it is as tight as
//     the enclosure's width, which the centred forms of verify/workspace_tree.h make second order.
// Generalized eigenvalues lambda_min(A, B) = min u^T A u / u^T B u (B > 0) are bounded after a
// congruence with T = chol(mid B)^-1 (exact in interval arithmetic, T being a point matrix), which
// makes T B T^T close to I: lambda_min(A, B) >= c / d with c a lower bound of lambda_min(T A T^T) and
// d an upper (c >= 0) or lower (c < 0) bound of the eigenvalues of T B T^T.
// Every function rounds outward; a bound that cannot be proven is returned as -inf (lower bounds)
// or +inf (upper bounds), never as a guess.
#ifndef WG2_VERIFY_INTERVAL_LINALG_H_
#define WG2_VERIFY_INTERVAL_LINALG_H_

#include <vector>

#include <Eigen/Core>

#include "observer/math/constants.h"
#include "observer/math/interval.h"
#include "observer/math/interval_matrix.h"

namespace wg2::verify {

// Argument 1 of the file comment: true when every symmetric matrix in `a` is positive definite.
bool CertainlyPositiveDefinite(const IntervalMatrix& a);

// A rigorous lower bound of lambda_min(A') over the symmetric A' in SymmetricPart(a) (argument 2),
// or -inf when none could be proven.
double LambdaMinLowerBound(const IntervalMatrix& a);
// A rigorous upper bound of lambda_max, or +inf.
double LambdaMaxUpperBound(const IntervalMatrix& a);

// A rigorous lower bound of min_u u^T A' u / u^T B' u over A' in a, B' in b (symmetric parts), or
// -inf when B cannot be shown positive definite (see the file comment).
double GeneralizedLambdaMinLowerBound(const IntervalMatrix& a, const IntervalMatrix& b);

// Double estimate of lambda_min(A, B) and its eigenvector (B symmetric positive definite; B = I
// when b is empty). ok = false when the eigensolver fails (B not positive definite).
struct EigenEstimate {
  bool ok = false;
  double value = 0.0;
  Eigen::VectorXd vector;
};
EigenEstimate GeneralizedLambdaMinEstimate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// Rigorous upper bound of u^T A' u / u^T B' u over A' in a, B' in b (so of lambda_min(A', B') for
// every such pair, by the Rayleigh principle), or +inf when u^T B u is not certainly positive.
double RayleighQuotientUpperBound(const IntervalMatrix& a, const IntervalMatrix& b, const Eigen::VectorXd& u);

// An enclosure of A'^-1 for every A' in a: with R = mid(a)^-1 and E = R a - I, ||E||_inf <= e < 1
// gives A'^-1 = (I + E')^-1 R with |(I + E')^-1 - I| <= e / (1 - e) entry-wise. Entries are the
// whole line when e >= 1 (not provably invertible).
IntervalMatrix InverseEnclosure(const IntervalMatrix& a);

// A centred (mean-value) form of a matrix function F over a cell of parameters q (verify/
// workspace_tree.h): for every q in the cell, F(q) is in
//   centre + sum_b slopes[b] * offsets[b]   and in   naive (when not empty),
// with centre an enclosure of F at the cell's centre c (plus any flat terms), slopes[b] enclosures
// of dF/dq_b over the cell and offsets[b] enclosures of q_b - c_b. Kept in parts because a
// congruence P^T F P applied to each part before they are summed keeps the cancellations inside
// u^T (dF/dq_b) u that a summed interval matrix has already lost: in the eigenbasis of F(c) the
// diagonal entry of the smallest eigenvalue then varies at second order at an interior extremum.
struct CentredEnclosure {
  IntervalMatrix centre;
  std::vector<IntervalMatrix> slopes;
  std::vector<Interval> offsets;
  IntervalMatrix naive;  // empty: none

  // The enclosure as one interval matrix (the centred sum, intersected with `naive`).
  IntervalMatrix Flat() const;
  // P^T F P in the same form (P a point matrix).
  CentredEnclosure Congruent(const Eigen::MatrixXd& p) const;
  // F - mu G for another form G over the same cell (same offsets).
  CentredEnclosure Minus(const Interval& mu, const CentredEnclosure& g) const;
  static CentredEnclosure Constant(const IntervalMatrix& a);
};

// The same bounds for centred forms; LambdaMinLowerBound(a) above is the constant case.
// Their refinement stops once the bound reaches `enough` (a caller that needs no more, e.g. the
// lowest vertex of a cell so far): a result below `enough` is the one without it.
double LambdaMinLowerBound(const CentredEnclosure& a, double enough = kInf);
double GeneralizedLambdaMinLowerBound(const CentredEnclosure& a, const CentredEnclosure& b, double enough = kInf);

}  // namespace wg2::verify

#endif  // WG2_VERIFY_INTERVAL_LINALG_H_
