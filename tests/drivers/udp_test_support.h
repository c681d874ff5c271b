// Shared by the UDP bridge tests: the WG2 gains through the certificate gate (as wg2-observer-udp
// gets them) and a state datagram from plain values.
#ifndef WG2_TESTS_DRIVERS_UDP_TEST_SUPPORT_H_
#define WG2_TESTS_DRIVERS_UDP_TEST_SUPPORT_H_

#include <stdexcept>

#include "drivers/udp_datagram.h"
#include "verify/certificate_gate.h"
#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"

namespace wg2::testing {

// The certified WG2 design at omega_max 20 rad/s, passed through the gate once per process.
inline const CertifiedGains& UdpTestGains() {
  static const CertifiedGains gains = [] {
    GateResult gate = GateCertificate(BuiltinWg2Model(), DesignedWg2Certificate());
    if (!gate.accepted()) throw std::runtime_error("gate refused the designed WG2 certificate: " + gate.Message());
    return *gate.gains;
  }();
  return gains;
}

inline UdpStateBytes StateBytes(std::uint32_t session, std::uint32_t sequence, double t,
                                double q1 = 0.1, double q2 = -0.2, double dq1 = 0.3,
                                double dq2 = -0.1, double tau1 = 0.05, double tau2 = 0.01) {
  UdpStateDatagram s;
  s.dof = 2;
  s.session = session;
  s.sequence = sequence;
  s.t = t;
  s.q = {q1, q2};
  s.dq = {dq1, dq2};
  s.tau = {tau1, tau2};
  UdpStateBytes bytes;
  EncodeState(s, &bytes);
  return bytes;
}

}  // namespace wg2::testing

#endif  // WG2_TESTS_DRIVERS_UDP_TEST_SUPPORT_H_
