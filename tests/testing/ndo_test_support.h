// Test-only support for the observer: gains without the certificate gate, and a certificate of
// sampled (not certified) figures like the design's, so that observer and driver tests need neither
// the design nor the verification. Production code gets CertifiedGains only from
// verify/certificate_gate.h.
#ifndef WG2_TESTS_TESTING_NDO_TEST_SUPPORT_H_
#define WG2_TESTS_TESTING_NDO_TEST_SUPPORT_H_

#include <Eigen/Core>

#include "observer/certificate.h"
#include "observer/ndo.h"
#include "observer/robot_model.h"

namespace wg2::testing {

// The friend of CertifiedGains that tests use instead of the gate.
struct NdoTestAccess {
  static CertifiedGains Gains(const RobotModel& model, const Certificate& certificate) {
    return CertifiedGains(model, certificate);
  }
};

// A certificate in the shape wg2-design-gains writes, from sampling instead of proofs:
//   Y = s M(q_c), q_c the centre of the q-box, s the largest scale with eig(Y M(q)^-1) <= omega_max
//   on a grid of the q-box (so L's eigenvalues reach omega_max where M(q) is smallest);
//   zeta = 1.05 max |dM/dt|_2 over the grid x the velocity vertices; M_* = M_c + rho I with
//   rho = 1.01 max lambda_max(M(q) - M_c); m_min = 0.99 min lambda_min(M(q));
//   alpha the largest value with Y + Y^T - zeta I - 2 alpha M_* >= 0; Gamma = 2 alpha X^T M_* X;
//   the ultimate bound per kappa sqrt(lambda_max(M_*) / m_min) cond(X) / alpha (docs/design.md).
// rate_hz <= 0: the model's rate.
Certificate SampledCertificate(const RobotModel& model, double omega_max, double rate_hz = 0.0);

// NdoTestAccess::Gains(model, SampledCertificate(model, omega_max, rate_hz)).
CertifiedGains SampledGains(const RobotModel& model, double omega_max, double rate_hz = 0.0);

// The same certificate with a given Y (X, Gamma, alpha, ... recomputed from it).
Certificate CertificateWithY(const RobotModel& model, const Eigen::MatrixXd& Y, double omega_max,
                             double rate_hz = 0.0);

}  // namespace wg2::testing

#endif  // WG2_TESTS_TESTING_NDO_TEST_SUPPORT_H_
