// The gain-design SDPs of docs/design.md written directly as SDPA sparse files and solved by csdp
// (Debian coinor-csdp, an independent primal-dual interior-point SDP solver): the oracle the Ipopt
// formulation of design/sdp.cc is tested against. Nothing here uses design/'s SDP code.
//
// SDPA/CSDP dual form: minimize a^T y subject to sum_i y_i A_i - C >= 0 (block diagonal). The
// unknowns y are the lower-triangle entries of Y (and of Gamma^-1) and alpha or t, in SI units.
#ifndef WG2_TESTS_DESIGN_CSDP_ORACLE_H_
#define WG2_TESTS_DESIGN_CSDP_ORACLE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace wg2::testing {

struct SdpaProblem {
  std::vector<double> a;                    // objective, one entry per unknown
  std::vector<Eigen::MatrixXd> C;           // per block
  std::vector<std::vector<Eigen::MatrixXd>> A;  // A[block][unknown], symmetric
};

struct CsdpResult {
  bool ok = false;
  double objective = 0.0;  // a^T y
  Eigen::VectorXd y;
  std::string log;
};

// Writes `problem` to <prefix>.dat-s, runs csdp, reads <prefix>.sol.
CsdpResult SolveWithCsdp(const SdpaProblem& problem, const std::string& prefix);

// Stage 1: maximize alpha s.t. 2Y - zeta I - 2 alpha M_* >= 0, W M_s W - Y >= 0 for every sample.
// Returns alpha* (NaN if csdp failed).
double CsdpStage1Alpha(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix);
// Stage 2: maximize tr(M_*^-1 Y) s.t. the same and alpha >= alpha_floor. Returns the trace.
double CsdpStage2Trace(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, double alpha_floor,
                       const std::string& prefix);
// Paper objective: maximize t s.t. [[2Y - zeta I, Y], [Y, G]] - t I >= 0, the caps, G <= W M_* W.
double CsdpPaperMargin(double zeta, const Eigen::MatrixXd& M_star, const Eigen::VectorXd& omega,
                       const std::vector<Eigen::MatrixXd>& M_samples, const std::string& prefix);

// A scratch file prefix in the test's temporary directory.
std::string ScratchPrefix(const std::string& name);

}  // namespace wg2::testing

#endif  // WG2_TESTS_DESIGN_CSDP_ORACLE_H_
