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
  // The verifications below share verify's workspace tree (VerifySession): each later one evaluates
  // only the cells the earlier ones did not reach, and reuses their cell bounds.
  VerifySession session;
  design.gate = GateCertificate(model, result.certificate, verify_options, &session);
  if (!design.gate.accepted()) return design;

  // Restated while verify's figures improve: its search for alpha refines until the claim is
  // decided and then until its gap stops shrinking, so a higher claim gets a higher proven figure
  // (PUMA 560: the design's 7.13 gave alpha >= 7.47, the restated 7.45 gave 7.82). With the
  // session's cell bounds each further verification costs only the cells it adds.
  for (int round = 0; round < kMaxRestatements; ++round) {
    const VerifyFigures& proven = design.gate.report->figures;
    const double gain = round == 0 ? 0.0 : kRestatementGain;  // the design's own figures: any gain
    Certificate restated = result.certificate;
    const double alpha_direct = (1.0 - kRestatedMargin) * proven.alpha_direct;
    if (alpha_direct > (1.0 + gain) * restated.alpha) restated.alpha = alpha_direct;
    const double bound = (1.0 + kRestatedMargin) * proven.ultimate_bound_per_kappa;
    if (std::isfinite(bound) && bound > 0.0 && bound < (1.0 - gain) * restated.ultimate_bound_per_kappa) {
      restated.ultimate_bound_per_kappa = bound;
    }
    if (restated.alpha == result.certificate.alpha &&
        restated.ultimate_bound_per_kappa == result.certificate.ultimate_bound_per_kappa) {
      break;
    }
    GateResult again = GateCertificate(model, restated, verify_options, &session);
    if (!again.accepted()) break;  // the last certificate accepted is kept
    result.figures_from_verify = true;
    result.certificate = std::move(restated);
    design.gate = std::move(again);
  }
  return design;
}

}  // namespace wg2
