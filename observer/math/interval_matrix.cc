#include "observer/math/interval_matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wg2 {

double AddUp(double a, double b) { return (Interval(a) + Interval(b)).upper(); }
double SubDown(double a, double b) { return (Interval(a) - Interval(b)).lower(); }
double DivDown(double a, double b) { return (Interval(a) / Interval(b)).lower(); }
double DivUp(double a, double b) { return (Interval(a) / Interval(b)).upper(); }
double SqrtDown(double a) { return a <= 0.0 ? 0.0 : sqrt(Interval(a)).lower(); }

double WidenUp(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  return x;
}
double WidenDown(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

IntervalMatrix ToInterval(const Eigen::MatrixXd& m) {
  IntervalMatrix out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = Interval(m(i, j));
  }
  return out;
}

IntervalMatrix IntervalIdentity(int n) { return ToInterval(Eigen::MatrixXd::Identity(n, n)); }

Eigen::MatrixXd Midpoint(const IntervalMatrix& a) {
  Eigen::MatrixXd m(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) m(i, j) = a(i, j).mid();
  }
  return m;
}

IntervalMatrix SymmetricPart(const IntervalMatrix& a) {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  const Eigen::Index n = a.rows();
  IntervalMatrix s(n, n);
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

Interval Intersect(const Interval& a, const Interval& b, const char* what) {
  const std::optional<Interval> x = Intersection(a, b);
  if (!x) {
    std::ostringstream message;
    message << "wg2: two enclosures of " << what << " are disjoint: " << a << " and " << b
            << " (an enclosure is unsound; no proof can be trusted)";
    throw std::logic_error(message.str());
  }
  return *x;
}

IntervalMatrix Intersect(const IntervalMatrix& a, const IntervalMatrix& b, const char* what) {
  IntervalMatrix out(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const std::optional<Interval> x = Intersection(a(i, j), b(i, j));
      if (!x) {  // throws, naming the entry (the name is built only then)
        const std::string entry = std::string(what) + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
        Intersect(a(i, j), b(i, j), entry.c_str());
      }
      out(i, j) = *x;
    }
  }
  return out;
}

IntervalMatrix Symmetrized(const IntervalMatrix& a, const char* what) {
  return Intersect(a, a.transpose(), what);
}

double MaxMagnitude(const IntervalMatrix& a) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      m = std::max({m, std::fabs(a(i, j).lower()), std::fabs(a(i, j).upper())});
    }
  }
  return m;
}

double MaxMignitude(const IntervalMatrix& a) {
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

bool AllFinite(const IntervalMatrix& a) {
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (!std::isfinite(a(i, j).lower()) || !std::isfinite(a(i, j).upper())) return false;
    }
  }
  return true;
}

}  // namespace wg2
