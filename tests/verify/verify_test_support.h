// Shared helpers of the verify/ tests: the WG2 certificates to test against and checks on reports.
#ifndef WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_
#define WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_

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

// Double helpers over the certificate's workspace (grids for independent checks).
Eigen::VectorXd QCentre(const Certificate& c);
std::vector<Eigen::VectorXd> QGrid(const Certificate& c, int per_joint);
std::vector<Eigen::VectorXd> VelocityVertices(const Certificate& c);
Eigen::MatrixXd Mat(const Eigen::MatrixXd& m);  // symmetrized copy
double LambdaMin(const Eigen::MatrixXd& a);
double LambdaMax(const Eigen::MatrixXd& a);
double GeneralizedLambdaMin(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
bool InBox(const Certificate& c, const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

}  // namespace wg2::testing

#endif  // WG2_TESTS_VERIFY_VERIFY_TEST_SUPPORT_H_
