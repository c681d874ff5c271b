// What the observer runs on, behind one interface: a source of joint samples at a fixed rate that
// may take the observer's answer back. Implementations: the simulated WG2 (simulated_wg2.h), the
// replay of a recorded log (log_replay.h), and the real-time bridge (a later issue: a UDP peer that
// sends samples and receives the estimates).
//
//   RobotSample sample = MakeSample(driver);          // sized once, outside the loop
//   while (driver.Read(&sample)) {
//     const NdoOutputXd& out = ndo.Step(sample.t, sample.q, sample.dq, sample.tau);
//     driver.Publish(out);
//   }
// RunObserver (observer_loop.h) is that loop, with recording.
#ifndef WG2_DRIVERS_ROBOT_DRIVER_H_
#define WG2_DRIVERS_ROBOT_DRIVER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "observer/ndo.h"
#include "observer/robot_sample.h"

namespace wg2 {

class RobotDriver {
 public:
  virtual ~RobotDriver() = default;

  virtual int dof() const = 0;
  // Sample rate [Hz]: Read() yields samples h = 1 / rate_hz apart.
  virtual double rate_hz() const = 0;
  // Names of RobotSample::extra, in order (log columns after t, q, dq, tau); empty by default.
  virtual const std::vector<std::string>& extra_columns() const;

  // Fills *sample with the next sample (sized as MakeSample does; no allocation then) and returns
  // true, or returns false when the source has ended (the log's end, the simulated duration, the
  // bridge shut down). Blocking for a real-time source.
  virtual bool Read(RobotSample* sample) = 0;

  // The observer's output for the sample Read() returned last. The bridge sends it to its peer; the
  // simulation and the replay have no one to tell, and ignore it.
  virtual void Publish(const NdoOutputXd& output);
};

// A sample sized for `driver` (dof and extra columns), for Read() to fill without allocating.
RobotSample MakeSample(const RobotDriver& driver);

}  // namespace wg2

#endif  // WG2_DRIVERS_ROBOT_DRIVER_H_
