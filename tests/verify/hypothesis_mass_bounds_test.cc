// Hypothesis "mass_bounds": the claims M_star >= M(q) and lambda_min(M(q)) >= m_min > 0 on the q-box,
// which the rate claim and the ultimate bound rest on; checked against dense sampling here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "observer/io/builtin_models.h"
#include "observer/robot_model.h"
#include "tests/testing/test_certificates.h"
#include "tests/testing/test_models.h"
#include "tests/verify/verify_test_support.h"

namespace wg2::testing {
namespace {

struct Sampled {
  double star_margin = 1e300;  // min lambda_min(M_star - M(q))
  double m_min = 1e300;        // min lambda_min(M(q))
  Eigen::VectorXd argmin_star;
};

Sampled Sample(const Certificate& c) {
  Sampled s;
  for (const Eigen::VectorXd& q : QGrid(c, kFineGrid)) {
    const Eigen::MatrixXd M = MassMatrix(BuiltinWg2Model(), q);
    const double star = LambdaMin(c.M_star - M);
    if (star < s.star_margin) {
      s.star_margin = star;
      s.argmin_star = q;
    }
    s.m_min = std::min(s.m_min, LambdaMin(M));
  }
  return s;
}

TEST(HypothesisMassBounds, HoldsAndVerifysMinimumMatchesSampling) {
  for (const NamedCertificate& c : Wg2Certificates()) {
    const VerifyReport report = ExpectProven(c, "mass_bounds");
    const Sampled s = Sample(c.certificate);
    EXPECT_GE(s.star_margin, 0.0) << c.source;
    EXPECT_LE(report.figures.m_lower, s.m_min);
    EXPECT_GE(report.figures.m_lower, s.m_min * (1.0 - 1e-3));
    EXPECT_LE(c.certificate.m_min, report.figures.m_lower) << c.source;
  }
}

TEST(HypothesisMassBounds, RefutedWhenMStarIsTooSmall) {
  Certificate c = Wg2Certificates().back().certificate;
  const Sampled s = Sample(c);
  c.M_star -= (s.star_margin + 1e-6 * c.M_star.norm()) * Eigen::MatrixXd::Identity(2, 2);
  const HypothesisResult& h = VerifyHypothesis(c, "mass_bounds");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  ASSERT_TRUE(InBox(c, h.counterexample_q, {}));
  EXPECT_LT(LambdaMin(c.M_star - MassMatrix(BuiltinWg2Model(), h.counterexample_q)), 0.0);
}

TEST(HypothesisMassBounds, RefutedWhenMMinIsTooLarge) {
  Certificate c = Wg2Certificates().back().certificate;
  c.m_min = Sample(c).m_min * (1.0 + 1e-4);
  const HypothesisResult& h = VerifyHypothesis(c, "mass_bounds");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_LT(LambdaMin(MassMatrix(BuiltinWg2Model(), h.counterexample_q)), c.m_min);
}

// Issue 15: "m_min = 0.00120289 exceeds lambda_min(M(q)) <= 0.00120289": the refutation prints as
// many digits as it takes for its numbers to show the relation its words state.
TEST(HypothesisMassBounds, ARefutationByAHairPrintsNumbersThatDiffer) {
  Certificate c = Wg2Certificates().back().certificate;
  c.m_min = Sample(c).m_min * (1.0 + 1e-6);
  const HypothesisResult& h = VerifyHypothesis(c, "mass_bounds");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  const std::string& r = h.reason;
  const std::size_t at = r.find("m_min = "), upper = r.find("lambda_min(M(q)) <= ");
  ASSERT_TRUE(at != std::string::npos && upper != std::string::npos) << r;
  const double stated = std::stod(r.substr(at + 8)), bound = std::stod(r.substr(upper + 20));
  EXPECT_GT(stated, bound) << r;
}

TEST(HypothesisMassBounds, RefutedWhenMMinIsNotPositive) {
  Certificate c = Wg2Certificates().back().certificate;
  c.m_min = 0.0;
  EXPECT_EQ(VerifyHypothesis(c, "mass_bounds").status, HypothesisStatus::kRefuted);
}

// A geared arm (the PUMA 560's joints 1-3, with armature): M(q) = diag(armature) + the links' PSD
// terms, so lambda_min(M) >= the least armature. An m_min at that floor is proven from the model
// alone (no search; the dense sampling confirms the floor), one between the floor and the sampled
// minimum by the search, one above the sampled minimum is refuted all the same.
TEST(HypothesisMassBounds, TheLeastArmatureProvesMMinOfAGearedArm) {
  const RobotModel arm = Puma560ArmExample();
  const double floor = ArmatureLowerBound(arm);
  ASSERT_GT(floor, 0.0);
  Certificate c = BuildTestCertificate(arm);
  // A sub-box of the workspace keeps the searches short (only mass_bounds is looked at here).
  for (int k = 1; k < 3; ++k) {
    const double centre = 0.5 * (c.q_min[k] + c.q_max[k]);
    c.q_min[k] = centre - 0.3;
    c.q_max[k] = centre + 0.3;
  }
  double sampled = 1e300;
  for (const Eigen::VectorXd& q : QGrid(c, 31)) sampled = std::min(sampled, LambdaMin(MassMatrix(arm, q)));
  ASSERT_GT(sampled, floor * 1.05);  // the floor is 14% below the minimum on this arm

  c.m_min = floor;
  VerifyReport report = Verify(arm, c);
  HypothesisResult h = Result(report, "mass_bounds");
  EXPECT_EQ(h.status, HypothesisStatus::kProven) << h.reason;
  EXPECT_NE(h.reason.find("the least armature"), std::string::npos) << h.reason;
  EXPECT_EQ(report.figures.m_lower, floor);

  c.m_min = 0.5 * (floor + sampled);
  report = Verify(arm, c);
  h = Result(report, "mass_bounds");
  EXPECT_EQ(h.status, HypothesisStatus::kProven) << h.reason;
  EXPECT_NE(h.reason.find("] ("), std::string::npos) << h.reason;  // the searched bracket
  EXPECT_GE(report.figures.m_lower, c.m_min);
  EXPECT_LE(report.figures.m_lower, sampled);

  c.m_min = sampled * (1.0 + 1e-3);
  h = Result(Verify(arm, c), "mass_bounds");
  ASSERT_EQ(h.status, HypothesisStatus::kRefuted) << h.reason;
  EXPECT_LT(LambdaMin(MassMatrix(arm, h.counterexample_q)), c.m_min);
}

}  // namespace
}  // namespace wg2::testing
