// The CSV files of docs/conventions.md section 8 (generic CSV handling: observer/io/csv.h):
//   recorded log   t,q1..qn,dq1..dqn,tau1..taun[,further columns, kept and ignored by the observer]
//   estimates      t,tau_d1..n,tau_fri1..n,tau_int1..n,fault   (fault: the NdoStatus bits, 0 = ok)
//   profile        t,tau_int1..n                               (linear interpolation between rows)
// Columns are found by name, in any order. Every refusal is an InputError naming file, line, column
// and reason.
#ifndef WG2_OBSERVER_IO_LOG_FILES_H_
#define WG2_OBSERVER_IO_LOG_FILES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "observer/io/torque_profile.h"
#include "observer/io/csv.h"
#include "observer/ndo.h"
#include "observer/robot_model.h"
#include "observer/robot_sample.h"

namespace wg2 {

// A recorded log in memory; each matrix has one column per sample (rows: joints or extra columns).
struct RecordedLog {
  std::string source;
  int dof = 0;
  std::vector<std::string> extra_columns;
  std::vector<double> t;
  Eigen::MatrixXd q, dq, tau, extra;
  std::vector<int> lines;  // file line of each sample

  int samples() const { return static_cast<int>(t.size()); }
  // Sample k as a RobotSample (into a sample sized for this log).
  void GetSample(int k, RobotSample* sample) const;
  // Index of an extra column, or -1.
  int FindExtra(const std::string& name) const;
};

// Column names of a log of `dof` joints: t, q1.., dq1.., tau1.., then `extra`.
std::vector<std::string> RecordedLogColumns(int dof, const std::vector<std::string>& extra);

// Reads a log of `dof` joints. NaN and Inf are accepted in q, dq, tau and further columns (a sensor's
// glitch, which the observer flags and holds through); times must be finite and strictly increasing.
RecordedLog ParseRecordedLog(std::string_view text, const std::string& source, int dof);
RecordedLog ReadRecordedLog(const std::string& path, int dof);

// Refuses a log whose times are not finite and strictly increasing, naming the first offending line
// (ParseRecordedLog applies it; a log made in memory gets the same check).
void CheckLogTimes(const RecordedLog& log);

// The timing of a log against the rate an observer runs at (h = 1 / rate_hz), as the observer will
// treat it (observer/ndo.h): a step within kTimeStepTolerance h of h is regular (integrated, and
// covered by the discrete proof); a step within that tolerance of k h, k >= 2, is a gap of k - 1
// missing rows; any other step is irregular. The observer holds its estimate at the first sample
// after a gap or an irregular step (NdoStatus::kTimeStepMismatch) and resumes with the next regular
// step, as the UDP bridge does with a gap in its sequence numbers.
struct LogTiming {
  double h = 0.0;              // 1 / rate_hz [s]
  double median_step = 0.0;    // [s]
  int regular_steps = 0;
  double max_jitter = 0.0;     // largest |step - h| / h over the regular steps
  int gaps = 0;                // steps of k h, k >= 2
  int missing_rows = 0;        // sum of k - 1 over the gaps
  int irregular_steps = 0;     // every other step
  int first_gap_line = 0, first_irregular_line = 0;  // file lines of the first such sample, or 0
  // One line for people: "steps within +-0.8% of 1 ms; 2 gaps (3 rows missing, first at line 812)".
  std::string Describe() const;
};

// The log's timing against rate_hz. Throws InputError (naming the log and the rate) only when the
// log cannot be run at this rate: when its median step is not within kTimeStepTolerance of h (the
// log was recorded at another rate).
LogTiming CheckLogTiming(const RecordedLog& log, double rate_hz);

// The relative deviation from the median step that computations on a fixed grid accept: loose
// enough for times printed to microseconds at 1 kHz, tight enough to refuse a dropped row.
inline constexpr double kRegularStepTolerance = 0.01;

// For computations on a fixed grid (differentiation, filters): the log's rate [Hz], 1 / its median
// step. Throws InputError naming the first row whose step differs from the median step by more than
// `tolerance` (relative), e.g. a dropped row, with `purpose` (e.g. "model validation") in the reason.
double RequireRegularSteps(const RecordedLog& log, double tolerance, const std::string& purpose);

// Refuses the first sample beyond the observer's sanity limits for `model` (NdoOptions' defaults,
// docs/conventions.md section 9): |dq_i| > 10 velocity_limit_i, |tau_i| > 10 torque_limit_i, q_i more
// than one range width outside position_limits_i. The observer holds through such a sample (a sensor
// fault, not a state); a computation over the whole log (a fit, an RMS) would be ruled by it (one dq
// of 1e200 makes the RMS inf). InputError names the file, the line and the column, with `purpose`.
// Non-finite values are left to the caller's own check.
void RequireSaneSamples(const RecordedLog& log, const RobotModel& model, const std::string& purpose);

// Accumulates a log, then writes it atomically.
class RecordedLogWriter {
 public:
  RecordedLogWriter(int dof, const std::vector<std::string>& extra_columns);
  void Add(const RobotSample& sample);
  void Write(const std::string& path) const;
  const std::string& text() const;

 private:
  int dof_;
  int extra_;
  std::vector<double> row_;
  CsvWriter csv_;
};

// Estimates in memory (one column per sample).
struct EstimatesTable {
  std::string source;
  std::vector<double> t;
  Eigen::MatrixXd tau_d_hat, tau_fri_hat, tau_int_hat;
  std::vector<std::uint32_t> status;
  int samples() const { return static_cast<int>(t.size()); }
};

std::vector<std::string> EstimatesColumns(int dof);

class EstimatesWriter {
 public:
  explicit EstimatesWriter(int dof);
  void Add(double t, const NdoOutputXd& output);
  void Write(const std::string& path) const;
  const std::string& text() const;

 private:
  int dof_;
  std::vector<double> row_;
  CsvWriter csv_;
};

EstimatesTable ReadEstimates(const std::string& path, int dof);

// A user-torque profile of `dof` joints; times finite and strictly increasing, values finite.
TorqueProfile ParseTorqueProfile(std::string_view text, const std::string& source, int dof);
TorqueProfile ReadTorqueProfile(const std::string& path, int dof);

}  // namespace wg2

#endif  // WG2_OBSERVER_IO_LOG_FILES_H_
