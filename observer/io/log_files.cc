#include "observer/io/log_files.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "observer/format.h"
#include "observer/io/atomic_file.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

std::string Indexed(const char* name, int i) { return name + std::to_string(i + 1); }

// Times t[k] (from file line lines[k]) must be finite and strictly increasing.
void CheckTimes(const std::string& source, const std::vector<double>& t, const std::vector<int>& lines) {
  for (size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k])) throw InputError(source, lines[k], "t", "must be finite");
    if (k > 0 && !(t[k] > t[k - 1])) {
      throw InputError(source, lines[k], "t",
                       "times must increase strictly: " + FormatNumber(t[k], 9) + " after " +
                           FormatNumber(t[k - 1], 9));
    }
  }
}

Eigen::MatrixXd Columns(const CsvTable& table, const std::vector<int>& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(cols.size()), table.rows());
  for (int k = 0; k < table.rows(); ++k) {
    for (size_t i = 0; i < cols.size(); ++i) out(static_cast<Eigen::Index>(i), k) = table.at(k, cols[i]);
  }
  return out;
}

std::vector<int> JointColumns(const CsvTable& table, const char* name, int dof) {
  std::vector<int> cols;
  for (int i = 0; i < dof; ++i) cols.push_back(table.RequireColumn(Indexed(name, i)));
  return cols;
}

}  // namespace

void RecordedLog::GetSample(int k, RobotSample* sample) const {
  sample->t = t[k];
  sample->q = q.col(k);
  sample->dq = dq.col(k);
  sample->tau = tau.col(k);
  sample->extra = extra.col(k);
}

int RecordedLog::FindExtra(const std::string& name) const {
  for (size_t i = 0; i < extra_columns.size(); ++i) {
    if (extra_columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> RecordedLogColumns(int dof, const std::vector<std::string>& extra) {
  std::vector<std::string> columns = {"t"};
  for (const char* group : {"q", "dq", "tau"}) {
    for (int i = 0; i < dof; ++i) columns.push_back(Indexed(group, i));
  }
  columns.insert(columns.end(), extra.begin(), extra.end());
  return columns;
}

RecordedLog ParseRecordedLog(std::string_view text, const std::string& source, int dof) {
  CsvReadOptions options;
  options.allow_non_finite = true;
  const CsvTable table = ParseCsv(text, source, options);
  const int t_col = table.RequireColumn("t");
  const std::vector<int> q_cols = JointColumns(table, "q", dof);
  const std::vector<int> dq_cols = JointColumns(table, "dq", dof);
  const std::vector<int> tau_cols = JointColumns(table, "tau", dof);
  if (table.rows() == 0) throw InputError(source, 0, "", "the log has no samples");

  RecordedLog log;
  log.source = source;
  log.dof = dof;
  std::vector<bool> used(table.cols(), false);
  used[t_col] = true;
  for (const std::vector<int>* cols : {&q_cols, &dq_cols, &tau_cols}) {
    for (int c : *cols) used[c] = true;
  }
  std::vector<int> extra_cols;
  for (int c = 0; c < table.cols(); ++c) {
    if (!used[c]) {
      extra_cols.push_back(c);
      log.extra_columns.push_back(table.columns[c]);
    }
  }
  log.t.resize(table.rows());
  for (int k = 0; k < table.rows(); ++k) log.t[k] = table.at(k, t_col);
  log.q = Columns(table, q_cols);
  log.dq = Columns(table, dq_cols);
  log.tau = Columns(table, tau_cols);
  log.extra = Columns(table, extra_cols);
  log.lines = table.lines;
  CheckLogTimes(log);
  return log;
}

void CheckLogTimes(const RecordedLog& log) { CheckTimes(log.source, log.t, log.lines); }

RecordedLog ReadRecordedLog(const std::string& path, int dof) {
  return ParseRecordedLog(ReadTextFile(path, kLogFile), path, dof);
}

namespace {

double MedianStep(const RecordedLog& log) {
  std::vector<double> steps;
  for (int k = 1; k < log.samples(); ++k) steps.push_back(log.t[k] - log.t[k - 1]);
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

std::string Percent(double fraction) { return FormatNumber(100.0 * fraction, 3) + "%"; }

}  // namespace

std::string LogTiming::Describe() const {
  std::ostringstream s;
  s << regular_steps << " steps within +-" << Percent(kTimeStepTolerance) << " of h = " << FormatNumber(h, 9)
    << " s (largest jitter " << Percent(max_jitter) << ")";
  if (gaps > 0) {
    s << "; " << gaps << (gaps == 1 ? " gap" : " gaps") << " (" << missing_rows
      << (missing_rows == 1 ? " row" : " rows") << " missing, first at line " << first_gap_line << ")";
  }
  if (irregular_steps > 0) {
    s << "; " << irregular_steps << " irregular " << (irregular_steps == 1 ? "step" : "steps")
      << " (first at line " << first_irregular_line << ")";
  }
  if (gaps + irregular_steps > 0) s << ": the observer holds its estimate at each (time-step-mismatch)";
  return s.str();
}

namespace {

// The rows a step of about k h (k >= 2, within tolerance h) dropped, k - 1; 0 for any other step.
// Up to k = 1e6: a longer pause is not a dropped row but an irregular step (and k stays far inside
// int: a fuzzed log had a step of 5e302 h).
int MissingRowsOfStep(double step, double h, double tolerance) {
  constexpr double kMaxGapRows = 1e6;
  const double multiple = std::round(step / h);
  if (!(multiple >= 2.0 && multiple <= kMaxGapRows && std::abs(step - multiple * h) <= tolerance * h)) return 0;
  return static_cast<int>(multiple) - 1;
}

}  // namespace

LogTiming CheckLogTiming(const RecordedLog& log, double rate_hz) {
  LogTiming timing;
  const double h = timing.h = 1.0 / rate_hz;
  timing.median_step = MedianStep(log);
  if (log.samples() > 1 && !(std::abs(timing.median_step - h) <= kTimeStepTolerance * h)) {
    throw InputError(log.source, 0, "t",
                     "the log's median time step is " + FormatNumber(timing.median_step, 9) + " s (" +
                         FormatNumber(1.0 / timing.median_step, 9) + " Hz); the certificate's rate " +
                         FormatNumber(rate_hz, 9) + " Hz needs " + FormatNumber(h, 9) + " s within +-" +
                         Percent(kTimeStepTolerance));
  }
  for (int k = 1; k < log.samples(); ++k) {
    const double step = log.t[k] - log.t[k - 1];
    const double jitter = std::abs(step - h) / h;
    const int line = k < static_cast<int>(log.lines.size()) ? log.lines[k] : 0;
    if (jitter <= kTimeStepTolerance) {
      ++timing.regular_steps;
      timing.max_jitter = std::max(timing.max_jitter, jitter);
    } else if (const int missing = MissingRowsOfStep(step, h, kTimeStepTolerance); missing > 0) {
      if (timing.gaps++ == 0) timing.first_gap_line = line;
      // Saturated: a log of many long gaps must not wrap the count.
      timing.missing_rows = std::numeric_limits<int>::max() - timing.missing_rows < missing
                                ? std::numeric_limits<int>::max()
                                : timing.missing_rows + missing;
    } else if (timing.irregular_steps++ == 0) {
      timing.first_irregular_line = line;
    }
  }
  return timing;
}

double RequireRegularSteps(const RecordedLog& log, double tolerance, const std::string& purpose) {
  const double h = MedianStep(log);
  if (!(h > 0.0)) throw InputError(log.source, 0, "t", "needs at least two samples for " + purpose);
  for (int k = 1; k < log.samples(); ++k) {
    const double step = log.t[k] - log.t[k - 1];
    if (!(std::abs(step - h) <= tolerance * h)) {
      const int missing = MissingRowsOfStep(step, h, tolerance);
      const std::string what = missing > 0 ? std::to_string(missing) + (missing == 1 ? " row" : " rows") + " missing"
                                           : "an irregular step";
      throw InputError(log.source, k < static_cast<int>(log.lines.size()) ? log.lines[k] : 0, "t",
                       "time step " + FormatNumber(step, 9) + " s from the previous row (" + what +
                           "; the log's step is " + FormatNumber(h, 9) + " s): " + purpose +
                           " needs a regular grid (cut the log at the gap)");
    }
  }
  return 1.0 / h;
}

void RequireSaneSamples(const RecordedLog& log, const RobotModel& model, const std::string& purpose) {
  const NdoOptions limits;  // the observer's defaults: what it calls a sensor fault
  const int n = std::min(log.dof, model.dof());
  for (int k = 0; k < log.samples(); ++k) {
    const int line = k < static_cast<int>(log.lines.size()) ? log.lines[k] : 0;
    for (int i = 0; i < n; ++i) {
      const JointSpec& joint = model.joints[i];
      const double width = joint.q_max - joint.q_min;
      const double q_lo = joint.q_min - limits.position_sanity_margin * width;
      const double q_hi = joint.q_max + limits.position_sanity_margin * width;
      const double dq_max = limits.velocity_sanity_factor * joint.dq_max;
      const double tau_max = limits.torque_sanity_factor * joint.torque_limit;
      const double q = log.q(i, k), dq = log.dq(i, k), tau = log.tau(i, k);
      std::string column, reason;
      if (std::isfinite(q) && (q < q_lo || q > q_hi)) {
        column = Indexed("q", i);
        reason = FormatNumber(q, 9) + " is outside [" + FormatNumber(q_lo, 9) + ", " + FormatNumber(q_hi, 9) +
                 "] (position_limits widened by " + FormatNumber(limits.position_sanity_margin) + " width)";
      } else if (std::isfinite(dq) && std::abs(dq) > dq_max) {
        column = Indexed("dq", i);
        reason = FormatNumber(dq, 9) + " exceeds +-" + FormatDistinct(std::abs(dq), dq_max, 9).b + " (" +
                 FormatNumber(limits.velocity_sanity_factor) + " x velocity_limit)";
      } else if (std::isfinite(tau) && std::abs(tau) > tau_max) {
        column = Indexed("tau", i);
        reason = FormatNumber(tau, 9) + " exceeds +-" + FormatDistinct(std::abs(tau), tau_max, 9).b + " (" +
                 FormatNumber(limits.torque_sanity_factor) + " x torque_limit)";
      }
      if (!column.empty()) {
        throw InputError(log.source, line, column,
                         reason + ", the observer's sanity limit (docs/conventions.md section 9): a sensor fault, not "
                                  "a state; " + purpose + " needs every sample (cut the log around it)");
      }
    }
  }
}

RecordedLogWriter::RecordedLogWriter(int dof, const std::vector<std::string>& extra_columns)
    : dof_(dof),
      extra_(static_cast<int>(extra_columns.size())),
      row_(1 + 3 * dof + extra_columns.size()),
      csv_(RecordedLogColumns(dof, extra_columns)) {}

void RecordedLogWriter::Add(const RobotSample& sample) {
  size_t c = 0;
  row_[c++] = sample.t;
  for (const Eigen::VectorXd* v : {&sample.q, &sample.dq, &sample.tau}) {
    for (int i = 0; i < dof_; ++i) row_[c++] = (*v)(i);
  }
  for (int i = 0; i < extra_; ++i) row_[c++] = sample.extra(i);
  csv_.AddRow(row_);
}

void RecordedLogWriter::Write(const std::string& path) const { WriteFileAtomically(path, csv_.text()); }

const std::string& RecordedLogWriter::text() const { return csv_.text(); }

std::vector<std::string> EstimatesColumns(int dof) {
  std::vector<std::string> columns = {"t"};
  for (const char* group : {"tau_d", "tau_fri", "tau_int"}) {
    for (int i = 0; i < dof; ++i) columns.push_back(Indexed(group, i));
  }
  columns.push_back("fault");
  return columns;
}

EstimatesWriter::EstimatesWriter(int dof)
    : dof_(dof), row_(2 + 3 * dof), csv_(EstimatesColumns(dof)) {}

void EstimatesWriter::Add(double t, const NdoOutputXd& output) {
  size_t c = 0;
  row_[c++] = t;
  for (const Eigen::VectorXd* v : {&output.tau_d_hat, &output.tau_fri_hat, &output.tau_int_hat}) {
    for (int i = 0; i < dof_; ++i) row_[c++] = (*v)(i);
  }
  row_[c++] = static_cast<double>(output.status);
  csv_.AddRow(row_);
}

void EstimatesWriter::Write(const std::string& path) const { WriteFileAtomically(path, csv_.text()); }

const std::string& EstimatesWriter::text() const { return csv_.text(); }

EstimatesTable ReadEstimates(const std::string& path, int dof) {
  const CsvTable table = ReadCsvFile(path);
  const int t_col = table.RequireColumn("t");
  const int fault_col = table.RequireColumn("fault");
  EstimatesTable out;
  out.source = path;
  out.t.resize(table.rows());
  out.status.resize(table.rows());
  for (int k = 0; k < table.rows(); ++k) {
    out.t[k] = table.at(k, t_col);
    const double f = table.at(k, fault_col);
    if (!(f >= 0.0 && f < 4294967296.0 && f == std::floor(f))) {
      throw InputError(path, table.lines[k], "fault", "must be a status word (a whole number >= 0)");
    }
    out.status[k] = static_cast<std::uint32_t>(f);
  }
  out.tau_d_hat = Columns(table, JointColumns(table, "tau_d", dof));
  out.tau_fri_hat = Columns(table, JointColumns(table, "tau_fri", dof));
  out.tau_int_hat = Columns(table, JointColumns(table, "tau_int", dof));
  return out;
}

TorqueProfile ParseTorqueProfile(std::string_view text, const std::string& source, int dof) {
  const CsvTable table = ParseCsv(text, source);
  const int t_col = table.RequireColumn("t");
  const std::vector<int> cols = JointColumns(table, "tau_int", dof);
  if (table.rows() == 0) throw InputError(source, 0, "", "the profile has no rows");
  std::vector<double> times(table.rows());
  for (int k = 0; k < table.rows(); ++k) times[k] = table.at(k, t_col);
  CheckTimes(source, times, table.lines);
  return TorqueProfile(std::move(times), Columns(table, cols));
}

TorqueProfile ReadTorqueProfile(const std::string& path, int dof) {
  return ParseTorqueProfile(ReadTextFile(path, kTorqueProfileFile), path, dof);
}

}  // namespace wg2
