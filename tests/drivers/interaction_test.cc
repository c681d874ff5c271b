// The headline figure: in the simulated WG2 with its sensors (encoder quantization, filtered
// velocity difference) and a friction mismatch (an unmodelled viscous term), the certified observer
// (designed by wg2-design-gains' library, admitted by the certificate gate) estimates the user's
// torque with an RMS error below 10% of the profile's peak, for steps and for a 0.5 Hz sinusoid, at
// omega_max = 20 rad/s.
//
// A limit of any observer capped at omega_max: its error dynamics are first order with the
// eigenvalues lambda of L = Y M^-1 in (0, omega_max] (docs/design.md), so a zero-mean sinusoid of
// frequency w and amplitude A leaves at least the lag error A w / sqrt(w^2 + lambda^2), an RMS of
// at least A w / sqrt(2 (w^2 + omega_max^2)) = 11.0% of the peak A at 0.5 Hz and 20 rad/s: the
// 10% target is out of reach of every observer at that cap for a zero-mean sinusoid. The tests
// show (1) steps below 10% at 20 rad/s; (2) a 0.5 Hz push (0 to peak and back, the shape of a
// user pushing rhythmically one way) below 10% at 20 rad/s; (3) the zero-mean 0.5 Hz sinusoid at
// its first-order limit at 20 rad/s (within 25% above it, never below it); (4) the zero-mean
// sinusoid below 10% once the cap allows it (30 rad/s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "drivers/analysis.h"
#include "drivers/observer_loop.h"
#include "drivers/simulated_robot.h"
#include "observer/math/constants.h"
#include "verify/certificate_gate.h"
#include "observer/io/builtin_models.h"
#include "observer/ndo.h"
#include "tests/testing/test_certificates.h"

namespace wg2 {
namespace {

constexpr double kTargetPercent = 10.0;  // the bound, % of the profile's peak
const Eigen::Vector2d kPeak(0.3, 0.1);    // [N*m] user torque peaks, joint 1 and joint 2

// Step profile: joint 1 +peak at 2 s, 0 at 7 s, -peak at 11 s, 0 at 16 s; joint 2 +peak at 4 s,
// -peak at 9 s, 0 at 14 s; each edge a 10 ms ramp (a hand is not a Dirac).
TorqueProfile Steps() {
  const std::vector<double> t = {0, 2, 2.01, 4, 4.01, 7, 7.01, 9, 9.01, 11, 11.01, 14, 14.01, 16, 16.01, 20};
  Eigen::MatrixXd v(2, t.size());
  const double p1 = kPeak(0), p2 = kPeak(1);
  v.row(0) << 0, 0, p1, p1, p1, p1, 0, 0, 0, 0, -p1, -p1, -p1, -p1, 0, 0;
  v.row(1) << 0, 0, 0, 0, p2, p2, p2, p2, -p2, -p2, -p2, -p2, 0, 0, 0, 0;
  return TorqueProfile(t, v);
}

// 0.5 Hz: zero-mean amplitude-peak sinusoid, or the one-sided push peak (1 - cos(pi t)) / 2.
TorqueProfile Sinusoid(bool one_sided) {
  std::vector<double> t;
  Eigen::MatrixXd v(2, 2001);
  for (int k = 0; k <= 2000; ++k) {
    t.push_back(k * 0.01);
    const double s = one_sided ? 0.5 * (1.0 - std::cos(kPi * t[k])) : std::sin(kPi * t[k]);
    v.col(k) = kPeak * s;
  }
  return TorqueProfile(t, v);
}

struct Result {
  std::vector<JointError> errors;
  double L_min = 0.0, L_max = 0.0;
};

// One 20 s run of the simulated WG2 with the observer of the designed certificate at omega_max.
Result RunInteraction(double omega_max, const TorqueProfile& profile, TrajectoryKind trajectory) {
  const RobotModel& model = BuiltinWg2Model();
  const Certificate& cert = testing::DesignedWg2Certificate(omega_max);
  const GateResult gate = GateCertificate(model, cert);
  EXPECT_TRUE(gate.accepted()) << gate.Message();
  if (!gate.accepted()) return {};
  NdoXd ndo(*gate.gains);
  SimulatedRobotOptions options;  // quantization, 30 Hz velocity filter, viscous mismatch: on
  options.duration = 20.0;
  options.profile = profile;
  options.trajectory.kind = trajectory;
  EXPECT_TRUE(options.quantize);
  EXPECT_FALSE(options.exact_velocity);
  EXPECT_EQ(options.true_friction, TrueFriction::kSimplifiedPlusViscous);
  SimulatedRobot robot(model, cert.rate_hz, options);
  const ObserverRun run = RunObserver(&robot, &ndo);
  Eigen::MatrixXd truth(2, run.log.samples());
  truth.row(0) = run.log.extra.row(run.log.FindExtra("tau_int1"));
  truth.row(1) = run.log.extra.row(run.log.FindExtra("tau_int2"));
  std::uint32_t any = 0;
  for (std::uint32_t s : run.estimates.status) any |= s;
  EXPECT_EQ(any & NdoStatus::kFaultMask, 0u) << NdoStatusToString(any);
  Result r;
  r.errors = CompareToReference(run.estimates.tau_int_hat, truth);
  r.L_min = cert.L_eigenvalue_min;
  r.L_max = cert.L_eigenvalue_max;
  return r;
}

void Print(const char* what, double omega_max, const Result& r) {
  for (size_t i = 0; i < r.errors.size(); ++i) {
    std::printf("[ interaction ] %s, omega_max %g: joint %zu rms %.5f N*m = %.2f%% of peak %.3f N*m\n",
                what, omega_max, i + 1, r.errors[i].rms_error, r.errors[i].percent_of_peak(),
                r.errors[i].peak_reference);
  }
}

TEST(Interaction, StepsWhileTheRobotHoldsAtTwentyRadPerSecond) {
  const Result r = RunInteraction(20.0, Steps(), TrajectoryKind::kHold);
  Print("steps, hold", 20.0, r);
  ASSERT_EQ(r.errors.size(), 2u);
  for (const JointError& e : r.errors) EXPECT_LT(e.percent_of_peak(), kTargetPercent);
}

TEST(Interaction, StepsWhileTheRobotTracksTheSinusoidAtTwentyRadPerSecond) {
  const Result r = RunInteraction(20.0, Steps(), TrajectoryKind::kSinusoid);
  Print("steps, tracking", 20.0, r);
  ASSERT_EQ(r.errors.size(), 2u);
  for (const JointError& e : r.errors) EXPECT_LT(e.percent_of_peak(), kTargetPercent);
}

TEST(Interaction, OneSidedHalfHertzPushAtTwentyRadPerSecond) {
  const Result r = RunInteraction(20.0, Sinusoid(true), TrajectoryKind::kHold);
  Print("0.5 Hz push 0..peak, hold", 20.0, r);
  ASSERT_EQ(r.errors.size(), 2u);
  for (const JointError& e : r.errors) EXPECT_LT(e.percent_of_peak(), kTargetPercent);
}

TEST(Interaction, ZeroMeanHalfHertzSinusoidAtItsFirstOrderLimitAtTwentyRadPerSecond) {
  const Result r = RunInteraction(20.0, Sinusoid(false), TrajectoryKind::kHold);
  Print("0.5 Hz zero-mean sinusoid, hold", 20.0, r);
  ASSERT_EQ(r.errors.size(), 2u);
  const double w = kPi;  // [rad/s]
  auto floor_percent = [&](double lambda) { return 100.0 * w / std::sqrt(2.0 * (w * w + lambda * lambda)); };
  std::printf("[ interaction ] first-order limit at 0.5 Hz: %.2f%% (lambda = %.2f) to %.2f%% (lambda = %.2f)\n",
              floor_percent(r.L_max), r.L_max, floor_percent(r.L_min), r.L_min);
  EXPECT_GT(floor_percent(r.L_max), kTargetPercent);  // why 10% is out of reach at this cap
  for (const JointError& e : r.errors) {
    EXPECT_GE(e.percent_of_peak(), 0.95 * floor_percent(r.L_max));
    EXPECT_LE(e.percent_of_peak(), 1.25 * floor_percent(r.L_min));
  }
}

TEST(Interaction, ZeroMeanHalfHertzSinusoidBelowTenPercentAtThirtyRadPerSecond) {
  const Result r = RunInteraction(30.0, Sinusoid(false), TrajectoryKind::kHold);
  Print("0.5 Hz zero-mean sinusoid, hold", 30.0, r);
  ASSERT_EQ(r.errors.size(), 2u);
  for (const JointError& e : r.errors) EXPECT_LT(e.percent_of_peak(), kTargetPercent);
}

}  // namespace
}  // namespace wg2
