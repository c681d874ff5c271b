// The gate between a certificate and the run-time observer (observer/ndo.h): the only way to obtain
// CertifiedGains, and so to configure an NDO. A certificate passes when
//   1. it is for this model: same joint count, and the model's SHA-256 (observer/io/model_hash.h)
//      equals the certificate's model.sha256;
//   2. the independent verification (verify/verify_certificate.h) proves every hypothesis of the
//      stability theorem for its gains, workspace and rate, including the stability of the discrete
//      recursion the observer runs (backward Euler at the certificate's rate, observer/ndo.h).
// Otherwise it is refused with every reason found; no gains are handed out.
//
// Not real-time (verification takes up to its time budget). This target (wg2_observer_certified)
// links the verify library; the observer core (wg2_observer) does not, so observer/ stays below
// verify/ in the dependency order.
//
//   const wg2::GateResult gate = wg2::GateCertificate(model, wg2::LoadCertificateFile(path));
//   if (!gate.accepted()) throw ... gate.Message();
//   wg2::NdoXd ndo(*gate.gains, options);
#ifndef WG2_VERIFY_CERTIFICATE_GATE_H_
#define WG2_VERIFY_CERTIFICATE_GATE_H_

#include <optional>
#include <string>
#include <vector>

#include "observer/certificate.h"
#include "observer/ndo.h"
#include "observer/robot_model.h"
#include "verify/verify_certificate.h"

namespace wg2 {

struct GateResult {
  std::optional<CertifiedGains> gains;  // set exactly when the certificate passed
  std::vector<std::string> reasons;     // why it was refused (empty when accepted)
  std::optional<VerifyReport> report;   // the verification's report, when it ran

  bool accepted() const { return gains.has_value(); }
  // "accepted", or the reasons, one per line.
  std::string Message() const;
};

// Checks `certificate` against `model` (see the file comment). Never throws for a bad certificate:
// a refusal is a result.
GateResult GateCertificate(const RobotModel& model, const Certificate& certificate,
                        const VerifyOptions& options = {}, VerifySession* session = nullptr);

// For commands: the certified gains, or InputError(source, 0, "certificate", reasons) naming the
// certificate file (exit code 1, docs/conventions.md section 8).
CertifiedGains RequireCertifiedGains(const RobotModel& model, const Certificate& certificate,
                                     const std::string& source, const VerifyOptions& options = {});

}  // namespace wg2

#endif  // WG2_VERIFY_CERTIFICATE_GATE_H_
