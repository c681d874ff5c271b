#include "verify/certificate_gate.h"

#include <exception>
#include <stdexcept>
#include <utility>

#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"

namespace wg2 {
namespace internal {

// The one place outside tests that constructs CertifiedGains (a friend of it).
class CertificateGate {
 public:
  static GateResult Check(const RobotModel& model, const Certificate& certificate,
                          const VerifyOptions& options, VerifySession* session) {
    GateResult result;
    if (certificate.dof() != model.dof()) {
      result.reasons.push_back("the certificate is for " + std::to_string(certificate.dof()) +
                               " joints, the model '" + model.name + "' has " +
                               std::to_string(model.dof()));
      return result;
    }
    const std::string sha = ModelSha256(model);
    if (sha != certificate.model_sha256) {
      result.reasons.push_back("model.sha256: the certificate was made for model '" +
                               certificate.model_name + "' with SHA-256 " +
                               certificate.model_sha256 + ", but the model '" + model.name +
                               "' in use has SHA-256 " + sha);
      return result;
    }
    try {
      result.report = VerifyCertificate(model, certificate, options, session);
    } catch (const std::exception& e) {
      result.reasons.push_back(std::string("verification could not run: ") + e.what());
      return result;
    }
    if (!result.report->AllProven()) {
      for (const HypothesisResult& h : result.report->results) {
        if (h.status == HypothesisStatus::kProven) continue;
        const char* verdict = h.status == HypothesisStatus::kRefuted ? "refuted" : "undecided";
        result.reasons.push_back("hypothesis '" + h.id + "' (" + h.title + ") " + verdict + ": " +
                                 h.reason);
      }
      if (result.reasons.empty()) result.reasons.push_back("verification did not prove the certificate");
      return result;
    }
    try {
      result.gains = CertifiedGains(model, certificate);
    } catch (const std::invalid_argument& e) {
      result.reasons.push_back(e.what());
    }
    return result;
  }
};

}  // namespace internal

std::string GateResult::Message() const {
  if (accepted()) return "accepted";
  std::string out;
  for (const std::string& reason : reasons) {
    if (!out.empty()) out += "\n";
    out += reason;
  }
  return out.empty() ? "refused" : out;
}

GateResult GateCertificate(const RobotModel& model, const Certificate& certificate,
                        const VerifyOptions& options, VerifySession* session) {
  return internal::CertificateGate::Check(model, certificate, options, session);
}

CertifiedGains RequireCertifiedGains(const RobotModel& model, const Certificate& certificate,
                                     const std::string& source, const VerifyOptions& options) {
  GateResult gate = GateCertificate(model, certificate, options);
  if (!gate.accepted()) {
    std::string reasons;
    for (const std::string& r : gate.reasons) reasons += "\n  " + r;
    throw InputError(source, 0, "certificate", "refused, the observer will not run these gains:" + reasons);
  }
  return std::move(*gate.gains);
}

}  // namespace wg2
