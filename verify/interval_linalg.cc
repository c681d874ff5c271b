#include "verify/interval_linalg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "observer/math/constants.h"
#include "observer/math/dense_eigen.h"

namespace wg2::verify {
namespace {

// Tries of the shift in LambdaMinLowerBound: the double eigensolver's lambda_min is within a small
// multiple of eps ||C|| of the truth; the slack starts there and grows by kSlackGrowth per try.
constexpr int kShiftTries = 8;
constexpr double kInitialSlackEps = 16.0;
constexpr double kSlackGrowth = 16.0;
// Refinement of a lower bound towards the centre's lambda_min: Newton steps on the last pivot
// overshoot the estimated root by this fraction; then at most kBisections bisection steps, stopping
// when the bracket is this small relative to the values.
constexpr double kNewtonOvershoot = 1e-3;
constexpr int kBisections = 10;
constexpr double kRefineTolerance = 1e-9;

}  // namespace


bool CertainlyPositiveDefinite(const IntervalMatrix& a) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n) return false;
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  IntervalMatrix l = IntervalMatrix::Zero(n, n);
  IntervalVector d(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval dj = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) dj -= square(l(j, k)) * d(k);
    if (!CertainlyPositive(dj)) return false;
    d(j) = dj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Interval s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= l(i, k) * l(j, k) * d(k);
      l(i, j) = s / dj;
    }
  }
  return true;
}

namespace {

// Argument 2 of the header: lambda_min(c) > t proven on the point matrix c - t I, minus the radius
// of s about c (Weyl). -inf when the point test fails.
double WeylLowerBound(const IntervalMatrix& s, const Eigen::MatrixXd& c, double estimate) {
  const Eigen::Index n = s.rows();
  double radius = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval row(0.0);
    double row_scale = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double r = std::max((Interval(s(i, j).upper()) - Interval(c(i, j))).upper(),
                                (Interval(c(i, j)) - Interval(s(i, j).lower())).upper());
      row += Interval(r);
      row_scale += std::fabs(c(i, j));
    }
    radius = std::max(radius, row.upper());
    scale = std::max(scale, row_scale);
  }
  const IntervalMatrix ci = ToInterval(c);
  double slack = kInitialSlackEps * static_cast<double>(n) * kEps * std::max(scale, 1e-300);
  for (int attempt = 0; attempt < kShiftTries; ++attempt, slack *= kSlackGrowth) {
    const double t = SubDown(estimate, slack);
    IntervalMatrix shifted = ci;
    for (Eigen::Index i = 0; i < n; ++i) shifted(i, i) -= Interval(t);
    if (CertainlyPositiveDefinite(shifted)) return SubDown(t, radius);
  }
  return -kInf;
}

// The lower end of the last LDL^T pivot of a symmetric enclosure, or -inf when an earlier pivot
// is not certainly positive: the enclosure is certainly positive definite exactly when this is > 0.
double LastPivotLower(const IntervalMatrix& a) {
  const Eigen::Index n = a.rows();
  const UpwardRoundingScope upward;  // interval arithmetic only
  IntervalMatrix l = IntervalMatrix::Zero(n, n);
  IntervalVector d(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval dj = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) dj -= square(l(j, k)) * d(k);
    if (j == n - 1) return dj.lower();
    if (!CertainlyPositive(dj)) return -kInf;
    d(j) = dj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Interval s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= l(i, k) * l(j, k) * d(k);
      l(i, j) = s / dj;
    }
  }
  return -kInf;
}

// Raises a proven lower bound `lo` of lambda_min(A, B) towards `hi` (the pencil's value at the
// centre, which no bound over the cell can exceed) with the test "A - mu B > 0", run in the basis
// P of the centre pencil's eigenvectors, largest eigenvalue first: P^T (A - mu B) P is then
// diagonal up to the enclosure's width, its LDL^T pivots are lambda_i - mu plus the perturbation's
// diagonal with the smallest last, and the perturbation enters at first order only through its own
// diagonal entry. (A' - mu B' > 0 with B' > 0 gives u^T A' u / u^T B' u > mu for every u.) The last
// pivot's lower end g(mu) falls with slope ~ (P^T B P)_nn; Newton steps on g from hi, then
// bisection. Only values of mu that pass the test are returned.
// It stops once lo reaches `enough` (lo only rises), so a result below `enough` is the same as
// without it.
double Refine(double lo, double hi, const CentredEnclosure& a, const CentredEnclosure& b,
              const Eigen::MatrixXd& vectors, double enough) {
  const Eigen::Index n = vectors.rows();
  if (!(hi > lo) && std::isfinite(lo)) return lo;
  if (lo >= enough) return lo;
  Eigen::MatrixXd p(n, n);
  for (Eigen::Index k = 0; k < n; ++k) p.col(k) = vectors.col(n - 1 - k);
  const CentredEnclosure pa = a.Congruent(p);
  const CentredEnclosure pb = b.Congruent(p);
  auto g = [&](double mu) { return LastPivotLower(SymmetricPart(pa.Minus(Interval(mu), pb).Flat())); };
  const double slope = pb.centre(n - 1, n - 1).mid();
  double fail = hi;  // smallest mu known to fail (or hi)
  auto attempt = [&](double mu) {
    if (!(mu < fail) || (std::isfinite(lo) && !(mu > lo))) return -kInf;
    const double value = g(mu);
    if (value > 0.0) {
      lo = mu;
    } else {
      fail = mu;
    }
    return value;
  };
  if (slope > 0.0) {
    const double g_hi = g(hi);
    if (g_hi > 0.0) return hi;
    if (std::isfinite(g_hi)) {
      // Newton from above, stepping slightly past the estimated root, then once more from below.
      const double step = -g_hi / slope;
      const double value = attempt(hi - step * (1.0 + kNewtonOvershoot));
      if (value > 0.0 && lo < enough) attempt(lo + value / slope * (1.0 - kNewtonOvershoot));
    }
  }
  for (int k = 0; k < kBisections && fail > lo && !(lo >= enough); ++k) {
    const double mid = std::isfinite(lo) ? 0.5 * (lo + fail) : fail - (std::fabs(fail) + 1.0);
    if (!(mid < fail) || (std::isfinite(lo) && !(mid > lo))) break;
    attempt(mid);
    if (std::isfinite(lo) && fail - lo <= kRefineTolerance * (std::fabs(fail) + std::fabs(lo))) break;
  }
  return lo;
}

// Argument 2 of the header alone (no refinement): a cheap first bound.
double WeylOnly(const IntervalMatrix& a) {
  const IntervalMatrix s = SymmetricPart(a);
  if (!AllFinite(s)) return -kInf;
  const Eigen::MatrixXd c = Midpoint(s);
  SymmetricEigenSolver solver = SymmetricEigen(c, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return -kInf;
  return WeylLowerBound(s, c, solver.eigenvalues()(0));
}

// The T-congruence bound of the header on flat enclosures (no refinement).
double CongruenceLowerBound(const IntervalMatrix& as, const IntervalMatrix& bs, const Eigen::MatrixXd& bm) {
  const Eigen::Index n = as.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(bm);
  if (llt.info() != Eigen::Success) return -kInf;
  // T = L^-1: any invertible point matrix gives an exact congruence; this one makes T B T^T ~ I,
  // and lambda_min(A, B) >= c / d with c <= lambda_min(T A T^T) and d bounding T B T^T.
  const Eigen::MatrixXd t = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  if (!t.allFinite()) return -kInf;
  const IntervalMatrix ti = ToInterval(t);
  IntervalMatrix c, d;
  {
    const UpwardRoundingScope upward;  // interval products only
    c = ti * as * ti.transpose();
    d = ti * bs * ti.transpose();
  }
  const double c_lo = WeylOnly(c);
  const double d_lo = WeylOnly(d);
  const double d_hi = -WeylOnly(IntervalMatrix(-d));
  if (!(d_lo > 0.0) || !std::isfinite(c_lo) || !std::isfinite(d_hi)) return -kInf;
  return c_lo >= 0.0 ? DivDown(c_lo, d_hi) : DivDown(c_lo, d_lo);
}

}  // namespace

IntervalMatrix CentredEnclosure::Flat() const {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  IntervalMatrix f = centre;
  for (size_t b = 0; b < slopes.size(); ++b) f += offsets[b] * slopes[b];
  if (naive.size() == 0) return f;
  return Intersect(f, naive, "a centred form");
}

CentredEnclosure CentredEnclosure::Congruent(const Eigen::MatrixXd& p) const {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  const IntervalMatrix pi = ToInterval(p);
  const IntervalMatrix pt = pi.transpose();
  CentredEnclosure out;
  out.centre = pt * centre * pi;
  out.offsets = offsets;
  for (const IntervalMatrix& s : slopes) out.slopes.push_back(pt * s * pi);
  if (naive.size()) out.naive = pt * naive * pi;
  return out;
}

CentredEnclosure CentredEnclosure::Minus(const Interval& mu, const CentredEnclosure& g) const {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  CentredEnclosure out;
  out.centre = centre - mu * g.centre;
  out.offsets = offsets;
  const size_t count = std::max(slopes.size(), g.slopes.size());
  for (size_t b = 0; b < count; ++b) {
    const Eigen::Index n = centre.rows();
    IntervalMatrix s = b < slopes.size() ? slopes[b] : IntervalMatrix(IntervalMatrix::Zero(n, n));
    if (b < g.slopes.size()) s -= mu * g.slopes[b];
    out.slopes.push_back(s);
    if (b >= offsets.size()) out.offsets.push_back(g.offsets[b]);
  }
  if (naive.size() || g.naive.size()) {
    const IntervalMatrix fa = naive.size() ? naive : Flat();
    const IntervalMatrix fg = g.naive.size() ? g.naive : g.Flat();
    out.naive = fa - mu * fg;
  }
  return out;
}

CentredEnclosure CentredEnclosure::Constant(const IntervalMatrix& a) {
  CentredEnclosure out;
  out.centre = a;
  return out;
}

double LambdaMinLowerBound(const IntervalMatrix& a) {
  return LambdaMinLowerBound(CentredEnclosure::Constant(a));
}

double LambdaMinLowerBound(const CentredEnclosure& a, double enough) {
  const Eigen::Index n = a.centre.rows();
  if (n == 0 || a.centre.cols() != n) return -kInf;
  const IntervalMatrix s = SymmetricPart(a.Flat());
  if (!AllFinite(s)) return -kInf;
  const Eigen::MatrixXd c = Midpoint(s);
  SymmetricEigenSolver flat = SymmetricEigen(c, Eigen::EigenvaluesOnly);
  if (flat.info() != Eigen::Success || !flat.eigenvalues().allFinite()) return -kInf;
  const double lo = WeylLowerBound(s, c, flat.eigenvalues()(0));
  // Eigenvectors of the centre value (the centred form's expansion point).
  const Eigen::MatrixXd centre = Midpoint(SymmetricPart(a.centre));
  SymmetricEigenSolver solver = SymmetricEigen(centre);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return lo;
  return Refine(lo, solver.eigenvalues()(0), a, CentredEnclosure::Constant(IntervalIdentity(static_cast<int>(n))),
                solver.eigenvectors(), enough);
}

double LambdaMaxUpperBound(const IntervalMatrix& a) {
  const IntervalMatrix minus = -a;
  return -LambdaMinLowerBound(minus);
}

double GeneralizedLambdaMinLowerBound(const IntervalMatrix& a, const IntervalMatrix& b) {
  return GeneralizedLambdaMinLowerBound(CentredEnclosure::Constant(a), CentredEnclosure::Constant(b));
}

double GeneralizedLambdaMinLowerBound(const CentredEnclosure& a, const CentredEnclosure& b, double enough) {
  const IntervalMatrix as = SymmetricPart(a.Flat());
  const IntervalMatrix bs = SymmetricPart(b.Flat());
  if (!AllFinite(as) || !AllFinite(bs)) return -kInf;
  // B > 0 for every B' in b is what makes "A - mu B > 0" mean lambda_min(A, B) > mu.
  if (!(WeylOnly(bs) > 0.0) && !(LambdaMinLowerBound(b) > 0.0)) return -kInf;
  const Eigen::MatrixXd bm = Midpoint(bs);
  const double lo = CongruenceLowerBound(as, bs, bm);
  const Eigen::MatrixXd ac = Midpoint(SymmetricPart(a.centre));
  const Eigen::MatrixXd bc = Midpoint(SymmetricPart(b.centre));
  if (Eigen::LLT<Eigen::MatrixXd>(bc).info() != Eigen::Success) return lo;
  GeneralizedSymmetricEigenSolver solver = GeneralizedSymmetricEigen(ac, bc);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return lo;
  return Refine(lo, solver.eigenvalues()(0), a, b, solver.eigenvectors(), enough);
}

EigenEstimate GeneralizedLambdaMinEstimate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EigenEstimate out;
  const Eigen::MatrixXd as = 0.5 * (a + a.transpose());
  if (!as.allFinite()) return out;
  if (b.size() == 0) {
    SymmetricEigenSolver solver = SymmetricEigen(as);
    if (solver.info() != Eigen::Success) return out;
    out.ok = true;
    out.value = solver.eigenvalues()(0);
    out.vector = solver.eigenvectors().col(0);
    return out;
  }
  const Eigen::MatrixXd bs = 0.5 * (b + b.transpose());
  if (!bs.allFinite()) return out;
  const Eigen::LLT<Eigen::MatrixXd> llt(bs);
  if (llt.info() != Eigen::Success) return out;
  GeneralizedSymmetricEigenSolver solver = GeneralizedSymmetricEigen(as, bs);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return out;
  out.ok = true;
  out.value = solver.eigenvalues()(0);
  out.vector = solver.eigenvectors().col(0);
  return out;
}

double RayleighQuotientUpperBound(const IntervalMatrix& a, const IntervalMatrix& b, const Eigen::VectorXd& u) {
  const IntervalVector ui = ToInterval(u);
  const IntervalMatrix as = SymmetricPart(a);
  const IntervalMatrix bs = SymmetricPart(b);
  const Interval num = (ui.transpose() * as * ui)(0, 0);
  const Interval den = (ui.transpose() * bs * ui)(0, 0);
  if (!CertainlyPositive(den)) return kInf;
  const double q = (num / den).upper();
  return std::isfinite(q) ? q : kInf;
}

IntervalMatrix InverseEnclosure(const IntervalMatrix& a) {
  const Eigen::Index n = a.rows();
  IntervalMatrix whole(n, n);
  whole.setConstant(Interval::Whole());
  const Eigen::MatrixXd m = Midpoint(a);
  if (!m.allFinite()) return whole;
  Eigen::MatrixXd r;
  {
    const NearestRoundingSection nearest;  // any approximate inverse is sound; this one is the usual
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
    if (!lu.isInvertible()) return whole;
    r = lu.inverse();
  }
  if (!r.allFinite()) return whole;
  const IntervalMatrix ri = ToInterval(r);
  const IntervalMatrix e = ri * a - IntervalIdentity(static_cast<int>(n));
  double norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval row(0.0);
    for (Eigen::Index j = 0; j < n; ++j) row += abs(e(i, j));
    norm = std::max(norm, row.upper());
  }
  if (!(norm < 1.0)) return whole;
  const Interval en(norm);
  const double delta = (en / (Interval(1.0) - en)).upper();
  IntervalMatrix correction(n, n);
  correction.setConstant(Interval(-delta, delta));
  IntervalMatrix inverse = ri + correction * ri;
  return inverse;
}

}  // namespace wg2::verify
