// The simulated WG2 (any model file; the built-in WG2 by default): a RobotDriver whose samples come
// from the rigid-body plant of observer/dynamics.h under the robot's own PD controller, with the
// sensors of the real robot.
//
// Plant (docs/conventions.md section 6), integrated with classical RK4 at `substeps` internal steps per sample:
//   M(q) ddq = tau + tau_int(t) - tau_fri_true(dq) - C(q, dq) dq - G(q)
// with tau the motor torque held over the sample period (zero-order hold), tau_int(t) the user's
// torque from a TorqueProfile (evaluated at every RK4 stage) and the true friction (TrueFriction;
// default: the simplified model of eqs 12-13 plus an unmodelled viscous term).
//
// At sample k (t_k = k h, h = 1 / rate_hz):
//   encoder    q_meas = round(q c + phi) / c - phi / c, c = counts_per_motor_rev * gear_ratio / (2 pi)
//              counts per joint radian, phi in [0, 1) an encoder phase drawn from the seed;
//   velocity   dq_meas = low-pass((q_meas_k - q_meas_{k-1}) / h): backward difference, then the
//              first-order filter y_k = y_{k-1} + a (x_k - y_{k-1}), a = 1 - exp(-2 pi f_c h);
//   control    tau = sat(kp (q_ref - q_meas) + kd (dq_ref - dq_meas)), |tau_i| <= torque_limit_i;
//   recorded   tau_meas = tau + N(0, torque_noise^2) (the torque computed from motor currents).
// The robot starts on the reference state, with the velocity filter settled. Everything random
// (encoder phase, torque noise, exciting phases) comes from `seed`: a run is reproducible.
//
// Extra columns of each sample (the truth, for tests and plots): q_ref1..n, dq_true1..n,
// tau_int1..n, tau_fri1..n (true friction at the true velocity).
#ifndef WG2_DRIVERS_SIMULATED_ROBOT_H_
#define WG2_DRIVERS_SIMULATED_ROBOT_H_

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "drivers/robot_driver.h"
#include "observer/enum_names.h"
#include "observer/io/torque_profile.h"
#include "drivers/trajectory.h"
#include "observer/robot_model.h"

namespace wg2 {

// The robot's true friction (the observer only knows its model's friction form).
enum class TrueFriction {
  kSimplifiedPlusViscous,  // eqs 12-13 plus `viscous` dq (default)
  kSimplified,             // eqs 12-13
  kOriginal,               // eqs 10-11
  kSmooth,                 // the model's smooth form (must exist)
  kNone,
};
inline constexpr EnumNames<TrueFriction, 5> kTrueFrictionNames{
    {{{TrueFriction::kSimplifiedPlusViscous, "simplified+viscous"},
      {TrueFriction::kSimplified, "simplified"},
      {TrueFriction::kOriginal, "original"},
      {TrueFriction::kSmooth, "smooth"},
      {TrueFriction::kNone, "none"}}}};
inline const char* ToString(TrueFriction friction) { return kTrueFrictionNames.Name(friction); }

struct SimulatedRobotOptions {
  double duration = 20.0;  // [s]; samples at t = 0, h, ..., duration
  int substeps = 10;       // RK4 steps per sample period
  TrajectoryOptions trajectory;
  TorqueProfile profile;   // tau_int(t); empty: the user applies nothing
  TrueFriction true_friction = TrueFriction::kSimplifiedPlusViscous;
  // Unmodelled viscous coefficient per joint [N*m*s/rad] (kSimplifiedPlusViscous). Empty: 10% of the
  // joint's simplified friction at unit velocity, per unit velocity (WG2: 0.0135, 0.0045).
  std::vector<double> viscous;
  // PD gains per joint [N*m/rad], [N*m*s/rad]. Empty: kp = M_ii w^2, kd = 2 * 0.7 * w * M_ii with
  // w = pd_bandwidth and M_ii at the workspace centre (WG2 at 50 rad/s: kp 85.7, 3.01; kd 2.40, 0.084).
  std::vector<double> kp, kd;
  double pd_bandwidth = 50.0;  // [rad/s]
  bool quantize = true;                 // encoder quantization
  double counts_per_motor_rev = 4096.0;  // encoder counts per motor revolution
  bool exact_velocity = false;          // dq_meas = true dq (no difference, no filter)
  double velocity_filter_hz = 30.0;     // [Hz] cutoff of the velocity low-pass; 0: no filter
  double torque_noise = 0.0;            // [N*m] standard deviation of the recorded torque's noise
  std::uint64_t seed = 1;
};

class SimulatedRobot : public RobotDriver {
 public:
  // plant: the true robot (model parameters and friction data); rate_hz: the sample rate (the
  // certificate's when an observer runs). Throws std::invalid_argument naming the option at fault.
  SimulatedRobot(const RobotModel& plant, double rate_hz, const SimulatedRobotOptions& options);
  ~SimulatedRobot() override;

  int dof() const override { return n_; }
  double rate_hz() const override { return rate_hz_; }
  const std::vector<std::string>& extra_columns() const override { return extra_columns_; }
  bool Read(RobotSample* sample) override;

  // Number of samples a full run yields.
  long sample_count() const { return sample_count_; }
  const SimulatedRobotOptions& options() const { return options_; }  // with the defaults filled in
  const ReferenceTrajectory& trajectory() const { return trajectory_; }
  // The plant's true state at the current sample (before Read() returns it: the next sample's).
  const Eigen::VectorXd& q_true() const;
  const Eigen::VectorXd& dq_true() const;

  // The true friction torque at velocity dq (what the plant feels).
  void TrueFrictionTorque(const Eigen::VectorXd& dq, Eigen::VectorXd* tau_fri) const;

  class Plant;  // the RK4 integrator (fixed size for 2 joints, dynamic otherwise)

 private:
  void Measure(double t, RobotSample* sample);

  RobotModel plant_model_;
  int n_;
  double rate_hz_, h_;
  SimulatedRobotOptions options_;
  ReferenceTrajectory trajectory_;
  std::unique_ptr<Plant> plant_;
  std::vector<std::string> extra_columns_;
  long sample_count_ = 0;
  long k_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  Eigen::VectorXd counts_per_rad_, encoder_phase_;
  Eigen::VectorXd q_meas_prev_, dq_filtered_;
  double filter_gain_ = 1.0;
  Eigen::VectorXd q_ref_, dq_ref_, tau_cmd_, tau_int_, tau_fri_;
};

}  // namespace wg2

#endif  // WG2_DRIVERS_SIMULATED_ROBOT_H_
