// The design as the commands deliver it: DesignGains (design/gain_design.h), then the gate every
// driver uses (verify/certificate_gate.h), so that a certificate the design hands out is one the
// observer runs. Design may use verify (README.md, "Architecture"); verify never uses design.
//
// The stated figures are restated at what verify proves for the final gains, so that a certificate
// has one definition of each and no figure worse than the proof:
//   alpha           the design solves the LMI with the relaxation 2Y - zeta I - 2 alpha M_* >= 0
//                   (docs/design.md); verify proves the rate of eq 8 itself, the minimum over the
//                   workspace of lambda_min(Y + Y^T - dM/dt, 2 M(q)), which is larger (WG2: 19.1
//                   against 17.5 1/s). The certificate states the larger, backed off by
//                   kRestatedMargin; the relaxed one stays in result.certification.alpha.
//   ultimate bound  sqrt(P_max / P_min) / alpha, P the eigenvalues of X^T M(q) X over the workspace:
//                   the design's own enclosure of P through cond(X) and the range of M is 30 times
//                   looser for WG2 (8.35 s against 0.269 s); the certificate states verify's.
// The restated certificate is gated again (it is what gets written), and restated again from that
// verification's figures while they improve on it by more than kRestatementGain, at most
// kMaxRestatements times in all; should the gate refuse one, the last certificate accepted is kept.
#ifndef WG2_DESIGN_GATED_DESIGN_H_
#define WG2_DESIGN_GATED_DESIGN_H_

#include "design/gain_design.h"
#include "observer/robot_model.h"
#include "verify/certificate_gate.h"
#include "verify/verify_certificate.h"

namespace wg2 {

// Relative back-off of a restated figure from verify's bound (alpha down, the ultimate bound up),
// so that the second verification, whose searches stop at a relative gap of 1e-3, proves it again.
inline constexpr double kRestatedMargin = 2e-3;
// A figure is restated when verify's improves on the certificate's by more than this (relative).
inline constexpr double kRestatementGain = 1e-2;
inline constexpr int kMaxRestatements = 3;

struct GatedDesign {
  DesignResult result;  // result.certificate: the certificate to write (when accepted)
  GateResult gate;      // the gate's verdict on exactly that certificate (empty unless certified)
  bool accepted() const { return result.status == DesignStatus::kCertified && gate.accepted(); }
};

GatedDesign DesignAndGate(const RobotModel& model, const DesignOptions& options,
                          const VerifyOptions& verify_options);

}  // namespace wg2

#endif  // WG2_DESIGN_GATED_DESIGN_H_
