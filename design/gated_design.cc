#include "design/gated_design.h"

#include <algorithm>
#include <cmath>

namespace wg2 {

GatedDesign DesignAndGate(const RobotModel& model, const DesignOptions& options,
                          const VerifyOptions& verify_options) {
  GatedDesign design;
  DesignOptions design_options = options;
  design_options.rate_restated_by_verify = true;
  design.result = DesignGains(model, design_options);
  DesignResult& result = design.result;
  if (result.status != DesignStatus::kCertified) return design;
  // Both verifications below share verify's workspace tree (VerifySession): the second evaluates
  // only the cells the first did not reach.
  VerifySession session;
  design.gate = GateCertificate(model, result.certificate, verify_options, &session);
  if (!design.gate.accepted()) return design;

  const VerifyFigures& proven = design.gate.report->figures;
  Certificate restated = result.certificate;
  const double alpha_direct = (1.0 - kRestatedMargin) * proven.alpha_direct;
  if (alpha_direct > restated.alpha) restated.alpha = alpha_direct;
  const double bound = (1.0 + kRestatedMargin) * proven.ultimate_bound_per_kappa;
  if (std::isfinite(bound) && bound > 0.0 && bound < restated.ultimate_bound_per_kappa) {
    restated.ultimate_bound_per_kappa = bound;
  }
  if (restated.alpha == result.certificate.alpha &&
      restated.ultimate_bound_per_kappa == result.certificate.ultimate_bound_per_kappa) {
    return design;
  }
  GateResult again = GateCertificate(model, restated, verify_options, &session);
  if (!again.accepted()) return design;  // the design's own figures, accepted above
  result.figures_from_verify = true;
  result.certificate = std::move(restated);
  design.gate = std::move(again);
  return design;
}

}  // namespace wg2
