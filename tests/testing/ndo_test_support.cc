#include "tests/testing/ndo_test_support.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/dense_eigen.h"
#include "tests/testing/test_certificates.h"

namespace wg2::testing {
namespace {

// Grid of the q-box: about 10^4 states in all.
std::vector<Eigen::VectorXd> QGrid(const RobotModel& model) {
  const int n = model.dof();
  const int per_joint = std::max(3, static_cast<int>(std::floor(std::pow(1e4, 1.0 / n))));
  std::vector<Eigen::VectorXd> grid;
  std::vector<int> index(n, 0);
  while (true) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const JointSpec& j = model.joints[i];
      q(i) = j.q_min + (j.q_max - j.q_min) * index[i] / (per_joint - 1);
    }
    grid.push_back(q);
    int i = 0;
    while (i < n && ++index[i] == per_joint) index[i++] = 0;
    if (i == n) break;
  }
  return grid;
}

struct SampledFigures {
  Eigen::MatrixXd M_c, M_star;
  double zeta = 0.0, m_min = 0.0;
  std::vector<Eigen::MatrixXd> M;  // at the grid points
};

SampledFigures Sample(const RobotModel& model) {
  const int n = model.dof();
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(n);
  SampledFigures f;
  Eigen::VectorXd q_c(n);
  for (int i = 0; i < n; ++i) q_c(i) = 0.5 * (model.joints[i].q_min + model.joints[i].q_max);
  ComputeMassMatrix(chain, q_c, &data);
  f.M_c = data.M;
  double rho = 0.0;
  f.m_min = 1e300;
  for (const Eigen::VectorXd& q : QGrid(model)) {
    for (int vertex = 0; vertex < (1 << n); ++vertex) {
      Eigen::VectorXd dq(n);
      for (int i = 0; i < n; ++i) dq(i) = ((vertex >> i) & 1 ? 1.0 : -1.0) * model.joints[i].dq_max;
      ComputeDynamics(chain, q, dq, &data);
      const Eigen::VectorXd eig = SymmetricEigen(data.Mdot, Eigen::EigenvaluesOnly).eigenvalues();
      f.zeta = std::max(f.zeta, eig.cwiseAbs().maxCoeff());
    }
    f.M.push_back(data.M);
    const Eigen::VectorXd eig_diff = SymmetricEigen(data.M - f.M_c, Eigen::EigenvaluesOnly).eigenvalues();
    rho = std::max(rho, eig_diff.maxCoeff());
    const Eigen::VectorXd eig_m = SymmetricEigen(data.M, Eigen::EigenvaluesOnly).eigenvalues();
    f.m_min = std::min(f.m_min, eig_m.minCoeff());
  }
  f.zeta *= 1.05;
  f.m_min *= 0.99;
  f.M_star = f.M_c + 1.01 * rho * Eigen::MatrixXd::Identity(n, n);
  return f;
}

Certificate Build(const RobotModel& model, const SampledFigures& f, const Eigen::MatrixXd& Y,
                  double omega_max, double rate_hz) {
  const int n = model.dof();
  Certificate c = CertificateOfModel(model);
  c.rate_hz = rate_hz > 0.0 ? rate_hz : model.rate_hz;
  c.zeta_upper = f.zeta;
  c.zeta_lower = f.zeta / 1.05;
  c.M_star = f.M_star;
  c.m_min = f.m_min;
  c.objective = "rate";
  c.omega_max.assign(n, omega_max);
  c.Y = Y;
  c.X = Y.inverse();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S = Y + Y.transpose() - f.zeta * I;
  c.alpha =
      0.999 * GeneralizedSymmetricEigen(S, 2.0 * f.M_star, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  c.Gamma = 2.0 * c.alpha * c.X.transpose() * f.M_star * c.X;
  c.Gamma_inv = c.Gamma.inverse();
  Eigen::MatrixXd lmi(2 * n, 2 * n);
  lmi << S, Y.transpose(), Y, c.Gamma_inv;
  c.lmi_min_eigenvalue = SymmetricEigen(lmi, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  c.L_eigenvalue_min = 1e300;
  c.L_eigenvalue_max = 0.0;
  for (const Eigen::MatrixXd& M : f.M) {
    const Eigen::VectorXcd eig = Eigenvalues(Y * M.inverse());
    for (int i = 0; i < n; ++i) {
      c.L_eigenvalue_min = std::min(c.L_eigenvalue_min, eig(i).real());
      c.L_eigenvalue_max = std::max(c.L_eigenvalue_max, eig(i).real());
    }
  }
  const SingularValueDecomposition svd = Svd(c.X);
  const double cond_x = svd.singularValues()(0) / svd.singularValues()(n - 1);
  const double m_star_max = SymmetricEigen(f.M_star, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  c.ultimate_bound_per_kappa = std::sqrt(m_star_max / f.m_min) * cond_x / c.alpha;
  c.solver = {"sampled test gains (tests/observer/ndo_test_support.cc), not certified", "n/a", 0, 0.0};
  return c;
}

}  // namespace

Certificate SampledCertificate(const RobotModel& model, double omega_max, double rate_hz) {
  const SampledFigures f = Sample(model);
  double worst = 0.0;  // max over the grid of lambda_max(M_c M(q)^-1)
  for (const Eigen::MatrixXd& M : f.M) {
    worst =
        std::max(worst, GeneralizedSymmetricEigen(f.M_c, M, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
  }
  return Build(model, f, (omega_max / worst) * f.M_c, omega_max, rate_hz);
}

CertifiedGains SampledGains(const RobotModel& model, double omega_max, double rate_hz) {
  return NdoTestAccess::Gains(model, SampledCertificate(model, omega_max, rate_hz));
}

Certificate CertificateWithY(const RobotModel& model, const Eigen::MatrixXd& Y, double omega_max,
                             double rate_hz) {
  return Build(model, Sample(model), Y, omega_max, rate_hz);
}

}  // namespace wg2::testing
