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

namespace wg2::verify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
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

double AddUp(double a, double b) { return (Interval(a) + Interval(b)).upper(); }
double SubDown(double a, double b) { return (Interval(a) - Interval(b)).lower(); }
double DivDown(double a, double b) { return (Interval(a) / Interval(b)).lower(); }
double DivUp(double a, double b) { return (Interval(a) / Interval(b)).upper(); }
double SqrtDown(double a) { return a <= 0.0 ? 0.0 : sqrt(Interval(a)).lower(); }

IMatrix ToInterval(const Eigen::MatrixXd& m) {
  IMatrix out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = Interval(m(i, j));
  }
  return out;
}

IMatrix IntervalIdentity(int n) { return ToInterval(Eigen::MatrixXd::Identity(n, n)); }

IMatrix SymmetricPart(const IMatrix& a) {
  const Eigen::Index n = a.rows();
  IMatrix s(n, n);
  const Interval half(0.5);
  for (Eigen::Index i = 0; i < n; ++i) {
    s(i, i) = a(i, i);
    for (Eigen::Index j = 0; j < i; ++j) {
      // Interval addition is commutative bit for bit, so s is exactly symmetric.
      s(i, j) = half * (a(i, j) + a(j, i));
      s(j, i) = s(i, j);
    }
  }
  return s;
}

Eigen::MatrixXd Midpoint(const IMatrix& a) {
  Eigen::MatrixXd m(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) m(i, j) = a(i, j).mid();
  }
  return m;
}

IMatrix Intersect(const IMatrix& a, const IMatrix& b, const char* what) {
  IMatrix out(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const std::optional<Interval> x = Intersection(a(i, j), b(i, j));
      if (!x) {
        std::ostringstream message;
        message << "wg2::verify: two enclosures of " << what << "(" << i << "," << j
                << ") are disjoint: " << a(i, j) << " and " << b(i, j)
                << " (an enclosure is unsound; no proof can be trusted)";
        throw std::logic_error(message.str());
      }
      out(i, j) = *x;
    }
  }
  return out;
}

double MaxMagnitude(const IMatrix& a) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      m = std::max({m, std::fabs(a(i, j).lower()), std::fabs(a(i, j).upper())});
    }
  }
  return m;
}

double MaxMignitude(const IMatrix& a) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const Interval& x = a(i, j);
      if (CertainlyPositive(x)) m = std::max(m, x.lower());
      if (CertainlyNegative(x)) m = std::max(m, -x.upper());
    }
  }
  return m;
}

bool CertainlyPositiveDefinite(const IMatrix& a) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n) return false;
  IMatrix l = IMatrix::Zero(n, n);
  IVector d(n);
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

bool AllFinite(const IMatrix& a) {
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (!std::isfinite(a(i, j).lower()) || !std::isfinite(a(i, j).upper())) return false;
    }
  }
  return true;
}

// Argument 2 of the header: lambda_min(c) > t proven on the point matrix c - t I, minus the radius
// of s about c (Weyl). -inf when the point test fails.
double WeylLowerBound(const IMatrix& s, const Eigen::MatrixXd& c, double estimate) {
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
  const IMatrix ci = ToInterval(c);
  double slack = kInitialSlackEps * static_cast<double>(n) * kEps * std::max(scale, 1e-300);
  for (int attempt = 0; attempt < kShiftTries; ++attempt, slack *= kSlackGrowth) {
    const double t = SubDown(estimate, slack);
    IMatrix shifted = ci;
    for (Eigen::Index i = 0; i < n; ++i) shifted(i, i) -= Interval(t);
    if (CertainlyPositiveDefinite(shifted)) return SubDown(t, radius);
  }
  return -kInf;
}

// The lower end of the last LDL^T pivot of a symmetric enclosure, or -inf when an earlier pivot
// is not certainly positive: the enclosure is certainly positive definite exactly when this is > 0.
double LastPivotLower(const IMatrix& a) {
  const Eigen::Index n = a.rows();
  IMatrix l = IMatrix::Zero(n, n);
  IVector d(n);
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
double Refine(double lo, double hi, const CentredEnclosure& a, const CentredEnclosure& b,
              const Eigen::MatrixXd& vectors) {
  const Eigen::Index n = vectors.rows();
  if (!(hi > lo) && std::isfinite(lo)) return lo;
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
      if (value > 0.0) attempt(lo + value / slope * (1.0 - kNewtonOvershoot));
    }
  }
  for (int k = 0; k < kBisections && fail > lo; ++k) {
    const double mid = std::isfinite(lo) ? 0.5 * (lo + fail) : fail - (std::fabs(fail) + 1.0);
    if (!(mid < fail) || (std::isfinite(lo) && !(mid > lo))) break;
    attempt(mid);
    if (std::isfinite(lo) && fail - lo <= kRefineTolerance * (std::fabs(fail) + std::fabs(lo))) break;
  }
  return lo;
}

// Argument 2 of the header alone (no refinement): a cheap first bound.
double WeylOnly(const IMatrix& a) {
  const IMatrix s = SymmetricPart(a);
  if (!AllFinite(s)) return -kInf;
  const Eigen::MatrixXd c = Midpoint(s);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return -kInf;
  return WeylLowerBound(s, c, solver.eigenvalues()(0));
}

// The T-congruence bound of the header on flat enclosures (no refinement).
double CongruenceLowerBound(const IMatrix& as, const IMatrix& bs, const Eigen::MatrixXd& bm) {
  const Eigen::Index n = as.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(bm);
  if (llt.info() != Eigen::Success) return -kInf;
  // T = L^-1: any invertible point matrix gives an exact congruence; this one makes T B T^T ~ I,
  // and lambda_min(A, B) >= c / d with c <= lambda_min(T A T^T) and d bounding T B T^T.
  const Eigen::MatrixXd t = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  if (!t.allFinite()) return -kInf;
  const IMatrix ti = ToInterval(t);
  const IMatrix c = ti * as * ti.transpose();
  const IMatrix d = ti * bs * ti.transpose();
  const double c_lo = WeylOnly(c);
  const double d_lo = WeylOnly(d);
  const double d_hi = -WeylOnly(IMatrix(-d));
  if (!(d_lo > 0.0) || !std::isfinite(c_lo) || !std::isfinite(d_hi)) return -kInf;
  return c_lo >= 0.0 ? DivDown(c_lo, d_hi) : DivDown(c_lo, d_lo);
}

}  // namespace

IMatrix CentredEnclosure::Flat() const {
  IMatrix f = centre;
  for (size_t b = 0; b < slopes.size(); ++b) f += offsets[b] * slopes[b];
  if (naive.size() == 0) return f;
  return Intersect(f, naive, "a centred form");
}

CentredEnclosure CentredEnclosure::Congruent(const Eigen::MatrixXd& p) const {
  const IMatrix pi = ToInterval(p);
  const IMatrix pt = pi.transpose();
  CentredEnclosure out;
  out.centre = pt * centre * pi;
  out.offsets = offsets;
  for (const IMatrix& s : slopes) out.slopes.push_back(pt * s * pi);
  if (naive.size()) out.naive = pt * naive * pi;
  return out;
}

CentredEnclosure CentredEnclosure::Minus(const Interval& mu, const CentredEnclosure& g) const {
  CentredEnclosure out;
  out.centre = centre - mu * g.centre;
  out.offsets = offsets;
  const size_t count = std::max(slopes.size(), g.slopes.size());
  for (size_t b = 0; b < count; ++b) {
    const Eigen::Index n = centre.rows();
    IMatrix s = b < slopes.size() ? slopes[b] : IMatrix(IMatrix::Zero(n, n));
    if (b < g.slopes.size()) s -= mu * g.slopes[b];
    out.slopes.push_back(s);
    if (b >= offsets.size()) out.offsets.push_back(g.offsets[b]);
  }
  if (naive.size() || g.naive.size()) {
    const IMatrix fa = naive.size() ? naive : Flat();
    const IMatrix fg = g.naive.size() ? g.naive : g.Flat();
    out.naive = fa - mu * fg;
  }
  return out;
}

CentredEnclosure CentredEnclosure::Constant(const IMatrix& a) {
  CentredEnclosure out;
  out.centre = a;
  return out;
}

double LambdaMinLowerBound(const IMatrix& a) {
  return LambdaMinLowerBound(CentredEnclosure::Constant(a));
}

double LambdaMinLowerBound(const CentredEnclosure& a) {
  const Eigen::Index n = a.centre.rows();
  if (n == 0 || a.centre.cols() != n) return -kInf;
  const IMatrix s = SymmetricPart(a.Flat());
  if (!AllFinite(s)) return -kInf;
  const Eigen::MatrixXd c = Midpoint(s);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> flat(c, Eigen::EigenvaluesOnly);
  if (flat.info() != Eigen::Success || !flat.eigenvalues().allFinite()) return -kInf;
  const double lo = WeylLowerBound(s, c, flat.eigenvalues()(0));
  // Eigenvectors of the centre value (the centred form's expansion point).
  const Eigen::MatrixXd centre = Midpoint(SymmetricPart(a.centre));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(centre);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return lo;
  return Refine(lo, solver.eigenvalues()(0), a, CentredEnclosure::Constant(IntervalIdentity(static_cast<int>(n))),
                solver.eigenvectors());
}

double LambdaMaxUpperBound(const IMatrix& a) {
  const IMatrix minus = -a;
  return -LambdaMinLowerBound(minus);
}

double GeneralizedLambdaMinLowerBound(const IMatrix& a, const IMatrix& b) {
  return GeneralizedLambdaMinLowerBound(CentredEnclosure::Constant(a), CentredEnclosure::Constant(b));
}

double GeneralizedLambdaMinLowerBound(const CentredEnclosure& a, const CentredEnclosure& b) {
  const IMatrix as = SymmetricPart(a.Flat());
  const IMatrix bs = SymmetricPart(b.Flat());
  if (!AllFinite(as) || !AllFinite(bs)) return -kInf;
  // B > 0 for every B' in b is what makes "A - mu B > 0" mean lambda_min(A, B) > mu.
  if (!(WeylOnly(bs) > 0.0) && !(LambdaMinLowerBound(b) > 0.0)) return -kInf;
  const Eigen::MatrixXd bm = Midpoint(bs);
  const double lo = CongruenceLowerBound(as, bs, bm);
  const Eigen::MatrixXd ac = Midpoint(SymmetricPart(a.centre));
  const Eigen::MatrixXd bc = Midpoint(SymmetricPart(b.centre));
  if (Eigen::LLT<Eigen::MatrixXd>(bc).info() != Eigen::Success) return lo;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(ac, bc);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return lo;
  return Refine(lo, solver.eigenvalues()(0), a, b, solver.eigenvectors());
}

EigenEstimate GeneralizedLambdaMinEstimate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EigenEstimate out;
  const Eigen::MatrixXd as = 0.5 * (a + a.transpose());
  if (!as.allFinite()) return out;
  if (b.size() == 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(as);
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
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(as, bs);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return out;
  out.ok = true;
  out.value = solver.eigenvalues()(0);
  out.vector = solver.eigenvectors().col(0);
  return out;
}

double RayleighQuotientUpperBound(const IMatrix& a, const IMatrix& b, const Eigen::VectorXd& u) {
  const IVector ui = ToInterval(u);
  const IMatrix as = SymmetricPart(a);
  const IMatrix bs = SymmetricPart(b);
  const Interval num = (ui.transpose() * as * ui)(0, 0);
  const Interval den = (ui.transpose() * bs * ui)(0, 0);
  if (!CertainlyPositive(den)) return kInf;
  const double q = (num / den).upper();
  return std::isfinite(q) ? q : kInf;
}

IMatrix InverseEnclosure(const IMatrix& a) {
  const Eigen::Index n = a.rows();
  IMatrix whole(n, n);
  whole.setConstant(Interval::Whole());
  const Eigen::MatrixXd m = Midpoint(a);
  if (!m.allFinite()) return whole;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  if (!lu.isInvertible()) return whole;
  const Eigen::MatrixXd r = lu.inverse();
  if (!r.allFinite()) return whole;
  const IMatrix ri = ToInterval(r);
  const IMatrix e = ri * a - IntervalIdentity(static_cast<int>(n));
  double norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval row(0.0);
    for (Eigen::Index j = 0; j < n; ++j) row += abs(e(i, j));
    norm = std::max(norm, row.upper());
  }
  if (!(norm < 1.0)) return whole;
  const Interval en(norm);
  const double delta = (en / (Interval(1.0) - en)).upper();
  IMatrix correction(n, n);
  correction.setConstant(Interval(-delta, delta));
  IMatrix inverse = ri + correction * ri;
  return inverse;
}

}  // namespace wg2::verify
