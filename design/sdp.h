// A small semidefinite program in LMI form, and its solution through Ipopt as a smooth NLP.
//
//   minimize c^T x   subject to   F_b(x) = F_b0 + sum_i x_i F_bi  >= 0   (b = 1..B)
//
// with symmetric blocks F_b of size m_b. Ipopt (an NLP solver) sees each block as an equality with
// a Cholesky-type factor, F_b(x) = L_b L_b^T, L_b lower triangular with a non-negative diagonal
// (variables x and the entries of every L_b; the equations are the lower triangle of each block).
// Every positive semidefinite matrix has such a factor and every L L^T is positive semidefinite, so
// the feasible set in x is exactly that of the SDP: the formulation is exact, smooth (quadratic), and
// its first and second derivatives are exact and simple:
//   d (L L^T)_ij / d L_ik = L_jk,  d (L L^T)_ij / d L_jk = L_ik (k <= j <= i; 2 L_ik when i = j),
//   the Hessian of (L L^T)_ij couples L_ik with L_jk (value 1; 2 on the diagonal when i = j).
// A 1 x 1 block is written F_b(x) = s_b with a slack s_b >= 0 instead (linear).
// Ipopt 3.11 options: option_file_name "" (an ipopt.opt in the user's directory is not read),
// bound_relax_factor 0 (the factor's diagonal bound and slacks hold exactly), exact Hessian, MUMPS.
// The exact Hessian converges in few iterations when it converges (WG2's SDPs: milliseconds; the
// PUMA 560's first direct-form SDP, 165 blocks: 1.6 s), but on degenerate many-block SDPs (several
// blocks singular at the optimum) its inertia corrections can take seconds per iteration for
// minutes. A solve it does not finish within exact_hessian_seconds (or ends in a step failure) is
// made again with a limited-memory (L-BFGS) Hessian, positive definite, so one factorization per
// iteration; its dual convergence is slow, so it stops once the objective stalls at a point that is
// feasible to 1e-6 in the scaled problem's constraint violation (status "Objective_Stalled"; a point
// near the optimum, not a proof of optimality): the design backs off and proves its own margins.
#ifndef WG2_DESIGN_SDP_H_
#define WG2_DESIGN_SDP_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace wg2 {

// Index of the entry (i, k), k <= i, of a symmetric or lower-triangular matrix stored row by row as
// its lower triangle (a factor L of an SDP block, the entries of Y).
inline int PackedLowerIndex(int i, int k) { return i * (i + 1) / 2 + k; }

struct LmiBlock {
  std::string name;
  Eigen::MatrixXd F0;                               // symmetric, m x m
  std::vector<std::pair<int, Eigen::MatrixXd>> F;   // (variable index i, F_bi), symmetric
  int size() const { return static_cast<int>(F0.rows()); }
  // F0 + sum x_i F_bi.
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& x) const;
};

struct Sdp {
  Eigen::VectorXd c;             // objective (minimized), one entry per variable
  std::vector<LmiBlock> blocks;
  Eigen::VectorXd x0;            // starting point (need not be feasible)
  int num_vars() const { return static_cast<int>(c.size()); }
};

// Where a solve stands, for progress lines: Ipopt's iteration, its objective and constraint
// violation (the scaled problem's), and the seconds since the solve began.
struct SdpIteration {
  const std::string& label;
  int iteration;
  double objective;
  double infeasibility;
  double seconds;
};

struct IpoptOptions {
  double tol = 1e-10;
  int max_iter = 1000;
  int print_level = 0;  // > 0 prints Ipopt's iterations on stdout
  double max_seconds = 1e6;  // Ipopt's max_cpu_time [s]: a solve that takes longer stops, not ok
  double exact_hessian_seconds = 5.0;  // of max_seconds, the exact-Hessian attempt's (file comment)
  // Called after an iteration when progress_interval_seconds have passed since the solve began or
  // since the last call (a large SDP can take Ipopt tens of seconds), with `label`.
  std::function<void(const SdpIteration&)> on_progress;
  double progress_interval_seconds = 2.0;
  std::string label;
};

struct SdpSolution {
  bool ok = false;            // Solve_Succeeded, Solved_To_Acceptable_Level or Objective_Stalled
  // Ipopt's ApplicationReturnStatus, e.g. "Solve_Succeeded", or "Objective_Stalled"; a second,
  // limited-memory solve says so: "Objective_Stalled (limited-memory Hessian, after ...)".
  std::string status;
  int iterations = 0;
  double objective = 0.0;     // c^T x
  Eigen::VectorXd x;
  double seconds = 0.0;
  double min_block_eigenvalue = 0.0;  // min over blocks of lambda_min(F_b(x)) (double)
};

SdpSolution SolveSdpWithIpopt(const Sdp& sdp, const IpoptOptions& options = {});

// "ipopt 3.11.9 (mumps)".
std::string IpoptVersionString();

}  // namespace wg2

#endif  // WG2_DESIGN_SDP_H_
