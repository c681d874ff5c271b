#include "design/identification/zero_phase_filter.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "observer/format.h"
#include "observer/math/constants.h"

namespace wg2 {
namespace {


}  // namespace

Biquad ButterworthLowPass(double cutoff_hz, double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument("sample rate must be positive, got " + FormatNumber(rate_hz, 10));
  }
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * rate_hz)) {
    throw std::invalid_argument("low-pass cutoff " + FormatNumber(cutoff_hz, 10) +
                                " Hz must lie strictly between 0 and half the sample rate (" +
                                FormatNumber(0.5 * rate_hz, 10) + " Hz)");
  }
  const double K = std::tan(kPi * cutoff_hz / rate_hz);
  const double s2 = std::sqrt(2.0);
  const double n = 1.0 / (1.0 + s2 * K + K * K);
  Biquad f;
  f.b0 = K * K * n;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (K * K - 1.0) * n;
  f.a2 = (1.0 - s2 * K + K * K) * n;
  return f;
}

Eigen::VectorXd FilterForward(const Biquad& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd y(x.size());
  if (x.size() == 0) return y;
  // Transposed direct form II; the steady state for a constant input c (DC gain 1, so y = c):
  // z2 = (b2 - a2) c, z1 = (b1 - a1) c + z2.
  const double c = x(0);
  double z2 = (f.b2 - f.a2) * c;
  double z1 = (f.b1 - f.a1) * c + z2;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double out = f.b0 * x(k) + z1;
    z1 = f.b1 * x(k) - f.a1 * out + z2;
    z2 = f.b2 * x(k) - f.a2 * out;
    y(k) = out;
  }
  return y;
}

Eigen::VectorXd FiltFilt(const Biquad& f, const Eigen::VectorXd& x, int pad) {
  const Eigen::Index n = x.size();
  if (n == 0) return x;
  const Eigen::Index p = std::clamp<Eigen::Index>(pad, 0, n - 1);
  Eigen::VectorXd ext(n + 2 * p);
  for (Eigen::Index j = 0; j < p; ++j) {
    ext(j) = 2.0 * x(0) - x(p - j);                 // odd reflection about x(0)
    ext(n + p + j) = 2.0 * x(n - 1) - x(n - 2 - j);  // and about x(n - 1)
  }
  ext.segment(p, n) = x;
  Eigen::VectorXd forward = FilterForward(f, ext);
  Eigen::VectorXd backward = FilterForward(f, forward.reverse().eval()).reverse();
  return backward.segment(p, n);
}

Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff_hz, double rate_hz) {
  const Biquad f = ButterworthLowPass(cutoff_hz, rate_hz);
  const int pad = static_cast<int>(std::ceil(3.0 * rate_hz / cutoff_hz));
  return FiltFilt(f, x, pad);
}

Eigen::VectorXd CentralDifference(const Eigen::VectorXd& x, double h) {
  const Eigen::Index n = x.size();
  if (n < 2) throw std::invalid_argument("a derivative needs at least 2 samples");
  Eigen::VectorXd d(n);
  d(0) = (x(1) - x(0)) / h;
  d(n - 1) = (x(n - 1) - x(n - 2)) / h;
  for (Eigen::Index k = 1; k + 1 < n; ++k) d(k) = (x(k + 1) - x(k - 1)) / (2.0 * h);
  return d;
}

ZeroPhaseStates ZeroPhaseDerivatives(const Eigen::VectorXd& q, double cutoff_hz, double rate_hz) {
  ZeroPhaseStates s;
  const double h = 1.0 / rate_hz;
  s.q = ZeroPhaseLowPass(q, cutoff_hz, rate_hz);
  s.dq = CentralDifference(s.q, h);
  s.ddq = CentralDifference(s.dq, h);
  return s;
}

JointStates ZeroPhaseJointStates(const Eigen::MatrixXd& q, double cutoff_hz, double rate_hz) {
  const Eigen::Index n = q.rows(), count = q.cols();
  JointStates states{Eigen::MatrixXd(n, count), Eigen::MatrixXd(n, count), Eigen::MatrixXd(n, count)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const ZeroPhaseStates s = ZeroPhaseDerivatives(q.row(i).transpose(), cutoff_hz, rate_hz);
    states.q.row(i) = s.q.transpose();
    states.dq.row(i) = s.dq.transpose();
    states.ddq.row(i) = s.ddq.transpose();
  }
  return states;
}

}  // namespace wg2
