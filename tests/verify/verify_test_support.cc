#include "tests/verify/verify_test_support.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/math/dense_eigen.h"
#include "tests/testing/test_certificates.h"

namespace wg2::testing {

std::vector<NamedCertificate> Wg2Certificates() {
  std::vector<NamedCertificate> out;
  // Written at build time by wg2-design-gains (tests/CMakeLists.txt); a missing file is a failure.
  out.push_back({"wg2-design-gains", LoadCertificateFile(WG2_TEST_GAINS_JSON)});
  out.push_back({"BuildTestCertificate", BuildTestCertificate(BuiltinWg2Model())});
  return out;
}

VerifyReport Verify(const RobotModel& model, const Certificate& certificate) {
  VerifyOptions options;
  options.time_budget_seconds = 600.0;
  return VerifyCertificate(model, certificate, options);
}

std::set<std::string> NotProven(const VerifyReport& report) {
  std::set<std::string> ids;
  for (const HypothesisResult& h : report.results) {
    if (h.status != HypothesisStatus::kProven) ids.insert(h.id);
  }
  return ids;
}

HypothesisResult Result(const VerifyReport& report, const std::string& id) {
  const HypothesisResult* h = report.Find(id);
  if (h == nullptr) {
    ADD_FAILURE() << "no result '" << id << "' in the report";
    return {};
  }
  return *h;
}

HypothesisResult VerifyHypothesis(const Certificate& c, const std::string& id) {
  return Result(Verify(BuiltinWg2Model(), c), id);
}

VerifyReport ExpectProven(const NamedCertificate& c, const std::string& id) {
  VerifyReport report = Verify(BuiltinWg2Model(), c.certificate);
  const HypothesisResult h = Result(report, id);
  EXPECT_EQ(h.status, HypothesisStatus::kProven) << c.source << ": " << h.reason;
  return report;
}

Eigen::VectorXd QCentre(const Certificate& c) {
  Eigen::VectorXd q(c.dof());
  for (int i = 0; i < c.dof(); ++i) q(i) = 0.5 * (c.q_min[i] + c.q_max[i]);
  return q;
}

std::vector<Eigen::VectorXd> QGrid(const Certificate& c, int per_joint) {
  const int n = c.dof();
  std::vector<Eigen::VectorXd> out;
  int total = 1;
  for (int i = 1; i < n; ++i) total *= per_joint;
  for (int s = 0; s < total; ++s) {
    Eigen::VectorXd q = QCentre(c);
    int index = s;
    for (int j = 1; j < n; ++j) {
      const int k = index % per_joint;
      index /= per_joint;
      q(j) = c.q_min[j] + (c.q_max[j] - c.q_min[j]) * k / (per_joint - 1);
    }
    out.push_back(q);
  }
  return out;
}

std::vector<Eigen::VectorXd> VelocityVertices(const Certificate& c) {
  const int n = c.dof();
  std::vector<Eigen::VectorXd> out;
  for (int mask = 0; mask < (1 << n); ++mask) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = (mask >> i & 1) ? c.dq_max[i] : -c.dq_max[i];
    out.push_back(v);
  }
  return out;
}

Eigen::MatrixXd Mat(const Eigen::MatrixXd& m) { return 0.5 * (m + m.transpose()); }

double LambdaMin(const Eigen::MatrixXd& a) { return SymmetricEigen(Mat(a)).eigenvalues()(0); }

double LambdaMax(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd e = SymmetricEigen(Mat(a)).eigenvalues();
  return e(e.size() - 1);
}

double GeneralizedLambdaMin(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return GeneralizedSymmetricEigen(Mat(a), Mat(b)).eigenvalues()(0);
}

bool InBox(const Certificate& c, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  if (q.size() != c.dof()) return false;
  for (int i = 0; i < c.dof(); ++i) {
    if (q(i) < c.q_min[i] || q(i) > c.q_max[i]) return false;
    if (dq.size() && std::fabs(dq(i)) > c.dq_max[i]) return false;
  }
  return true;
}

Eigen::MatrixXd Lmi(const Certificate& c, double zeta) {
  const int n = c.dof();
  Eigen::MatrixXd lmi(2 * n, 2 * n);
  lmi << c.Y + c.Y.transpose() - zeta * Eigen::MatrixXd::Identity(n, n), c.Y.transpose(), c.Y,
      c.Gamma_inv;
  return lmi;
}

namespace {

// The first state where f is most extreme, with `better(a, b)` meaning a is more extreme than b.
SampledState ExtremeOverStates(const Certificate& c, int per_joint, const StateFunction& f,
                               const VelocitySample& velocities, double start,
                               const std::function<bool(double, double)>& better) {
  SampledState best;
  best.value = start;
  for (const Eigen::VectorXd& q : QGrid(c, per_joint)) {
    for (const Eigen::VectorXd& v : velocities ? velocities() : VelocityVertices(c)) {
      const double value = f(q, v);
      if (better(value, best.value)) {
        best.value = value;
        best.q = q;
        best.dq = v;
      }
    }
  }
  return best;
}

}  // namespace

SampledState MinOverStates(const Certificate& c, int per_joint, const StateFunction& f,
                           const VelocitySample& velocities) {
  return ExtremeOverStates(c, per_joint, f, velocities, 1e300, std::less<double>());
}

SampledState MaxOverStates(const Certificate& c, int per_joint, const StateFunction& f,
                           const VelocitySample& velocities) {
  return ExtremeOverStates(c, per_joint, f, velocities, -1e300, std::greater<double>());
}

}  // namespace wg2::testing
