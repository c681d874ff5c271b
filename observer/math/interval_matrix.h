// Interval matrices (observer/math/interval.h) and the plumbing around them that design/ and verify/
// share: conversions, the one policy for intersecting two enclosures, bounds of entries, and
// directed rounding on doubles. None of this is a proof: the eigenvalue bounds, the branch and bounds
// and every argument of soundness stay written twice on purpose, in design/interval_linalg.h and
// verify/interval_linalg.h (verify/README.md). Everything here is exact or rounds outward.
#ifndef WG2_OBSERVER_MATH_INTERVAL_MATRIX_H_
#define WG2_OBSERVER_MATH_INTERVAL_MATRIX_H_

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "observer/math/interval.h"

namespace wg2 {

using IntervalMatrix = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;
using IntervalVector = Eigen::Matrix<Interval, Eigen::Dynamic, 1>;

// Point intervals of the doubles of `m` (exact).
IntervalMatrix ToInterval(const Eigen::MatrixXd& m);
IntervalMatrix IntervalIdentity(int n);
// Entry-wise midpoints.
Eigen::MatrixXd Midpoint(const IntervalMatrix& a);

// (A + A^T) / 2, which is exactly symmetric and contains A' whenever A' = A'^T is in A; for any A'
// in A it contains the symmetric part, which is what "A' >= 0" means for a quadratic form.
IntervalMatrix SymmetricPart(const IntervalMatrix& a);

// The intersection policy. Two enclosures of the same matrix (or the entries (i, j) and (j, i) of an
// enclosure of a symmetric matrix) both contain the true value, so their entry-wise intersection does
// too, and is tighter. An empty intersection can only come from an unsound enclosure: no bound built
// on it can be trusted, so it throws std::logic_error naming `what` and the entry.
IntervalMatrix Intersect(const IntervalMatrix& a, const IntervalMatrix& b, const char* what);
// The same for one enclosed value.
Interval Intersect(const Interval& a, const Interval& b, const char* what);
// Intersect(a, a^T): entries (i, j) and (j, i) of an enclosure of a symmetric matrix.
IntervalMatrix Symmetrized(const IntervalMatrix& a, const char* what);

// max(|lower|, |upper|): an upper bound of |x| for every x in the interval (exact).
inline double Magnitude(const Interval& x) { return std::max(std::fabs(x.lower()), std::fabs(x.upper())); }

// Largest |entry| over the matrix, as a rigorous upper bound (mag) or lower bound (mig).
double MaxMagnitude(const IntervalMatrix& a);
double MaxMignitude(const IntervalMatrix& a);
// True when every bound of every entry is finite.
bool AllFinite(const IntervalMatrix& a);

// Directed rounding on doubles: the exact result of the operation lies on the stated side.
double AddUp(double a, double b);
double SubDown(double a, double b);
double DivDown(double a, double b);
double DivUp(double a, double b);
double SqrtDown(double a);  // 0 for a <= 0
// x moved `ulps` representable doubles up (down): covers a result of libm's exp, log, sin, ... that
// is within that many ulps of the truth, in the conservative direction.
double WidenUp(double x, int ulps);
double WidenDown(double x, int ulps);

}  // namespace wg2

#endif  // WG2_OBSERVER_MATH_INTERVAL_MATRIX_H_
