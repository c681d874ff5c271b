#include "tests/design/csdp_oracle.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "observer/math/dense_eigen.h"

namespace wg2::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDimacsAccepted = 1e-8;

// Y = sum over i >= j of y_ij E_ij (+ E_ji): the unknown's basis matrix.
Eigen::MatrixXd Basis(int n, int i, int j) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  S(i, j) = 1.0;
  S(j, i) = 1.0;
  return S;
}

Eigen::MatrixXd Weighted(const Eigen::MatrixXd& M, const Eigen::VectorXd& omega) {
  Eigen::MatrixXd out = M;
  for (int i = 0; i < M.rows(); ++i) {
    for (int j = 0; j < M.cols(); ++j) out(i, j) *= std::sqrt(omega(i) * omega(j));
  }
  return out;
}

// Adds the rate block and the cap blocks. Unknowns: the entries of Y in the order (0,0), (1,0),
// (1,1), (2,0), ... (index p = n(n+1)/2 is alpha for the rate block), `unknowns` in all.
void AddRateAndCaps(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                    const std::vector<Eigen::MatrixXd>& M_samples, int unknowns, bool with_rate,
                    SdpaProblem* problem) {
  const int n = static_cast<int>(M_star.rows());
  const int p = n * (n + 1) / 2;
  auto zero = [&](int size) { return std::vector<Eigen::MatrixXd>(unknowns, Eigen::MatrixXd::Zero(size, size)); };
  if (with_rate) {
    std::vector<Eigen::MatrixXd> A = zero(n);
    int k = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) A[k++] = 2.0 * Basis(n, i, j);
    }
    A[p] = -2.0 * M_star;
    problem->A.push_back(A);
    problem->C.push_back(zeta * Eigen::MatrixXd::Identity(n, n));
  }
  for (const Eigen::MatrixXd& M : M_samples) {
    std::vector<Eigen::MatrixXd> A = zero(n);
    int k = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) A[k++] = -Basis(n, i, j);
    }
    problem->A.push_back(A);
    problem->C.push_back(-Weighted(M, omega));
  }
}

}  // namespace

std::string ScratchPrefix(const std::string& name) {
  // One directory per process and name: ctest runs tests in parallel, and csdp reads param.csdp
  // from its working directory.
  const std::string dir =
      ::testing::TempDir() + "wg2_csdp_" + name + "_" + std::to_string(::getpid()) + "/";
  ::mkdir(dir.c_str(), 0700);
  return dir + "problem";
}

CsdpResult SolveWithCsdp(const SdpaProblem& problem, const std::string& prefix) {
  CsdpResult result;
  const std::string input = prefix + ".dat-s", output = prefix + ".sol", log = prefix + ".log";
  {
    std::ofstream f(input);
    f << std::setprecision(17);
    f << problem.a.size() << "\n" << problem.C.size() << "\n";
    for (const Eigen::MatrixXd& C : problem.C) f << C.rows() << " ";
    f << "\n";
    for (double v : problem.a) f << v << " ";
    f << "\n";
    auto write = [&](int matrix, int block, const Eigen::MatrixXd& m) {
      for (int i = 0; i < m.rows(); ++i) {
        for (int j = i; j < m.cols(); ++j) {
          if (m(i, j) != 0.0) f << matrix << " " << block + 1 << " " << i + 1 << " " << j + 1 << " " << m(i, j) << "\n";
        }
      }
    };
    for (std::size_t b = 0; b < problem.C.size(); ++b) {
      write(0, static_cast<int>(b), problem.C[b]);
      for (std::size_t i = 0; i < problem.a.size(); ++i) write(static_cast<int>(i) + 1, static_cast<int>(b), problem.A[b][i]);
    }
  }
  // csdp reads param.csdp from its working directory: the defaults perturb the objective
  // (perturbobj 1) and stop at a relative gap of 1e-8 in a way that left 1e-6..1e-5 between its
  // primal and dual objectives on these problems; the oracle must be tighter than the 1e-6 test.
  const std::string dir = input.substr(0, input.find_last_of('/') + 1);
  {
    std::ofstream params(dir + "param.csdp");
    params << "axtol=1.0e-10\natytol=1.0e-10\nobjtol=1.0e-10\npinftol=1.0e8\ndinftol=1.0e8\n"
              "maxiter=200\nminstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\n"
              "usexzgap=1\ntweakgap=0\naffine=0\nprintlevel=1\nperturbobj=0\nfastmode=0\n";
  }
  const std::string command = "cd '" + dir + "' && " + std::string(WG2_CSDP_EXE) + " " + input +
                              " " + output + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  {
    std::ifstream f(log);
    std::stringstream s;
    s << f.rdbuf();
    result.log = s.str();
  }
  // Exit 0: success. Exit 3, "partial success", happens at these tight tolerances when csdp stops
  // at the edge of feasibility; accepted only if every DIMACS error measure is below 1e-8.
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 3) {
    const std::size_t at = result.log.find("DIMACS error measures:");
    if (at == std::string::npos) return result;
    std::istringstream errors(result.log.substr(at + 22));
    for (int i = 0; i < 6; ++i) {
      double e = 1.0;
      if (!(errors >> e) || std::fabs(e) > kDimacsAccepted) return result;
    }
  } else if (code != 0) {
    return result;
  }
  std::ifstream f(output);
  result.y.resize(problem.a.size());
  for (std::size_t i = 0; i < problem.a.size(); ++i) {
    if (!(f >> result.y(i))) return result;
  }
  result.objective = 0.0;
  for (std::size_t i = 0; i < problem.a.size(); ++i) result.objective += problem.a[i] * result.y(i);
  result.ok = true;
  return result;
}

static double CsdpStage1AlphaUnscaled(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix) {
  const int n = static_cast<int>(M_star.rows());
  const int p = n * (n + 1) / 2;
  SdpaProblem problem;
  problem.a.assign(p + 1, 0.0);
  problem.a[p] = -1.0;  // minimize -alpha
  AddRateAndCaps(zeta, M_star, omega, M_samples, p + 1, true, &problem);
  const CsdpResult r = SolveWithCsdp(problem, prefix);
  return r.ok ? -r.objective : kNaN;
}

static double CsdpStage2TraceUnscaled(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, double alpha_floor,
                       const std::string& prefix) {
  const int n = static_cast<int>(M_star.rows());
  const int p = n * (n + 1) / 2;
  const Eigen::MatrixXd M_inv = M_star.inverse();
  SdpaProblem problem;
  problem.a.assign(p + 1, 0.0);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) problem.a[k++] = -(M_inv * Basis(n, i, j)).trace();
  }
  AddRateAndCaps(zeta, M_star, omega, M_samples, p + 1, true, &problem);
  std::vector<Eigen::MatrixXd> A(p + 1, Eigen::MatrixXd::Zero(1, 1));
  A[p](0, 0) = 1.0;  // alpha - alpha_floor >= 0
  problem.A.push_back(A);
  problem.C.push_back(Eigen::MatrixXd::Constant(1, 1, alpha_floor));
  const CsdpResult r = SolveWithCsdp(problem, prefix);
  return r.ok ? -r.objective : kNaN;
}

static double CsdpPaperMarginUnscaled(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix) {
  const int n = static_cast<int>(M_star.rows());
  const int p = n * (n + 1) / 2;
  const int unknowns = 2 * p + 1;  // Y, G = Gamma^-1, t
  SdpaProblem problem;
  problem.a.assign(unknowns, 0.0);
  problem.a[2 * p] = -1.0;
  std::vector<Eigen::MatrixXd> A(unknowns, Eigen::MatrixXd::Zero(2 * n, 2 * n));
  int k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j, ++k) {
      const Eigen::MatrixXd S = Basis(n, i, j);
      A[k].topLeftCorner(n, n) = 2.0 * S;
      A[k].topRightCorner(n, n) = S;
      A[k].bottomLeftCorner(n, n) = S;
      A[p + k].bottomRightCorner(n, n) = S;
    }
  }
  A[2 * p] = -Eigen::MatrixXd::Identity(2 * n, 2 * n);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  C.topLeftCorner(n, n) = zeta * Eigen::MatrixXd::Identity(n, n);
  problem.A.push_back(A);
  problem.C.push_back(C);
  AddRateAndCaps(zeta, M_star, omega, M_samples, unknowns, false, &problem);
  std::vector<Eigen::MatrixXd> B(unknowns, Eigen::MatrixXd::Zero(n, n));
  k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j, ++k) B[p + k] = -Basis(n, i, j);
  }
  problem.A.push_back(B);
  problem.C.push_back(-Weighted(M_star, omega));
  const CsdpResult r = SolveWithCsdp(problem, prefix);
  return r.ok ? -r.objective : kNaN;
}

// The problems are solved in units where omega_max lambda_max(M_*) = 1 (csdp is not scale
// invariant): Y, zeta, M and Gamma^-1 divided by s; alpha and tr(M_*^-1 Y) are unchanged by it,
// and the margin t scales with s.
namespace {
double ScaleOf(const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega) {
  SymmetricEigenSolver eig = SymmetricEigen(M_star, Eigen::EigenvaluesOnly);
  return omega.maxCoeff() * eig.eigenvalues().maxCoeff();
}
std::vector<Eigen::MatrixXd> Divided(const std::vector<Eigen::MatrixXd>& m, double s) {
  std::vector<Eigen::MatrixXd> out;
  for (const Eigen::MatrixXd& x : m) out.push_back(x / s);
  return out;
}
}  // namespace

double CsdpStage1Alpha(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix) {
  const double s = ScaleOf(M_star, omega);
  return CsdpStage1AlphaUnscaled(zeta / s, M_star / s, omega, Divided(M_samples, s), prefix);
}

double CsdpStage2Trace(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, double alpha_floor,
                       const std::string& prefix) {
  const double s = ScaleOf(M_star, omega);
  return CsdpStage2TraceUnscaled(zeta / s, M_star / s, omega, Divided(M_samples, s), alpha_floor,
                                 prefix);
}

double CsdpPaperMargin(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix) {
  const double s = ScaleOf(M_star, omega);
  return s * CsdpPaperMarginUnscaled(zeta / s, M_star / s, omega, Divided(M_samples, s), prefix);
}

}  // namespace wg2::testing
