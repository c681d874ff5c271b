// Checks of a recorded log (observer/io/log_files.h) before identification uses it. Each refusal is an
// InputError naming the log file, the row's line, the column and the reason, so that a user can find
// the offending sample:
//   - too few samples, or too short a time span, for the filters and the fit;
//   - a non-finite value (NaN, Inf) in t, q, dq or tau (the observer holds through a sensor's NaN; a
//     fit cannot, and dropping samples would break the regular grid the zero-phase filter needs);
//   - times that do not increase strictly, or a time step that is not regular (1% of the median
//     step), which the differentiation on a fixed step h requires;
//   - a joint that does not move when the identification needs it to.
#ifndef WG2_DESIGN_IDENTIFICATION_LOG_CHECKS_H_
#define WG2_DESIGN_IDENTIFICATION_LOG_CHECKS_H_

#include <string>

#include "observer/io/log_files.h"

namespace wg2 {

struct LogRequirements {
  int min_samples = 200;
  double min_duration = 1.0;          // [s]
  double step_tolerance = kRegularStepTolerance;  // relative deviation of a step from the median step
  std::string purpose;                // for messages, e.g. "friction identification"
};

// Returns the log's sample rate [Hz] (1 / median step). Throws InputError otherwise.
double CheckIdentificationLog(const RecordedLog& log, const LogRequirements& requirements);

// Throws InputError(log, 0, "q<joint+1>", ...) when joint `joint` (0-based) moves less than
// min_range [rad or m] (peak to peak) or its velocity never exceeds min_speed [rad/s or m/s]. The
// velocity is `dq` (one row per joint, one column per sample: the one derived from the log's q, since
// a logged velocity may be filtered or missing), or the log's dq column when `dq` is null.
void RequireJointMotion(const RecordedLog& log, int joint, double min_range, double min_speed,
                        const std::string& purpose, const Eigen::MatrixXd* dq = nullptr);

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_LOG_CHECKS_H_
