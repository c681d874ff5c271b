// Friction data points from constant-velocity runs of one joint (paper section 3.3, Figure 4): the
// joint is driven back and forth at constant velocities; in each run at constant velocity the motor
// torque minus the torque the rigid-body model predicts is the friction torque at that velocity:
//
//   tau_fri(dq) = tau - (M(q) ddq + C(q, dq) dq + G(q))                         (paper eq 1, docs/conventions.md section 6)
//
// (the user applies nothing). The paper subtracts the Coriolis term and removes gravity by the
// robot's orientation; here the whole rigid-body term is subtracted through the one templated
// dynamics (observer/dynamics.h), gravity and inertia included, so the joint need not be oriented
// specially and a residual acceleration of the PD-tracked run does not bias the point.
//
// Segments. q, dq, ddq of every joint come from the logged positions by zero-phase filtering
// (zero_phase_filter.h), so that the velocity has no lag. On the filtered velocity v of the joint:
//   1. runs: maximal stretches with |v| > min_speed and one sign;
//   2. plateau of a run: its longest stretch with |v - v_ref| <= velocity_tolerance |v_ref| +
//      velocity_tolerance_abs, v_ref the velocity the run dwells at (the centre of the densest
//      window of that width over the run's velocities, so that long ramps do not move it);
//   3. the plateau's start and end are dropped (trim_fraction of its length, and at least
//      trim_seconds, at each end: the paper's "initiation and termination of the joint motion"), and
//      samples within edge_seconds of the log's ends (filter transients);
//   4. what remains is kept if it lasts at least min_duration.
// Each kept segment gives one point: the mean velocity and the mean friction torque over it.
#ifndef WG2_DESIGN_IDENTIFICATION_FRICTION_POINTS_H_
#define WG2_DESIGN_IDENTIFICATION_FRICTION_POINTS_H_

#include <string>
#include <vector>

#include "observer/io/log_files.h"
#include "observer/robot_model.h"

namespace wg2 {

struct SegmentOptions {
  double filter_hz = 10.0;               // [Hz] zero-phase low-pass of positions before differencing
  double min_speed = 0.005;              // [rad/s] slower is "not moving"
  double velocity_tolerance = 0.05;      // relative plateau tolerance
  double velocity_tolerance_abs = 0.004; // [rad/s] absolute plateau tolerance
  double trim_fraction = 0.1;            // of the plateau, dropped at each end
  double trim_seconds = 0.05;            // [s] dropped at least, at each end
  double edge_seconds = 0.2;             // [s] at the log's ends, never used
  double min_duration = 0.2;             // [s] shortest segment kept
  // False when a value is unusable, with "option: reason" in *why (the Ceres habit).
  bool IsValid(std::string* why = nullptr) const;
};

struct FrictionPoint {
  double velocity = 0.0;       // mean dq over the segment [rad/s]
  double friction = 0.0;       // mean of tau - tau_rigid [N*m]
  double friction_sd = 0.0;    // its sample standard deviation over the segment [N*m]
  double rigid_mean = 0.0;     // mean of the subtracted tau_rigid [N*m]
  double inertial_rms = 0.0;   // RMS of the (M ddq)_joint part of tau_rigid [N*m]
  double t_begin = 0.0, t_end = 0.0;  // [s]
  int samples = 0;
  std::string source;          // log file
  int line_begin = 0, line_end = 0;
};

// The points of joint `joint` (0-based) in `log` (checked with CheckIdentificationLog: finite,
// regular, long enough). Throws InputError naming the log and column dq<joint+1> when the joint does
// not move or no segment qualifies (with what was found, so that the options can be adjusted).
std::vector<FrictionPoint> ExtractFrictionPoints(const RobotModel& model, const RecordedLog& log,
                                                 int joint, const SegmentOptions& options = {});

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_FRICTION_POINTS_H_
