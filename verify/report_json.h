// The machine-readable form of a verification report (wg2-verify-gains --json):
//   {"format": "wg2-verify-report/1", "certified": bool, "seconds": s, "zeta_upper": ...,
//    "alpha_proven": ..., "figures": {...}, "hypotheses": [{"id", "title", "status", "reason",
//    "margin", "counterexample": {"q": [...], "dq": [...]}}, ...]}
// status is "proven", "refuted" or "undecided"; "counterexample" only when a failing state is known.
// Non-finite numbers (a bound that could not be proven) are written as null.
#ifndef WG2_VERIFY_REPORT_JSON_H_
#define WG2_VERIFY_REPORT_JSON_H_

#include <string>

#include "verify/verify_certificate.h"

namespace wg2 {

inline constexpr const char* kVerifyReportFormat = "wg2-verify-report/1";

std::string VerifyReportToJson(const VerifyReport& report);

}  // namespace wg2

#endif  // WG2_VERIFY_REPORT_JSON_H_
