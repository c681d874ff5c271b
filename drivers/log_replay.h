// Replay of a recorded log (spec section 8) as a RobotDriver: the rows in order, at the rate the log
// was checked against. A log whose time step is irregular or not 1 / rate_hz is refused at
// construction with the first offending row (CheckLogRate, log_files.h), so an observer is never
// fed a log it was not certified for.
#ifndef WG2_DRIVERS_LOG_REPLAY_H_
#define WG2_DRIVERS_LOG_REPLAY_H_

#include <string>
#include <vector>

#include "observer/io/log_files.h"
#include "drivers/robot_driver.h"

namespace wg2 {

class LogReplay : public RobotDriver {
 public:
  // Throws InputError (file:line: t: reason) when the log's rate is not rate_hz.
  LogReplay(RecordedLog log, double rate_hz);

  int dof() const override { return log_.dof; }
  double rate_hz() const override { return rate_hz_; }
  // The log's further columns, e.g. a simulated log's truth.
  const std::vector<std::string>& extra_columns() const override { return log_.extra_columns; }
  bool Read(RobotSample* sample) override;

  const RecordedLog& log() const { return log_; }

 private:
  RecordedLog log_;
  double rate_hz_;
  int next_ = 0;
};

}  // namespace wg2

#endif  // WG2_DRIVERS_LOG_REPLAY_H_
