// The friction models of observer/friction.h against the paper's eqs 10-13 as printed in docs/conventions.md
// (section 5): the expected values are computed in the test body from the printed equations, at
// velocities inside every piece, exactly at dq = 0 and exactly at every breakpoint (where the
// value is that of the piece on the side of zero velocity, robot_model.h). Then the derivatives
// carried by Jets: the piece's slope for the piecewise forms, the closed-form derivative of the
// smooth form.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "observer/friction.h"
#include "observer/math/jet.h"
#include "observer/robot_model.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

// The model and the printed equation evaluate the same a * dq + b on the same doubles; only a
// contracted multiply-add could make them differ, by an ulp of ~0.1 N*m.
constexpr double kFrictionTolerance = 1e-15;  // [N*m]

// Jet derivative of the smooth form against its closed form: both exact, a few roundings apart
// on values of order stiction / smoothing_velocity.
constexpr double kSmoothDerivativeTolerance = 1e-10;  // [N*m*s/rad]

// Central difference of the smooth form with step h: truncation h^2/6 |f'''|, rounding eps |f| / h.
// The velocities checked stay at least 20 smoothing velocities away from 0, where tanh is flat to
// 1e-17 and f''' is the Stribeck term's, about (Fs - Fc) / vs^3 ~ 2: with h = 1e-6 rad/s both
// errors are below 1e-10; 1e-8 is two orders above.
constexpr double kCentralDifferenceStep = 1e-6;       // [rad/s]
constexpr double kCentralDifferenceTolerance = 1e-8;  // [N*m*s/rad]

using Jet1 = ceres::Jet<double, 1>;

// The printed equations, templated so that a Jet through them carries the printed slope. The
// branches compare the value of dq (ceres::Jet compares its value part).

// Paper eq 10 (original, joint 1), as printed in docs/conventions.md section 5, with the breakpoint rule.
template <typename T>
T Eq10(const T& dq) {
  if (dq == 0.0) return T(0.0);  // "at dq = 0 exactly the original models give 0"
  if (dq > 0.5) return -0.0036 * dq + 0.1382;
  if (dq > 0.0) return 0.0523 * dq + 0.1100;    // 0 < dq <= 0.5 (0.5: the side of zero)
  if (dq >= -0.5) return 0.0475 * dq - 0.1010;  // -0.5 <= dq < 0
  return -0.0042 * dq - 0.1271;
}

// Paper eq 11 (original, joint 2).
template <typename T>
T Eq11(const T& dq) {
  if (dq == 0.0) return T(0.0);
  if (dq > 0.0) return -0.0077 * dq + 0.0527;
  return -0.0065 * dq - 0.0776;
}

// Paper eq 12 (simplified, joint 1): eq 10 outside |dq| <= 0.1, 1.210 dq inside.
template <typename T>
T Eq12(const T& dq) {
  if (dq > 0.5) return -0.0036 * dq + 0.1382;
  if (dq > 0.1) return 0.0523 * dq + 0.1100;    // 0.1 < dq <= 0.5
  if (dq >= -0.1) return 1.210 * dq;            // -0.1 <= dq <= 0.1
  if (dq >= -0.5) return 0.0475 * dq - 0.1010;  // -0.5 <= dq < -0.1
  return -0.0042 * dq - 0.1271;
}

// Paper eq 13 (simplified, joint 2).
template <typename T>
T Eq13(const T& dq) {
  if (dq > 0.1) return -0.0077 * dq + 0.0527;
  if (dq >= -0.1) return 0.645 * dq;
  return -0.0065 * dq - 0.0776;
}

// Velocities inside every piece, at every breakpoint of either form, just beside the breakpoints,
// at 0 and at +-0 (the sign of zero must not matter), and far out [rad/s].
std::vector<double> Velocities() {
  std::vector<double> v = {0.0,  -0.0, 1e-12, -1e-12, 0.05, -0.05, 0.1,  -0.1, 0.3,
                           -0.3, 0.5,  -0.5,  0.7,    -0.7, 2.0,   -2.0, 5.0,  -5.0};
  for (double b : {0.1, 0.5}) {
    for (double s : {1.0, -1.0}) {
      v.push_back(std::nextafter(s * b, 0.0));
      v.push_back(std::nextafter(s * b, s * 1.0));
    }
  }
  return v;
}

struct Case {
  const char* name;
  int joint;
  FrictionForm form;
  double (*printed)(const double&);
  Jet1 (*printed_jet)(const Jet1&);
};

const Case kCases[] = {{"eq 10", 0, FrictionForm::kOriginal, &Eq10<double>, &Eq10<Jet1>},
                       {"eq 11", 1, FrictionForm::kOriginal, &Eq11<double>, &Eq11<Jet1>},
                       {"eq 12", 0, FrictionForm::kSimplified, &Eq12<double>, &Eq12<Jet1>},
                       {"eq 13", 1, FrictionForm::kSimplified, &Eq13<double>, &Eq13<Jet1>}};

TEST(Friction, Wg2ModelsMatchThePrintedEquations) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  for (const Case& c : kCases) {
    const JointFriction& friction = wg2.joints[c.joint].friction;
    for (double dq : Velocities()) {
      EXPECT_NEAR(FrictionTorque(friction, c.form, dq), c.printed(dq), kFrictionTolerance)
          << c.name << " at dq = " << dq;
    }
  }
}

TEST(Friction, OriginalModelsAreZeroExactlyAtZeroVelocity) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  for (int joint = 0; joint < 2; ++joint) {
    EXPECT_EQ(FrictionTorque(wg2.joints[joint].friction, FrictionForm::kOriginal, 0.0), 0.0);
    EXPECT_EQ(FrictionTorque(wg2.joints[joint].friction, FrictionForm::kOriginal, -0.0), 0.0);
    // Right beside zero they jump to the Coulomb levels of eqs 10-11.
    EXPECT_GT(FrictionTorque(wg2.joints[joint].friction, FrictionForm::kOriginal, 1e-12), 0.05);
    EXPECT_LT(FrictionTorque(wg2.joints[joint].friction, FrictionForm::kOriginal, -1e-12), -0.07);
  }
}

// At a breakpoint b != 0 the piece on the side of zero velocity applies (robot_model.h): the
// values differ from the outer piece's by the jump of eqs 12-13 at +-0.1 (0.121 against 0.11523
// N*m for joint 1), so a rule that took the outer piece is seen.
TEST(Friction, BreakpointsTakeThePieceOnTheSideOfZeroVelocity) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  const JointFriction& ps = wg2.joints[0].friction;
  EXPECT_NEAR(FrictionTorque(ps, FrictionForm::kSimplified, 0.1), 1.210 * 0.1, kFrictionTolerance);
  EXPECT_NEAR(FrictionTorque(ps, FrictionForm::kSimplified, -0.1), 1.210 * -0.1,
              kFrictionTolerance);
  EXPECT_NEAR(FrictionTorque(ps, FrictionForm::kOriginal, 0.5), 0.0523 * 0.5 + 0.1100,
              kFrictionTolerance);
  EXPECT_NEAR(FrictionTorque(ps, FrictionForm::kOriginal, -0.5), 0.0475 * -0.5 - 0.1010,
              kFrictionTolerance);
  const JointFriction& fe = wg2.joints[1].friction;
  EXPECT_NEAR(FrictionTorque(fe, FrictionForm::kSimplified, 0.1), 0.645 * 0.1, kFrictionTolerance);
  EXPECT_NEAR(FrictionTorque(fe, FrictionForm::kSimplified, -0.1), 0.645 * -0.1,
              kFrictionTolerance);
}

TEST(Friction, ComputeFrictionTorquesEvaluatesEveryJointInTheSelectedForm) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  const Eigen::Vector2d dq(0.3, -0.05);
  Eigen::Vector2d tau_fri;
  ComputeFrictionTorques(wg2, FrictionForm::kSimplified, dq, &tau_fri);
  EXPECT_NEAR(tau_fri(0), Eq12(0.3), kFrictionTolerance);
  EXPECT_NEAR(tau_fri(1), Eq13(-0.05), kFrictionTolerance);
  ComputeFrictionTorques(wg2, FrictionForm::kOriginal, dq, &tau_fri);
  EXPECT_NEAR(tau_fri(0), Eq10(0.3), kFrictionTolerance);
  EXPECT_NEAR(tau_fri(1), Eq11(-0.05), kFrictionTolerance);
  // WG2 has no smooth model: the smooth form gives 0 (and ValidateRobotModel refuses a model
  // that selects it without one).
  ComputeFrictionTorques(wg2, FrictionForm::kSmooth, dq, &tau_fri);
  EXPECT_EQ(tau_fri, Eigen::Vector2d::Zero());
}

// A Jet through a piecewise model carries the slope of the piece its value falls in: the same as a
// Jet through the printed equation (at the original forms' dq = 0, value 0 and slope 0).
TEST(Friction, PiecewiseJetDerivativeIsThePrintedSlope) {
  const RobotModel wg2 = testing::Wg2ModelFromSpec();
  for (const Case& c : kCases) {
    const JointFriction& friction = wg2.joints[c.joint].friction;
    for (double dq : Velocities()) {
      const Jet1 tau = FrictionTorque(friction, c.form, Jet1(dq, 0));
      const Jet1 expected = c.printed_jet(Jet1(dq, 0));
      EXPECT_NEAR(tau.a, expected.a, kFrictionTolerance) << c.name << " at dq = " << dq;
      EXPECT_NEAR(tau.v(0), expected.v(0), kFrictionTolerance) << c.name << " at dq = " << dq;
    }
  }
  // The slopes are the printed ones, e.g. eq 12's 1.210 inside |dq| <= 0.1.
  EXPECT_EQ(FrictionTorque(wg2.joints[0].friction, FrictionForm::kSimplified, Jet1(0.05, 0)).v(0),
            1.210);
}

// The smooth form (robot_model.h):
//   tau_fri(dq) = (Fc + (Fs - Fc) exp(-(dq/vs)^2)) tanh(dq/ve) + b dq,
//   d tau_fri/d dq = (Fs - Fc) exp(-(dq/vs)^2) (-2 dq / vs^2) tanh(dq/ve)
//                    + (Fc + (Fs - Fc) exp(-(dq/vs)^2)) (1 - tanh^2(dq/ve)) / ve + b.
TEST(Friction, SmoothFormValueAndJetDerivativeMatchTheClosedForm) {
  const SmoothFriction s = testing::SmoothFrictionOf(0.11, 0.16, 0.3, 0.01, 0.05);
  auto value = [&](double v) {
    return (s.coulomb + (s.stiction - s.coulomb) *
                            std::exp(-(v / s.stribeck_velocity) * (v / s.stribeck_velocity))) *
               std::tanh(v / s.smoothing_velocity) +
           s.viscous * v;
  };
  auto derivative = [&](double v) {
    const double x = v / s.stribeck_velocity;
    const double e = std::exp(-x * x);
    const double t = std::tanh(v / s.smoothing_velocity);
    return (s.stiction - s.coulomb) * e * (-2.0 * v / (s.stribeck_velocity * s.stribeck_velocity)) *
               t +
           (s.coulomb + (s.stiction - s.coulomb) * e) * (1.0 - t * t) / s.smoothing_velocity +
           s.viscous;
  };
  JointFriction friction;
  friction.has_smooth = true;
  friction.smooth = s;
  for (double v : {0.0, 0.2, -0.2, 0.3, -0.3, 0.5, -0.5, 1.0, -1.0, 2.0, -2.0}) {
    const Jet1 tau = FrictionTorque(friction, FrictionForm::kSmooth, Jet1(v, 0));
    EXPECT_NEAR(tau.a, value(v), kFrictionTolerance) << "dq = " << v;
    EXPECT_NEAR(tau.v(0), derivative(v), kSmoothDerivativeTolerance) << "dq = " << v;
    if (v != 0.0) {
      const double difference = (SmoothFrictionTorque(s, v + kCentralDifferenceStep) -
                                 SmoothFrictionTorque(s, v - kCentralDifferenceStep)) /
                                (2 * kCentralDifferenceStep);
      EXPECT_NEAR(tau.v(0), difference, kCentralDifferenceTolerance) << "dq = " << v;
    }
  }
  // Continuous through zero, odd, and at zero the slope is (Fs / ve) + b.
  EXPECT_EQ(SmoothFrictionTorque(s, 0.0), 0.0);
  EXPECT_NEAR(SmoothFrictionTorque(s, 0.4), -SmoothFrictionTorque(s, -0.4), kFrictionTolerance);
  EXPECT_NEAR(FrictionTorque(friction, FrictionForm::kSmooth, Jet1(0.0, 0)).v(0),
              s.stiction / s.smoothing_velocity + s.viscous, kSmoothDerivativeTolerance);
}

}  // namespace
}  // namespace wg2
