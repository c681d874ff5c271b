// Hypothesis "bandwidth": the eigenvalues of L(q) = Y M(q)^-1 lie in (0, omega_max] over the q-box
// (W M W - Y >= 0, W = diag(sqrt(omega_i)), for per-joint caps) and inside the stated range.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "observer/io/builtin_models.h"
#include "observer/math/dense_eigen.h"
#include "tests/testing/test_certificates.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

struct Range {
  double lo = 1e300, hi = -1e300;
  Eigen::VectorXd q_hi;
};

Range SampledRange(const Certificate& c) {
  Range r;
  for (const Eigen::VectorXd& q : QGrid(c, kFineGrid)) {
    const Eigen::VectorXcd e = Eigenvalues(c.Y * MassMatrix(BuiltinWg2Model(), q).inverse());
    for (int i = 0; i < e.size(); ++i) {
      EXPECT_LE(std::fabs(e(i).imag()), 1e-9 * std::fabs(e(i).real()));
      r.lo = std::min(r.lo, e(i).real());
      if (e(i).real() > r.hi) {
        r.hi = e(i).real();
        r.q_hi = q;
      }
    }
  }
  return r;
}

TEST(HypothesisBandwidth, HoldsAndVerifysRangeContainsTheSampledEigenvalues) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "bandwidth");
    const Range r = SampledRange(c.certificate);
    EXPECT_GT(report.figures.L_min_lower, 0.0);
    EXPECT_LE(report.figures.L_min_lower, r.lo);
    EXPECT_GE(report.figures.L_max_upper, r.hi);
    EXPECT_LE(report.figures.L_max_upper - report.figures.L_min_lower, (r.hi - r.lo) + 1e-4 * r.hi);
    EXPECT_LE(r.hi, c.certificate.omega_max[0]);
  }
}

TEST(HypothesisBandwidth, RefutedWhenOmegaMaxIsBelowTheLargestEigenvalue) {
  Certificate c = Wg2Certificates().back().certificate;
  const Range r = SampledRange(c);
  c.omega_max.assign(2, 0.999 * r.hi);
  const HypothesisResult& h = VerifyHypothesis(c, "bandwidth");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_TRUE(InBox(c, h.counterexample_q, {}));
  const Eigen::VectorXcd e = Eigenvalues(c.Y * MassMatrix(BuiltinWg2Model(), h.counterexample_q).inverse());
  EXPECT_GT(std::max(e(0).real(), e(1).real()), c.omega_max[0]);
}

TEST(HypothesisBandwidth, RefutedWhenTheStatedRangeIsWrong) {
  Certificate c = Wg2Certificates().back().certificate;
  c.L_eigenvalue_max = 0.99 * SampledRange(c).hi;
  EXPECT_EQ(VerifyHypothesis(c, "bandwidth").status, HypothesisStatus::kRefuted);
}

TEST(HypothesisBandwidth, PerJointCapsAreWMWMinusY) {
  // Y = W S W with S <= M(q) on the q-box (the test certificate's S = Y / omega) satisfies the caps
  // (10, 40) rad/s; lowering one joint's cap breaks them.
  Certificate c = Wg2Certificates().back().certificate;
  const Eigen::MatrixXd S = c.Y / c.omega_max[0];
  const Eigen::Vector2d w(std::sqrt(10.0), std::sqrt(40.0));
  c.Y = w.asDiagonal() * S * w.asDiagonal();
  c.omega_max = {10.0, 40.0};
  RestateDerivedFields(BuiltinWg2Model(), &c);
  EXPECT_EQ(VerifyHypothesis(c, "bandwidth").status, HypothesisStatus::kProven);
  c.omega_max = {10.0, 39.0};
  EXPECT_EQ(VerifyHypothesis(c, "bandwidth").status, HypothesisStatus::kRefuted);
}

TEST(HypothesisBandwidth, UndecidedForANonSymmetricY) {
  Certificate c = Wg2Certificates().back().certificate;
  c.Y(0, 1) += 1e-9;
  const HypothesisResult& h = VerifyHypothesis(c, "bandwidth");
  EXPECT_EQ(h.status, HypothesisStatus::kUndecided);
  EXPECT_NE(h.reason.find("not symmetric"), std::string::npos) << h.reason;
}

}  // namespace
}  // namespace wg2::testing
