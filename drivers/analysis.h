// Figures of merit for estimates against a reference (truth or a model), as the commands and the
// examples print them: RMS error per joint relative to the reference's peak, and the 10-90% rise
// time of the estimate after each step of the reference.
#ifndef WG2_DRIVERS_ANALYSIS_H_
#define WG2_DRIVERS_ANALYSIS_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace wg2 {

struct JointError {
  double rms_error = 0.0;       // sqrt(mean((estimate - reference)^2)) [N*m]
  double max_abs_error = 0.0;   // [N*m]
  double peak_reference = 0.0;  // max |reference| [N*m]
  double rms_reference = 0.0;   // [N*m]
  int samples = 0;              // samples compared
  // 100 rms_error / peak_reference (0 when the reference is identically zero).
  double percent_of_peak() const;
};

// The size of an estimate alone (a recording has no truth to compare with), per joint (row).
struct EstimateStatistics {
  int joint = 0;       // 0-based
  double rms = 0.0;    // [N*m]
  double peak = 0.0;   // max |estimate| [N*m]
  double mean = 0.0;   // [N*m]
  int samples = 0;
};
// Over the samples (columns) whose status has no bit of `skip_mask` (all when `status` is null).
std::vector<EstimateStatistics> EstimateStatisticsOf(const Eigen::MatrixXd& estimate,
                                                     const std::vector<std::uint32_t>* status = nullptr,
                                                     std::uint32_t skip_mask = 0);

// Per joint (row), over the samples (columns) whose status has no bit of `skip_mask` (all samples
// when `status` is null).
std::vector<JointError> CompareToReference(const Eigen::MatrixXd& estimate,
                                           const Eigen::MatrixXd& reference,
                                           const std::vector<std::uint32_t>* status = nullptr,
                                           std::uint32_t skip_mask = 0);

struct StepResponse {
  int joint = 0;           // 0-based
  double t_step = 0.0;     // start of the reference's jump [s]
  double from = 0.0, to = 0.0;
  double rise_time = 0.0;  // 10% to 90% of the jump [s]; NaN when the estimate never reaches 90%
  double delay = 0.0;      // t_step to 90% [s]; NaN likewise
};

// Steps of a reference: runs of samples whose rate exceeds 20 peaks per second (a sinusoid of
// frequency f changes at 2 pi f peaks per second, so sinusoids below 3 Hz are not steps) that
// change the value by at least `min_jump_fraction` of the peak. The response is measured up to the
// next step.
std::vector<StepResponse> StepResponses(const std::vector<double>& t, const Eigen::MatrixXd& reference,
                                        const Eigen::MatrixXd& estimate, double min_jump_fraction = 0.2);

// One line per joint: "joint 1: rms error 0.0123 N*m = 4.1% of peak 0.3 N*m (max error ...)".
std::string FormatJointErrors(const std::vector<JointError>& errors, const std::string& indent);

}  // namespace wg2

#endif  // WG2_DRIVERS_ANALYSIS_H_
