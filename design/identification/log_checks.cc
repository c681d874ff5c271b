#include "design/identification/log_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "observer/format.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

int LineOf(const RecordedLog& log, int k) {
  return k >= 0 && k < static_cast<int>(log.lines.size()) ? log.lines[k] : 0;
}

std::string For(const std::string& purpose) { return purpose.empty() ? "" : " for " + purpose; }

}  // namespace

double CheckIdentificationLog(const RecordedLog& log, const LogRequirements& req) {
  const int count = log.samples();
  if (log.q.rows() != log.dof || log.dq.rows() != log.dof || log.tau.rows() != log.dof ||
      log.q.cols() != count || log.dq.cols() != count || log.tau.cols() != count) {
    throw InputError(log.source, 0, "", "inconsistent log: the columns have different lengths");
  }
  for (int k = 0; k < count; ++k) {
    if (!std::isfinite(log.t[k])) {
      throw InputError(log.source, LineOf(log, k), "t", "must be finite, got " + FormatNumber(log.t[k], 9));
    }
    if (k > 0 && !(log.t[k] > log.t[k - 1])) {
      throw InputError(log.source, LineOf(log, k), "t",
                       "times must increase strictly: " + FormatNumber(log.t[k], 9) + " after " +
                           FormatNumber(log.t[k - 1], 9));
    }
    for (int i = 0; i < log.dof; ++i) {
      const struct {
        const char* name;
        double value;
      } cells[] = {{"q", log.q(i, k)}, {"dq", log.dq(i, k)}, {"tau", log.tau(i, k)}};
      for (const auto& cell : cells) {
        if (!std::isfinite(cell.value)) {
          throw InputError(log.source, LineOf(log, k), cell.name + std::to_string(i + 1),
                           "non-finite value " + FormatNumber(cell.value, 9) + For(req.purpose) +
                               ": every sample must be finite (cut the log around sensor faults)");
        }
      }
    }
  }
  const double span = count > 0 ? log.t.back() - log.t.front() : 0.0;
  if (count < req.min_samples || span < req.min_duration) {
    throw InputError(log.source, 0, "",
                     "log too short" + For(req.purpose) + ": " + std::to_string(count) +
                         " samples over " + FormatNumber(span, 9) + " s; needs at least " +
                         std::to_string(req.min_samples) + " samples and " +
                         FormatNumber(req.min_duration, 9) + " s");
  }
  return RequireRegularSteps(log, req.step_tolerance,
                             (req.purpose.empty() ? std::string("identification") : req.purpose) +
                                 " (the zero-phase differentiation)");
}

void RequireJointMotion(const RecordedLog& log, int joint, double min_range, double min_speed,
                        const std::string& purpose, const Eigen::MatrixXd* dq) {
  const std::string column = "q" + std::to_string(joint + 1);
  if (joint < 0 || joint >= log.dof) {
    throw InputError(log.source, 0, column, "the log has no joint " + std::to_string(joint + 1));
  }
  const double range = log.q.row(joint).maxCoeff() - log.q.row(joint).minCoeff();
  const double speed = (dq != nullptr ? *dq : log.dq).row(joint).cwiseAbs().maxCoeff();
  if (!(range >= min_range) || !(speed >= min_speed)) {
    throw InputError(log.source, 0, column,
                     "joint " + std::to_string(joint + 1) + " does not move enough" + For(purpose) +
                         ": q spans " + FormatNumber(range, 9) + " (needs " + FormatNumber(min_range, 9) +
                         "), peak |dq| " + FormatNumber(speed, 9) + " (needs " + FormatNumber(min_speed, 9) + ")");
  }
}

}  // namespace wg2
