#include "drivers/log_replay.h"

#include <utility>

namespace wg2 {

LogReplay::LogReplay(RecordedLog log, double rate_hz)
    : log_(std::move(log)), rate_hz_(rate_hz), timing_(CheckLogTiming(log_, rate_hz_)) {}

bool LogReplay::Read(RobotSample* sample) {
  if (next_ >= log_.samples()) return false;
  log_.GetSample(next_, sample);
  ++next_;
  return true;
}

}  // namespace wg2
