// The CSV files of spec section 8 (generic CSV handling: observer/io/csv.h):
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

// Relative tolerance of each time step against h = 1 / rate_hz, and of the drift of t_k from the
// regular grid t_0 + k h, in steps: loose enough for times printed to microseconds, tight enough to
// refuse a dropped or doubled sample and a log at another rate.
inline constexpr double kLogStepTolerance = 0.01;
inline constexpr double kLogDriftTolerance = 0.5;

// Refuses a log whose time step is irregular or not 1 / rate_hz, with the first offending row.
void CheckLogRate(const RecordedLog& log, double rate_hz);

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
