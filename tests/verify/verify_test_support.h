// Shared helpers of the verify/ tests: the WG2 certificates to test against and checks on reports.
#ifndef WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_
#define WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_

#include <functional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "observer/certificate.h"
#include "observer/robot_model.h"
#include "verify/verify_certificate.h"

namespace wg2::testing {

// A WG2 certificate and where it came from.
struct NamedCertificate {
  std::string source;
  Certificate certificate;
};

// The certificates the proof-condition tests run on: the design's (when wg2-design-gains is part of
// the build) and the one built in test code (always), so that both are checked.
std::vector<NamedCertificate> Wg2Certificates();

// VerifyCertificate with a generous budget (tests never depend on timing).
VerifyReport Verify(const RobotModel& model, const Certificate& certificate);

// The ids of the results that are not proven.
std::set<std::string> NotProven(const VerifyReport& report);

// A copy of the result with `id` (fails the test when it is missing).
HypothesisResult Result(const VerifyReport& report, const std::string& id);

// The result with `id` of verifying `c` against the WG2 model (for the certificates a test has
// changed).
HypothesisResult VerifyHypothesis(const Certificate& c, const std::string& id);

// Verifies the named certificate against the WG2 model and expects hypothesis `id` proven (the
// failure names the certificate and verify's reason); returns the report for the test's own checks
// of the figures.
VerifyReport ExpectProven(const NamedCertificate& c, const std::string& id);

// Double helpers over the certificate's workspace (grids for independent checks).
// Points per joint of the sampled references: WG2's mass matrix depends on q_2 only, so a grid of
// q_2 is dense; the fine one for figures compared to ~1e-6 (zeta, the mass bounds, bandwidth).
inline constexpr int kCoarseGrid = 2001;
inline constexpr int kFineGrid = 4001;
Eigen::VectorXd QCentre(const Certificate& c);
std::vector<Eigen::VectorXd> QGrid(const Certificate& c, int per_joint);
std::vector<Eigen::VectorXd> VelocityVertices(const Certificate& c);
Eigen::MatrixXd Mat(const Eigen::MatrixXd& m);  // symmetrized copy
double LambdaMin(const Eigen::MatrixXd& a);
double LambdaMax(const Eigen::MatrixXd& a);
double GeneralizedLambdaMin(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
bool InBox(const Certificate& c, const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

// The card's LMI [[Y + Y^T - zeta I, Y^T], [Y, Gamma_inv]] at a given zeta.
Eigen::MatrixXd Lmi(const Certificate& c, double zeta);

// Sampling of a function of the state (q, dq) over the workspace, for independent checks of the
// suprema and infima verify proves: the extreme value and the first state that attains it.
struct SampledState {
  double value = 0.0;
  Eigen::VectorXd q;
  Eigen::VectorXd dq;
};
using StateFunction = std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& dq)>;
// The velocities sampled at one q (called once per q, so that it may draw random ones).
using VelocitySample = std::function<std::vector<Eigen::VectorXd>()>;

// min / max of f over QGrid(c, per_joint) x velocities(); without `velocities`, the vertices of the
// velocity box (VelocityVertices).
SampledState MinOverStates(const Certificate& c, int per_joint, const StateFunction& f,
                           const VelocitySample& velocities = {});
SampledState MaxOverStates(const Certificate& c, int per_joint, const StateFunction& f,
                           const VelocitySample& velocities = {});

}  // namespace wg2::testing

#endif  // WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_
