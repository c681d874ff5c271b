// Offline zero-phase filtering and differentiation of logged signals, for identification: a
// second-order Butterworth low-pass run forward and then backward (filtfilt), so that the result has
// no phase lag and the squared magnitude of the Butterworth response,
//
//   |H(f)|^2 = 1 / (1 + (f / f_c)^4),
//
// i.e. an effective fourth-order low-pass whose gain is 1 - 6e-6 at f_c / 20: a 10 Hz cutoff leaves
// the 0.1-0.7 Hz content of an exciting trajectory untouched, while quantization noise of the
// encoder, differentiated twice, is removed above f_c.
//
// Design (the textbook bilinear transform with prewarping, e.g. Oppenheim & Schafer sec. 7.1):
//   K = tan(pi f_c / f_s),  n = 1 / (1 + sqrt(2) K + K^2)
//   b0 = K^2 n, b1 = 2 b0, b2 = b0,  a1 = 2 (K^2 - 1) n,  a2 = (1 - sqrt(2) K + K^2) n
//   y_k = b0 x_k + b1 x_{k-1} + b2 x_{k-2} - a1 y_{k-1} - a2 y_{k-2}        (DC gain 1)
// Edges as in scipy.signal.filtfilt: the signal is extended at each end by its odd reflection about
// the end value (2 x_0 - x_j), over `pad` samples (default 3 f_s / f_c: several time constants), and
// each pass starts from the filter's steady state for its first input, so a constant or a ramp
// passes through unchanged up to the ends.
//
// Derivatives: central differences of the filtered positions (one-sided at the ends), twice for the
// acceleration. The operations are linear and time-invariant, so filtering positions then
// differentiating equals differentiating then filtering, away from the ends.
#ifndef WG2_DESIGN_IDENTIFICATION_ZERO_PHASE_FILTER_H_
#define WG2_DESIGN_IDENTIFICATION_ZERO_PHASE_FILTER_H_

#include <Eigen/Core>

namespace wg2 {

struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;  // numerator
  double a1 = 0.0, a2 = 0.0;            // denominator (a0 = 1)
};

// Second-order Butterworth low-pass. cutoff_hz [Hz] in (0, rate_hz / 2); throws
// std::invalid_argument naming the value otherwise.
Biquad ButterworthLowPass(double cutoff_hz, double rate_hz);

// One causal pass y = filter(x), starting from the steady state for x(0).
Eigen::VectorXd FilterForward(const Biquad& filter, const Eigen::VectorXd& x);

// Zero-phase forward-backward filtering with odd-reflection padding of `pad` samples at each end
// (clipped to size - 1; pad < 0: the default 3 f_s / f_c is the caller's, see ZeroPhaseLowPass).
Eigen::VectorXd FiltFilt(const Biquad& filter, const Eigen::VectorXd& x, int pad);

// FiltFilt with the Butterworth of ButterworthLowPass(cutoff_hz, rate_hz) and pad 3 f_s / f_c.
Eigen::VectorXd ZeroPhaseLowPass(const Eigen::VectorXd& x, double cutoff_hz, double rate_hz);

// d x / dt by central differences at step h [s] (one-sided at the two ends); x.size() >= 2.
Eigen::VectorXd CentralDifference(const Eigen::VectorXd& x, double h);

// Positions of one joint [rad or m] sampled at rate_hz, filtered: q, dq, ddq.
struct ZeroPhaseStates {
  Eigen::VectorXd q, dq, ddq;
};
ZeroPhaseStates ZeroPhaseDerivatives(const Eigen::VectorXd& q, double cutoff_hz, double rate_hz);

// ZeroPhaseDerivatives of every joint of a log's positions `q` (one row per joint, one column per
// sample): q, dq and ddq in the same layout.
struct JointStates {
  Eigen::MatrixXd q, dq, ddq;
};
JointStates ZeroPhaseJointStates(const Eigen::MatrixXd& q, double cutoff_hz, double rate_hz);

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_ZERO_PHASE_FILTER_H_
