// Replay of a recorded log (docs/file-formats.md) as a RobotDriver: the rows in order, with their
// own timestamps. A log recorded at another rate than rate_hz is refused at construction
// (CheckLogTiming, log_files.h); within a log at the right rate, steps within the jitter tolerance are
// run, and the samples after a gap (dropped rows) or an irregular step are held by the observer,
// flagged and counted in timing().
#ifndef WG2_DRIVERS_LOG_REPLAY_H_
#define WG2_DRIVERS_LOG_REPLAY_H_

#include <string>
#include <vector>

#include "observer/io/log_files.h"
#include "drivers/robot_driver.h"

namespace wg2 {

class LogReplay : public RobotDriver {
 public:
  // Throws InputError (file: t: reason) when the log's rate is not rate_hz.
  LogReplay(RecordedLog log, double rate_hz);

  int dof() const override { return log_.dof; }
  double rate_hz() const override { return rate_hz_; }
  // The log's further columns, e.g. a simulated log's truth.
  const std::vector<std::string>& extra_columns() const override { return log_.extra_columns; }
  bool Read(RobotSample* sample) override;

  const RecordedLog& log() const { return log_; }
  const LogTiming& timing() const { return timing_; }

 private:
  RecordedLog log_;
  double rate_hz_;
  LogTiming timing_;
  int next_ = 0;
};

}  // namespace wg2

#endif  // WG2_DRIVERS_LOG_REPLAY_H_
