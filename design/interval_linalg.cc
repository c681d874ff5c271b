#include "design/interval_linalg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "observer/math/constants.h"
#include "observer/math/dense_eigen.h"

namespace wg2 {
namespace {

// Attempts of the LDL^T proof, the shift growing by kShiftGrowth each time.
constexpr int kShiftAttempts = 12;
constexpr double kShiftGrowth = 8.0;
// Bisection steps of Refined().
constexpr int kRefinementSteps = 10;

// Gershgorin: lambda_max(S) <= max_i (S_ii + sum_{j != i} |S_ij|), summed with upward rounding.
double GershgorinUpper(const IntervalMatrix& s) {
  double best = -kInf;
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    Interval sum(s(i, i).upper());
    for (Eigen::Index j = 0; j < s.cols(); ++j) {
      if (j != i) sum += Interval(Magnitude(s(i, j)));
    }
    best = std::max(best, sum.upper());
  }
  return best;
}

// Weyl's bound treats the radius as isotropic. Bisection between the centre's eigenvalue and the
// proven bound `upper`, each step a direct proof that mu I - S is positive definite for every S in
// the interval matrix (interval LDL^T on the whole matrix, not its midpoint), recovers what an
// anisotropic radius allows (e.g. a large uncertain M_11 next to a small, sharp M_33).
// It stops once the bound is at or below `enough` (LambdaMaxUpper), so a result above it is the
// same as without.
double Refined(const IntervalMatrix& s, double estimate, double upper, double enough) {
  const Eigen::Index n = s.rows();
  if (n < 2 || !std::isfinite(upper)) return upper;
  double lo = estimate;
  double hi = upper;
  for (int step = 0; step < kRefinementSteps && hi - lo > 1e-3 * (hi - estimate) && hi > enough; ++step) {
    const double mu = 0.5 * (lo + hi);
    IntervalMatrix shifted(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        shifted(i, j) = (i == j ? Interval(mu) : Interval(0.0)) - s(i, j);
      }
    }
    if (CertainlyPositiveDefinite(shifted)) {
      hi = mu;
    } else {
      lo = mu;
    }
  }
  return hi;
}

}  // namespace

bool CertainlyPositiveDefinite(const IntervalMatrix& a) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n || !AllFinite(a)) return false;
  const UpwardRoundingScope upward;  // interval arithmetic only (interval.h)
  const IntervalMatrix p = Symmetrized(a, "a symmetric interval matrix");
  // Symmetric pivoting, largest diagonal first: then the error of a large, uncertain block
  // reaches the small pivots only through the (small) multipliers, which keeps the proof tight when
  // the uncertainty is anisotropic. Any order is sound.
  std::vector<Eigen::Index> order(n);
  for (Eigen::Index i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&p](Eigen::Index x, Eigen::Index y) {
    return p(x, x).mid() > p(y, y).mid();
  });
  // LDL^T: d_j = p_jj - sum_k l_jk^2 d_k, l_ij = (p_ij - sum_k l_ik l_jk d_k) / d_j (k < j).
  IntervalMatrix l = IntervalMatrix::Zero(n, n);
  IntervalVector d(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval dj = p(order[j], order[j]);
    for (Eigen::Index k = 0; k < j; ++k) dj -= square(l(j, k)) * d(k);
    if (!CertainlyPositive(dj)) return false;
    d(j) = dj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Interval v = p(order[i], order[j]);
      for (Eigen::Index k = 0; k < j; ++k) v -= l(i, k) * l(j, k) * d(k);
      l(i, j) = v / dj;
    }
  }
  return true;
}

double LambdaMax(const Eigen::MatrixXd& s) {
  if (s.rows() == 1) return s(0, 0);
  SymmetricEigenSolver solver = SymmetricEigen(s, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(s.rows() - 1);
}

double LambdaMin(const Eigen::MatrixXd& s) {
  if (s.rows() == 1) return s(0, 0);
  SymmetricEigenSolver solver = SymmetricEigen(s, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(0);
}

double LambdaMaxUpper(const IntervalMatrix& a, double enough) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n || !AllFinite(a)) return kInf;
  // Interval arithmetic only (observer/math/interval.h), but for the eigen-solver below; the
  // doubles of the radius and the shifts round upward, which any of their values allows.
  const UpwardRoundingScope upward;
  const IntervalMatrix s = Symmetrized(a, "a symmetric interval matrix");
  Eigen::MatrixXd centre(n, n);
  Interval radius_norm(0.0);  // |Ar|_inf, summed with upward rounding
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval row(0.0);
    double row_scale = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      centre(i, j) = s(i, j).mid();
      row += Interval(s(i, j).rad());
      row_scale += std::fabs(centre(i, j));
    }
    radius_norm = Interval(std::max(radius_norm.upper(), row.upper()));
    scale = std::max(scale, row_scale);
  }
  const double gershgorin = GershgorinUpper(s);
  if (!(scale > 0.0)) return std::min(gershgorin, radius_norm.upper());  // centre is zero
  double estimate = 0.0;
  {
    const NearestRoundingSection nearest;  // a double eigen-solver, whatever the caller's scope
    estimate = LambdaMax(centre);
  }
  // A shift a few times the rounding error of a backward-stable eigen-solver and of the LDL^T.
  double eta = 8.0 * static_cast<double>(n) * kEps * scale + std::numeric_limits<double>::min();
  for (int attempt = 0; attempt < kShiftAttempts; ++attempt, eta *= kShiftGrowth) {
    const double mu = estimate + eta;
    if (!std::isfinite(mu)) break;
    IntervalMatrix shifted(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        shifted(i, j) = (i == j ? Interval(mu) : Interval(0.0)) - Interval(centre(i, j));
      }
    }
    if (CertainlyPositiveDefinite(shifted)) {
      return Refined(s, estimate, std::min(gershgorin, AddUp(mu, radius_norm.upper())), enough);
    }
  }
  return Refined(s, estimate, gershgorin, enough);
}

double LambdaMinLower(const IntervalMatrix& a) { return -LambdaMaxUpper(-a); }

double SpectralNormUpper(const IntervalMatrix& a) {
  return std::max(LambdaMaxUpper(a), LambdaMaxUpper(-a));
}

}  // namespace wg2
