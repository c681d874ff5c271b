// Simulated WG2 logs for the identification tests (drivers/simulated_robot.h with its sensors:
// encoder quantization, filtered velocity difference, torque noise), made in memory.
#ifndef WG2_TESTS_DESIGN_IDENTIFICATION_SIM_LOGS_H_
#define WG2_TESTS_DESIGN_IDENTIFICATION_SIM_LOGS_H_

#include <cstdint>
#include <vector>

#include "observer/io/log_files.h"
#include "drivers/simulated_robot.h"
#include "observer/robot_model.h"

namespace wg2::testing {

// The recorded-torque noise of the simulated logs of the fits' tests [N*m], 1 sigma.
inline constexpr double kTorqueNoise = 0.005;

// One back-and-forth constant-velocity run of joint `joint` (0-based) at +-velocity [rad/s], the
// other joints held at the workspace centre: `cycles` times, a plateau of about `plateau` seconds
// each way.
RecordedLog ConstantVelocityLog(const RobotModel& plant, int joint, double velocity,
                                TrueFriction friction, double torque_noise, std::uint64_t seed,
                                double plateau = 1.0, int cycles = 1);

// The runs of ConstantVelocityLog at each velocity, seeds seed, seed + 1, ...
std::vector<RecordedLog> ConstantVelocityLogs(const RobotModel& plant, int joint,
                                              const std::vector<double>& velocities,
                                              TrueFriction friction, double torque_noise,
                                              std::uint64_t seed, int cycles = 1);

// The unmodelled viscous coefficients of kSimplifiedPlusViscous in these logs [N*m*s/rad].
inline const std::vector<double> kTrueViscous = {0.0135, 0.0045};

// An exciting run (sums of sinusoids on every joint) of `duration` seconds.
RecordedLog ExcitingLog(const RobotModel& plant, double duration, TrueFriction friction,
                        double torque_noise, std::uint64_t seed);

// The WG2 with its link masses, first moments and inertias scaled: the "true" robot of the tests,
// 10-30% away from the CAD values, still physically consistent.
RobotModel PerturbedWg2();

}  // namespace wg2::testing

#endif  // WG2_TESTS_DESIGN_IDENTIFICATION_SIM_LOGS_H_
