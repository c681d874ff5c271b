// Hypothesis "discrete": the backward-Euler observer at the certificate's rate (observer/ndo.h),
// e_k = M_k (M_k + h Y)^-1 e_{k-1}, contracts V_k = e_k^T X^T M(q_k) X e_k with q moving, and
// delivers the certificate's rate and bandwidth within kDiscretizationTolerance
// (verify_certificate.h). The recursion is simulated here along random trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "observer/io/builtin_models.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

constexpr int kTrajectories = 20;
constexpr int kSteps = 3000;  // 3 s at 1 kHz
// One step of the recursion in double, relative to V: rounding only.
constexpr double kStepTolerance = 1e-9;

double V(const Certificate& c, const Eigen::MatrixXd& M, const Eigen::VectorXd& e) {
  const Eigen::VectorXd u = c.Y.inverse() * e;
  return u.dot(M * u);
}

TEST(HypothesisDiscrete, HoldsAtTheCertificatesRate) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "discrete");
    EXPECT_LT(report.figures.discrete_rho, 1.0);
    EXPECT_EQ(Result(report, "discrete").margin, 1.0 - report.figures.discrete_rho);
    EXPECT_GE(report.figures.discrete_alpha, (1.0 - kDiscretizationTolerance) * c.certificate.alpha);
    EXPECT_LE(report.figures.discrete_alpha, report.figures.alpha_direct_attained);
    EXPECT_LT(report.figures.discrete_step_bandwidth, 0.03);
  }
}

// The proven contraction holds step by step along random trajectories inside the workspace
// (|dq| <= dq_max, so q moves at most h dq_max per step).
TEST(HypothesisDiscrete, SimulatedRecursionContractsAtTheProvenRate) {
  const Certificate c = Wg2Certificates().back().certificate;
  const VerifyReport report = Verify(BuiltinWg2Model(), c);
  const double rho2 = report.figures.discrete_rho * report.figures.discrete_rho;
  const double h = 1.0 / c.rate_hz;
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_ratio = 0.0;
  for (int t = 0; t < kTrajectories; ++t) {
    // q_i(t) = centre + a sin(w t + phi), a w <= dq_max, a <= half range.
    Eigen::Vector2d centre, amp, freq, phase;
    for (int i = 0; i < 2; ++i) {
      const double half = 0.5 * (c.q_max[i] - c.q_min[i]);
      centre(i) = 0.5 * (c.q_max[i] + c.q_min[i]);
      amp(i) = half * (0.3 + 0.69 * unit(rng));
      freq(i) = 0.999 * c.dq_max[i] / amp(i) * unit(rng);
      phase(i) = 6.283 * unit(rng);
    }
    auto q_at = [&](int k) {
      return Eigen::Vector2d(centre.array() + amp.array() * (freq.array() * (k * h) + phase.array()).sin());
    };
    Eigen::VectorXd e = Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5);
    Eigen::MatrixXd M_prev = MassMatrix(BuiltinWg2Model(), q_at(0));
    for (int k = 1; k <= kSteps; ++k) {
      const Eigen::MatrixXd M = MassMatrix(BuiltinWg2Model(), q_at(k));
      const double v_prev = V(c, M_prev, e);
      e = M * (M + h * c.Y).lu().solve(e);
      const double ratio = V(c, M, e) / v_prev;
      worst_ratio = std::max(worst_ratio, ratio);
      ASSERT_LE(ratio, rho2 * (1.0 + kStepTolerance)) << "trajectory " << t << ", step " << k;
      M_prev = M;
      if (v_prev < 1e-200) break;
    }
  }
  // The bound is not loose either: some step comes close to it.
  EXPECT_GT(worst_ratio, rho2 * (1.0 - 1e-3));
}

TEST(HypothesisDiscrete, RefutedAtLowRatesAndOnlyThere) {
  const Certificate good = Wg2Certificates().back().certificate;
  for (double rate : {5.0, 10.0, 20.0, 100.0}) {
    Certificate c = good;
    c.rate_hz = rate;
    const VerifyReport report = Verify(BuiltinWg2Model(), c);
    EXPECT_EQ(NotProven(report), std::set<std::string>{"discrete"}) << rate << " Hz";
    const HypothesisResult& h = Result(report, "discrete");
    EXPECT_EQ(h.status, HypothesisStatus::kRefuted) << rate << " Hz: " << h.reason;
    EXPECT_LT(h.margin, 0.0);
    // The counterexample is a state at rest (dq = 0, so M_k = M_{k-1} exactly).
    ASSERT_TRUE(InBox(c, h.counterexample_q, h.counterexample_dq));
    EXPECT_EQ(h.counterexample_dq.norm(), 0.0);
    // A-stability: there the recursion still contracts, only too slowly.
    const double step = 1.0 / rate;
    const Eigen::MatrixXd M = MassMatrix(BuiltinWg2Model(), h.counterexample_q);
    const Eigen::MatrixXd T = (M + step * c.Y).transpose() * M.inverse() * (M + step * c.Y);
    EXPECT_GT(GeneralizedLambdaMin(T, M), 1.0) << rate << " Hz";
  }
  for (double rate : {500.0, 1000.0, 5000.0}) {
    Certificate c = good;
    c.rate_hz = rate;
    EXPECT_TRUE(NotProven(Verify(BuiltinWg2Model(), c)).empty()) << rate << " Hz";
  }
}

TEST(HypothesisDiscrete, AtTenHertzTheWorstStepAtRestDecaysTooSlowly) {
  Certificate c = Wg2Certificates().back().certificate;
  c.rate_hz = 10.0;
  const HypothesisResult& h = VerifyHypothesis(c, "discrete");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted);
  const double step = 1.0 / c.rate_hz;
  const Eigen::MatrixXd M = MassMatrix(BuiltinWg2Model(), h.counterexample_q);
  // Worst V_1 / V_0 at rest over e_0: with u = X e_1, V_0 = u^T (M + hY)^T M^-1 (M + hY) u.
  const Eigen::MatrixXd T = (M + step * c.Y).transpose() * M.inverse() * (M + step * c.Y);
  const double worst = 1.0 / GeneralizedLambdaMin(T, M);
  const double rate = -std::log(worst) / (2.0 * step);
  EXPECT_LT(rate, (1.0 - kDiscretizationTolerance) * c.alpha);
}

}  // namespace
}  // namespace wg2::testing
