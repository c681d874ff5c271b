// Friction identification (paper section 3.3): from simulated constant-velocity runs of the WG2
// with its sensors on (encoder quantization, filtered velocity difference, torque noise), the
// points and fits recover the coefficients of eqs 10-13; the smooth form fits better near zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "design/identification/friction_fit.h"
#include "design/identification/friction_points.h"
#include "design/identification/parametric_friction.h"
#include "observer/friction.h"
#include "observer/io/builtin_models.h"
#include "observer/io/input_error.h"
#include "tests/design/identification/sim_logs.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr double kCoefficientTolerance = 0.05;  // the bound, relative

// Velocities of the runs, as in the paper's Figure 4: dense near zero, out to the 2 rad/s limit.
const std::vector<double> kVelocities = {0.03, 0.06, 0.085, 0.15, 0.25, 0.35, 0.45, 0.6,
                                         0.8,  1.0,  1.2,   1.4,  1.6,  1.8,  1.95};
constexpr int kCycles = 2;  // back-and-forth runs per velocity

// A continuous (Stribeck) friction for the smooth-form comparison, close to the paper's joint 1.
SmoothFriction StribeckTruth() {
  return testing::SmoothFrictionOf(0.11, 0.15, 0.08, 0.02, 0.01);
}

RobotModel StribeckPlant() {
  RobotModel m = BuiltinWg2Model();
  for (JointSpec& j : m.joints) {
    j.friction.has_smooth = true;
    j.friction.smooth = StribeckTruth();
  }
  return m;
}

// The friction points of joint `joint` from runs at kVelocities with the plant's friction `truth`,
// made once per (joint, truth) and process: several tests share them.
const std::vector<FrictionPoint>& Points(int joint, TrueFriction truth) {
  static std::map<std::pair<int, TrueFriction>, std::vector<FrictionPoint>> cache;
  auto it = cache.find({joint, truth});
  if (it != cache.end()) return it->second;
  const RobotModel plant = truth == TrueFriction::kSmooth ? StribeckPlant() : BuiltinWg2Model();
  std::vector<FrictionPoint> all;
  const std::uint64_t seed = 100 * joint + static_cast<int>(truth);
  for (const RecordedLog& log : testing::ConstantVelocityLogs(plant, joint, kVelocities, truth,
                                                              testing::kTorqueNoise, seed, kCycles)) {
    // The identification's model is the CAD model: it knows nothing of the plant's friction.
    const std::vector<FrictionPoint> p = ExtractFrictionPoints(BuiltinWg2Model(), log, joint);
    all.insert(all.end(), p.begin(), p.end());
  }
  return cache.emplace(std::make_pair(joint, truth), all).first->second;
}

// Largest relative error of the fit's slopes and intercepts against the true law (an intercept
// held at 0 is exact by construction and not counted).
double WorstRelativeError(const PiecewiseLinearFriction& truth, const FrictionFit& fit,
                          const std::string& what) {
  EXPECT_EQ(fit.piecewise.slopes.size(), truth.slopes.size());
  if (fit.piecewise.slopes.size() != truth.slopes.size()) return INFINITY;
  double worst = 0.0;
  for (size_t k = 0; k < truth.slopes.size(); ++k) {
    const double ds = std::abs(fit.piecewise.slopes[k] - truth.slopes[k]) / std::abs(truth.slopes[k]);
    std::printf("[ friction ] %s piece %zu: slope %.5f (true %.5f, %.2f%%)", what.c_str(), k,
                fit.piecewise.slopes[k], truth.slopes[k], 100 * ds);
    worst = std::max(worst, ds);
    if (truth.intercepts[k] != 0.0) {
      const double di =
          std::abs(fit.piecewise.intercepts[k] - truth.intercepts[k]) / std::abs(truth.intercepts[k]);
      std::printf(", intercept %.5f (true %.5f, %.2f%%)", fit.piecewise.intercepts[k],
                  truth.intercepts[k], 100 * di);
      worst = std::max(worst, di);
    }
    std::printf("\n");
  }
  std::printf("[ friction ] %s: worst coefficient error %.2f%%\n", what.c_str(), 100 * worst);
  return worst;
}

FrictionFit FitGiven(const std::vector<FrictionPoint>& points, FrictionForm form,
                     const PiecewiseLinearFriction& structure) {
  PiecewiseStructure s;
  s.breakpoints = structure.breakpoints;
  const FrictionFit fit = FitPiecewiseFriction(points, form, s);
  std::printf("%s", DescribeFit(fit).c_str());
  return fit;
}

TEST(FrictionIdentification, OriginalFormEq10OfJointOneWithinFivePercent) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.original;
  const FrictionFit fit = FitGiven(Points(0, TrueFriction::kOriginal), FrictionForm::kOriginal, truth);
  EXPECT_TRUE(fit.converged);
  EXPECT_LT(WorstRelativeError(truth, fit, "original eq 10"), kCoefficientTolerance);
}

TEST(FrictionIdentification, OriginalFormEq11OfJointTwoWithinFivePercent) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[1].friction.original;
  const FrictionFit fit = FitGiven(Points(1, TrueFriction::kOriginal), FrictionForm::kOriginal, truth);
  EXPECT_LT(WorstRelativeError(truth, fit, "original eq 11"), kCoefficientTolerance);
}

TEST(FrictionIdentification, SimplifiedFormEq12OfJointOneWithinFivePercent) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.simplified;
  const FrictionFit fit =
      FitGiven(Points(0, TrueFriction::kSimplified), FrictionForm::kSimplified, truth);
  EXPECT_LT(WorstRelativeError(truth, fit, "simplified eq 12"), kCoefficientTolerance);
  // The zone through the origin: its intercept is held at 0, as eq 12 has it.
  EXPECT_EQ(fit.piecewise.intercepts[2], 0.0);
}

TEST(FrictionIdentification, SimplifiedFormEq13OfJointTwoWithinFivePercent) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[1].friction.simplified;
  const FrictionFit fit =
      FitGiven(Points(1, TrueFriction::kSimplified), FrictionForm::kSimplified, truth);
  EXPECT_LT(WorstRelativeError(truth, fit, "simplified eq 13"), kCoefficientTolerance);
}

TEST(FrictionIdentification, FittedBreakpointsFindTheKinksOfEq10) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.original;
  PiecewiseStructure s;
  s.breakpoints = {-0.3, 0.0, 0.8};  // deliberately off
  s.fit_breakpoints = true;
  const FrictionFit fit = FitPiecewiseFriction(Points(0, TrueFriction::kOriginal),
                                               FrictionForm::kOriginal, s);
  std::printf("%s", DescribeFit(fit).c_str());
  ASSERT_EQ(fit.breakpoints.size(), 3u);
  // The data place each kink in the gap between two run velocities around +-0.5.
  EXPECT_TRUE(fit.breakpoints[0].fitted);
  EXPECT_LE(fit.breakpoints[0].low, -0.5);
  EXPECT_GE(fit.breakpoints[0].high, -0.5);
  EXPECT_FALSE(fit.breakpoints[1].fitted);
  EXPECT_EQ(fit.breakpoints[1].value, 0.0);
  EXPECT_LE(fit.breakpoints[2].low, 0.5);
  EXPECT_GE(fit.breakpoints[2].high, 0.5);
  EXPECT_LT(WorstRelativeError(truth, fit, "original eq 10, fitted breakpoints"),
            kCoefficientTolerance);
}

TEST(FrictionIdentification, RobustLossIgnoresAnOutlierPoint) {
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.original;
  std::vector<FrictionPoint> points = Points(0, TrueFriction::kOriginal);
  FrictionPoint bad = points[points.size() / 2];
  bad.friction += 0.05;  // a bump on the link, 40% of the friction level
  points.push_back(bad);
  const FrictionFit fit = FitGiven(points, FrictionForm::kOriginal, truth);
  const double huber = WorstRelativeError(truth, fit, "original eq 10 + outlier, Huber");
  FrictionFitOptions ls;
  ls.robust = false;
  PiecewiseStructure s;
  s.breakpoints = truth.breakpoints;
  const FrictionFit plain = FitPiecewiseFriction(points, FrictionForm::kOriginal, s, ls);
  const double squares = WorstRelativeError(truth, plain, "original eq 10 + outlier, least squares");
  // The outlier wrecks the least-squares slope of its piece; Huber keeps it near the truth (its
  // remaining error is the piece's statistical error, of a few percent with one point fewer).
  EXPECT_GT(squares, 1.0);
  EXPECT_LT(huber, 0.05 * squares);
  EXPECT_LT(huber, 2 * kCoefficientTolerance);
}

TEST(FrictionIdentification, StandardErrorsMatchTheScatterOfTheCoefficients) {
  // A fit's standard error is the spread the coefficient would have over repeated experiments; the
  // error against the truth should be of that size (within 4 standard errors).
  const PiecewiseLinearFriction& truth = BuiltinWg2Model().joints[0].friction.original;
  const FrictionFit fit = FitGiven(Points(0, TrueFriction::kOriginal), FrictionForm::kOriginal, truth);
  for (size_t k = 0; k < truth.slopes.size(); ++k) {
    const FittedCoefficient& slope = fit.coefficients[2 * k];
    ASSERT_TRUE(std::isfinite(slope.std_error)) << slope.name;
    EXPECT_GT(slope.std_error, 0.0);
    EXPECT_LT(std::abs(slope.value - truth.slopes[k]), 4.0 * slope.std_error) << slope.name;
  }
}

TEST(FrictionIdentification, SmoothFormFitsContinuousFrictionBetterNearZero) {
  const std::vector<FrictionPoint>& points = Points(0, TrueFriction::kSmooth);
  const JointFriction& cad = BuiltinWg2Model().joints[0].friction;
  const FrictionFit original = FitGiven(points, FrictionForm::kOriginal, cad.original);
  const FrictionFit simplified = FitGiven(points, FrictionForm::kSimplified, cad.simplified);
  const FrictionFit smooth = FitSmoothFriction(points);
  std::printf("%s", DescribeFit(smooth).c_str());
  std::printf("[ friction ] rms near zero (|dq| < %.2f rad/s, %d points): original %.5f, simplified "
              "%.5f, smooth %.5f N*m; overall %.5f, %.5f, %.5f N*m\n",
              FrictionFitOptions().near_zero_speed, smooth.points_near_zero, original.rms_near_zero,
              simplified.rms_near_zero, smooth.rms_near_zero, original.rms, simplified.rms, smooth.rms);
  ASSERT_GT(smooth.points_near_zero, 3);
  EXPECT_LT(smooth.rms_near_zero, 0.5 * original.rms_near_zero);
  EXPECT_LT(smooth.rms_near_zero, 0.5 * simplified.rms_near_zero);
  // Its coefficients: the Stribeck law of the plant.
  const SmoothFriction t = StribeckTruth();
  EXPECT_NEAR(smooth.smooth.coulomb, t.coulomb, kCoefficientTolerance * t.coulomb);
  EXPECT_NEAR(smooth.smooth.stiction, t.stiction, kCoefficientTolerance * t.stiction);
  EXPECT_NEAR(smooth.smooth.viscous, t.viscous, 2 * kCoefficientTolerance * t.viscous);
  EXPECT_NEAR(smooth.smooth.stribeck_velocity, t.stribeck_velocity,
              2 * kCoefficientTolerance * t.stribeck_velocity);
  // Continuous at zero, unlike eq 10.
  EXPECT_LT(std::abs(smooth.Evaluate(1e-9)), 1e-3);
}

TEST(FrictionIdentification, SmoothFormNeedsBothSignsOfVelocity) {
  std::vector<FrictionPoint> points;
  for (const FrictionPoint& p : Points(0, TrueFriction::kSmooth)) {
    if (p.velocity > 0) points.push_back(p);
  }
  EXPECT_THROW(
      {
        try {
          FitSmoothFriction(points);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("both signs"), std::string::npos) << e.what();
          throw;
        }
      },
      InputError);
}

TEST(FrictionIdentification, TooFewPointsInAPieceIsAClearError) {
  PiecewiseStructure s;
  s.breakpoints = {-0.5, 0.0, 0.5, 1.97};  // nothing beyond 1.97 rad/s
  try {
    FitPiecewiseFriction(Points(0, TrueFriction::kOriginal), FrictionForm::kOriginal, s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--breakpoints");
    EXPECT_NE(std::string(e.what()).find("dq > 1.97: 0"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("way back"), std::string::npos) << e.what();
  }
}

TEST(FrictionIdentification, RunsWithoutTheirWayBackAreNamedAsTheCause) {
  // The README's old recipe: runs too short for their way back give positive plateaus only, and
  // eq 10's negative pieces have no points; the message says where negative plateaus come from.
  std::vector<FrictionPoint> positive;
  for (const FrictionPoint& p : Points(0, TrueFriction::kOriginal)) {
    if (p.velocity > 0.0) positive.push_back(p);
  }
  try {
    FitPiecewiseFriction(positive, FrictionForm::kOriginal, PiecewiseStructure{{-0.5, 0.0, 0.5}, false});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-0.5 < dq < 0: 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("negative plateau is its way back"), std::string::npos) << e.what();
  }
}

TEST(ParametricFriction, MatchesTheObserversSmoothFriction) {
  const SmoothFriction s = StribeckTruth();
  for (double dq : {-1.5, -0.1, -0.01, 0.0, 0.003, 0.07, 2.0}) {
    EXPECT_NEAR(SmoothTorque(s.coulomb, s.stiction, s.stribeck_velocity, s.smoothing_velocity,
                             s.viscous, dq),
                SmoothFrictionTorque(s, dq), 1e-15);
  }
}

}  // namespace
}  // namespace wg2
