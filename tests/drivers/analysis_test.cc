// Figures of merit (drivers/analysis.h) against closed forms.
#include "drivers/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "observer/math/constants.h"

namespace wg2 {
namespace {


TEST(CompareToReference, RmsOfASinusoidalError) {
  // Error 0.1 sin over whole periods: rms 0.1 / sqrt(2); reference peak 2.
  const int n = 1000;
  Eigen::MatrixXd est(1, n), ref(1, n);
  for (int k = 0; k < n; ++k) {
    ref(0, k) = 2.0 * std::cos(2 * kPi * k / n);
    est(0, k) = ref(0, k) + 0.1 * std::sin(2 * kPi * 5 * k / n);
  }
  const JointError e = CompareToReference(est, ref)[0];
  EXPECT_NEAR(e.rms_error, 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(e.peak_reference, 2.0);
  EXPECT_NEAR(e.percent_of_peak(), 100 * 0.1 / std::sqrt(2.0) / 2.0, 1e-9);
  EXPECT_EQ(e.samples, n);
}

TEST(CompareToReference, SkipsSamplesWithMaskedStatus) {
  Eigen::MatrixXd est(1, 3), ref(1, 3);
  est << 1, 100, 1;
  ref << 0, 0, 0;
  const std::vector<std::uint32_t> status = {0, 1, 0};
  const JointError e = CompareToReference(est, ref, &status, 1)[0];
  EXPECT_EQ(e.samples, 2);
  EXPECT_DOUBLE_EQ(e.rms_error, 1.0);
}

TEST(StepResponses, FirstOrderRiseTimeIsLn9OverLambda) {
  // A step of 0.3 at t = 1 s followed by a first-order estimate of rate lambda: 10-90% takes
  // ln(9) / lambda, 90% is reached ln(10) / lambda after the step.
  const double lambda = 20.0, h = 1e-4;
  std::vector<double> t;
  Eigen::MatrixXd ref(1, 30001), est(1, 30001);
  for (int k = 0; k <= 30000; ++k) {
    t.push_back(k * h);
    ref(0, k) = t[k] >= 1.0 ? 0.3 : 0.0;
    est(0, k) = t[k] >= 1.0 ? 0.3 * (1.0 - std::exp(-lambda * (t[k] - (1.0 - h)))) : 0.0;
  }
  const std::vector<StepResponse> steps = StepResponses(t, ref, est);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(steps[0].t_step, 1.0 - h, 1e-12);
  EXPECT_DOUBLE_EQ(steps[0].to, 0.3);
  EXPECT_NEAR(steps[0].rise_time, std::log(9.0) / lambda, 2 * h);
  EXPECT_NEAR(steps[0].delay, std::log(10.0) / lambda, 2 * h);
}

TEST(StepResponses, ASlowSinusoidHasNoSteps) {
  std::vector<double> t;
  Eigen::MatrixXd ref(1, 20001);
  for (int k = 0; k <= 20000; ++k) {
    t.push_back(k * 1e-3);
    ref(0, k) = 0.3 * std::sin(kPi * t[k]);  // 0.5 Hz
  }
  EXPECT_TRUE(StepResponses(t, ref, ref).empty());
}

}  // namespace
}  // namespace wg2
