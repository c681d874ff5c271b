#include "tests/design/identification/sim_logs.h"

#include <algorithm>

#include "drivers/observer_loop.h"
#include "observer/io/builtin_models.h"

namespace wg2::testing {

RecordedLog ConstantVelocityLog(const RobotModel& plant, int joint, double velocity,
                                TrueFriction friction, double torque_noise, std::uint64_t seed,
                                double plateau, int cycles) {
  const int n = plant.dof();
  SimulatedRobotOptions o;
  o.true_friction = friction;
  o.torque_noise = torque_noise;
  o.seed = seed;
  o.viscous = kTrueViscous;
  o.trajectory.kind = TrajectoryKind::kConstantVelocity;
  o.trajectory.velocity.assign(n, 0.0);
  o.trajectory.velocity[joint] = velocity;
  o.trajectory.acceleration.assign(n, 1.0);
  const double acceleration = std::max(5.0 * velocity, 0.5);
  o.trajectory.acceleration[joint] = acceleration;
  o.trajectory.amplitude.assign(n, 0.0);
  const JointSpec& j = plant.joints[joint];
  const double t_acc = velocity / acceleration;
  // travel = v * plateau + v t_acc (the two ramps), within the workspace.
  const double travel = std::min(velocity * (plateau + t_acc), 0.9 * (j.q_max - j.q_min));
  o.trajectory.amplitude[joint] = 0.5 * travel;
  const double leg = t_acc + travel / velocity;
  o.duration = 2.0 * leg * cycles + 0.5;
  SimulatedRobot robot(plant, plant.rate_hz, o);
  ObserverRun run = RunObserver(&robot, nullptr);
  run.log.source = "sim:cv" + std::to_string(joint + 1) + "@" + std::to_string(velocity);
  return run.log;
}

std::vector<RecordedLog> ConstantVelocityLogs(const RobotModel& plant, int joint,
                                              const std::vector<double>& velocities,
                                              TrueFriction friction, double torque_noise,
                                              std::uint64_t seed, int cycles) {
  std::vector<RecordedLog> logs;
  for (double v : velocities) {
    logs.push_back(ConstantVelocityLog(plant, joint, v, friction, torque_noise, seed++, 1.0, cycles));
  }
  return logs;
}

RecordedLog ExcitingLog(const RobotModel& plant, double duration, TrueFriction friction,
                        double torque_noise, std::uint64_t seed) {
  SimulatedRobotOptions o;
  o.true_friction = friction;
  o.torque_noise = torque_noise;
  o.seed = seed;
  o.duration = duration;
  o.viscous = kTrueViscous;
  o.trajectory.kind = TrajectoryKind::kExciting;
  // Faster than the default (0.1 Hz base): more acceleration for the inertias, still within 0.9
  // dq_max (the trajectory scales the harmonics down when needed).
  o.trajectory.frequency = {0.17, 0.23};
  o.trajectory.amplitude = {0.6 * 0.5 * (plant.joints[0].q_max - plant.joints[0].q_min),
                            0.6 * 0.5 * (plant.joints[1].q_max - plant.joints[1].q_min)};
  SimulatedRobot robot(plant, plant.rate_hz, o);
  ObserverRun run = RunObserver(&robot, nullptr);
  run.log.source = "sim:exciting";
  return run.log;
}

RobotModel PerturbedWg2() {
  RobotModel m = BuiltinWg2Model();
  m.name = "wg2-perturbed";
  // Per link: mass, COM and inertia scaled differently (10-30%), so that no single scale explains
  // the change. The inertia about the COM stays positive definite (scaled entries of a positive
  // definite tensor by a common factor per diagonal/off-diagonal keep its triangle inequality here;
  // ValidateRobotModel checks).
  const double mass[2] = {1.22, 0.84};
  const double com[2][3] = {{1.15, 0.88, 1.25}, {0.87, 1.2, 1.12}};
  const double inertia[2] = {0.8, 1.28};
  for (int i = 0; i < 2; ++i) {
    LinkInertia& l = m.joints[i].link;
    l.mass *= mass[i];
    for (int k = 0; k < 3; ++k) l.com[k] *= com[i][k];
    l.ixx *= inertia[i];
    l.iyy *= inertia[i] * 1.1;
    l.izz *= inertia[i] * 0.95;
    l.ixy *= inertia[i];
    l.iyz *= inertia[i];
    l.ixz *= inertia[i];
  }
  return m;
}

}  // namespace wg2::testing
