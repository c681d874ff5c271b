// The observer loop over a driver, with recording: what `wg2-simulate` and `wg2-replay` both run, so
// that a replayed log meets exactly the arithmetic of the online run.
#ifndef WG2_DRIVERS_OBSERVER_LOOP_H_
#define WG2_DRIVERS_OBSERVER_LOOP_H_

#include <string>

#include "observer/io/log_files.h"
#include "drivers/robot_driver.h"
#include "observer/ndo.h"

namespace wg2 {

struct ObserverRun {
  RecordedLog log;            // every sample read (source: "run")
  EstimatesTable estimates;   // the observer's output per sample; empty when no observer ran
  bool has_estimates() const { return estimates.samples() > 0; }
};

// Reads every sample of `driver`, steps `ndo` (when not null) with the sample's timestamp, publishes
// the output back to the driver, and records both. Not real-time (it records in memory).
ObserverRun RunObserver(RobotDriver* driver, NdoXd* ndo);

// The files of docs/conventions.md section 8 from a run: their text, or written atomically.
std::string RecordedLogText(const RecordedLog& log);
std::string EstimatesText(const EstimatesTable& estimates);
void WriteRecordedLog(const std::string& path, const RecordedLog& log);
void WriteEstimates(const std::string& path, const EstimatesTable& estimates);

}  // namespace wg2

#endif  // WG2_DRIVERS_OBSERVER_LOOP_H_
