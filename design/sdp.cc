#include "design/sdp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpoptConfig.h>

#include "observer/math/dense_eigen.h"

namespace wg2 {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInfinity = 1e19;  // Ipopt's default nlp_upper_bound_inf
// The limited-memory solve stops once the objective has moved by at most kStallObjective (relative,
// to 1) over kStallIterations iterations at a point whose factor equations hold to
// kStallInfeasibility: its dual convergence is slow, and the design proves its own margins anyway.
constexpr int kStallIterations = 10;
constexpr double kStallObjective = 1e-9;
constexpr double kStallInfeasibility = 1e-6;

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}


// The NLP of the header comment. Variables: x, then per block its factor (m(m+1)/2 entries, or
// one slack for m = 1). Constraints: per block, (F_b(x) - L L^T)_ij = 0 for i >= j.
class LmiNlp : public Ipopt::TNLP {
 public:
  // stop_when_stalled: end the solve (User_Requested_Stop) once the objective has stalled at a
  // feasible point (Stalled()).
  LmiNlp(const Sdp& sdp, const IpoptOptions& options, bool stop_when_stalled)
      : sdp_(sdp),
        options_(options),
        stop_when_stalled_(stop_when_stalled),
        start_(std::chrono::steady_clock::now()),
        last_progress_(start_) {
    int var = sdp.num_vars();
    int con = 0;
    for (const LmiBlock& block : sdp.blocks) {
      const int m = block.size();
      var_offset_.push_back(var);
      con_offset_.push_back(con);
      var += m == 1 ? 1 : m * (m + 1) / 2;
      con += m * (m + 1) / 2;
      // Linear coefficients of each lower-triangle entry.
      std::vector<std::vector<std::pair<int, double>>> entries(m * (m + 1) / 2);
      for (const auto& [v, Fv] : block.F) {
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j <= i; ++j) {
            if (Fv(i, j) != 0.0) entries[PackedLowerIndex(i, j)].push_back({v, Fv(i, j)});
          }
        }
      }
      linear_.push_back(std::move(entries));
    }
    num_vars_ = var;
    num_cons_ = con;
    // Jacobian and Hessian structure.
    for (std::size_t b = 0; b < sdp.blocks.size(); ++b) {
      const int m = sdp.blocks[b].size();
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j <= i; ++j) {
          const int row = con_offset_[b] + PackedLowerIndex(i, j);
          for (const auto& [v, coefficient] : linear_[b][PackedLowerIndex(i, j)]) {
            jac_.push_back({row, v, JacKind::kLinear, 0, coefficient});
          }
          if (m == 1) {
            jac_.push_back({row, var_offset_[b], JacKind::kSlack, 0, 0.0});
            continue;
          }
          for (int k = 0; k <= j; ++k) {
            if (i == j) {
              jac_.push_back({row, L(b, i, k), JacKind::kDiagonal, L(b, i, k), 0.0});
              hess_.push_back({L(b, i, k), L(b, i, k), row, 2.0});
            } else {
              jac_.push_back({row, L(b, i, k), JacKind::kOther, L(b, j, k), 0.0});
              jac_.push_back({row, L(b, j, k), JacKind::kOther, L(b, i, k), 0.0});
              hess_.push_back({L(b, i, k), L(b, j, k), row, 1.0});
            }
          }
        }
      }
    }
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = num_vars_;
    m = num_cons_;
    nnz_jac_g = static_cast<Index>(jac_.size());
    nnz_h_lag = static_cast<Index>(hess_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kIpoptInfinity;
      x_u[i] = kIpoptInfinity;
    }
    for (std::size_t b = 0; b < sdp_.blocks.size(); ++b) {
      const int size = sdp_.blocks[b].size();
      if (size == 1) {
        x_l[var_offset_[b]] = 0.0;
      } else {
        for (int i = 0; i < size; ++i) x_l[L(b, i, i)] = 0.0;
      }
    }
    for (Index j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::fill(x, x + n, 0.0);
    Eigen::VectorXd x0 = sdp_.x0.size() == sdp_.num_vars()
                             ? sdp_.x0
                             : Eigen::VectorXd(Eigen::VectorXd::Zero(sdp_.num_vars()));
    for (int i = 0; i < sdp_.num_vars(); ++i) x[i] = x0(i);
    for (std::size_t b = 0; b < sdp_.blocks.size(); ++b) {
      Eigen::MatrixXd F = sdp_.blocks[b].Evaluate(x0);
      const int size = sdp_.blocks[b].size();
      const double scale = std::max(1e-12, F.cwiseAbs().maxCoeff());
      if (size == 1) {
        x[var_offset_[b]] = std::max(F(0, 0), 1e-3 * scale);
        continue;
      }
      // Cholesky of F (shifted into the interior when it is not positive definite).
      SymmetricEigenSolver eig = SymmetricEigen(F, Eigen::EigenvaluesOnly);
      const double lmin = eig.eigenvalues()(0);
      if (lmin < 1e-6 * scale) F += (1e-3 * scale - lmin) * Eigen::MatrixXd::Identity(size, size);
      Eigen::LLT<Eigen::MatrixXd> llt(F);
      const Eigen::MatrixXd Lf = llt.matrixL();
      for (int i = 0; i < size; ++i) {
        for (int k = 0; k <= i; ++k) x[L(b, i, k)] = Lf(i, k);
      }
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    obj_value = 0.0;
    for (int i = 0; i < sdp_.num_vars(); ++i) obj_value += sdp_.c(i) * x[i];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad_f) override {
    std::fill(grad_f, grad_f + n, 0.0);
    for (int i = 0; i < sdp_.num_vars(); ++i) grad_f[i] = sdp_.c(i);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (std::size_t b = 0; b < sdp_.blocks.size(); ++b) {
      const LmiBlock& block = sdp_.blocks[b];
      const int size = block.size();
      for (int i = 0; i < size; ++i) {
        for (int j = 0; j <= i; ++j) {
          double v = block.F0(i, j);
          for (const auto& [var, coefficient] : linear_[b][PackedLowerIndex(i, j)]) v += coefficient * x[var];
          if (size == 1) {
            v -= x[var_offset_[b]];
          } else {
            for (int k = 0; k <= j; ++k) v -= x[L(b, i, k)] * x[L(b, j, k)];
          }
          g[con_offset_[b] + PackedLowerIndex(i, j)] = v;
        }
      }
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      WriteStructure(jac_, iRow, jCol);
      return true;
    }
    for (std::size_t e = 0; e < jac_.size(); ++e) {
      const JacEntry& entry = jac_[e];
      switch (entry.kind) {
        case JacKind::kLinear: values[e] = entry.coefficient; break;
        case JacKind::kSlack: values[e] = -1.0; break;
        case JacKind::kDiagonal: values[e] = -2.0 * x[entry.partner]; break;
        case JacKind::kOther: values[e] = -x[entry.partner]; break;
      }
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* iRow, Index* jCol, Number* values) override {
    (void)obj_factor;  // the objective is linear
    if (values == nullptr) {
      WriteStructure(hess_, iRow, jCol);
      return true;
    }
    for (std::size_t e = 0; e < hess_.size(); ++e) {
      values[e] = -hess_[e].factor * lambda[hess_[e].constraint];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.resize(sdp_.num_vars());
    for (int i = 0; i < sdp_.num_vars(); ++i) x_(i) = x[i];
    objective_ = obj_value;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number,
                             Number, Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    objectives_.push_back(obj_value);
    // Not in the restoration phase: there Ipopt would return the iterate from before it.
    if (stop_when_stalled_ && mode == Ipopt::RegularMode && inf_pr <= kStallInfeasibility &&
        static_cast<int>(objectives_.size()) > kStallIterations) {
      const auto last = objectives_.end() - kStallIterations;
      const auto [lo, hi] = std::minmax_element(last, objectives_.end());
      if (*hi - *lo <= kStallObjective * std::max(1.0, std::fabs(obj_value))) {
        stalled_ = true;
        return false;
      }
    }
    if (!options_.on_progress) return true;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() < options_.progress_interval_seconds) {
      return true;
    }
    last_progress_ = now;
    options_.on_progress(SdpIteration{options_.label, static_cast<int>(iter), obj_value, inf_pr,
                                      std::chrono::duration<double>(now - start_).count()});
    return true;
  }

  const Eigen::VectorXd& x() const { return x_; }
  bool stalled() const { return stalled_; }
  double objective() const { return objective_; }

 private:
  enum class JacKind { kLinear, kSlack, kDiagonal, kOther };
  struct JacEntry {
    int row, col;
    JacKind kind;
    int partner;         // the factor entry the derivative equals (kDiagonal, kOther)
    double coefficient;  // kLinear
  };
  struct HessEntry {
    int row, col;     // row >= col (lower triangle)
    int constraint;
    double factor;    // d^2 (L L^T)_ij
  };

  int L(std::size_t b, int i, int k) const { return var_offset_[b] + PackedLowerIndex(i, k); }

  // Ipopt's structure request (values == nullptr): the row and column of every nonzero, in order.
  template <typename Entry>
  static void WriteStructure(const std::vector<Entry>& entries, Index* iRow, Index* jCol) {
    for (std::size_t e = 0; e < entries.size(); ++e) {
      iRow[e] = entries[e].row;
      jCol[e] = entries[e].col;
    }
  }

  const Sdp& sdp_;
  const IpoptOptions& options_;
  bool stop_when_stalled_;
  bool stalled_ = false;
  std::vector<double> objectives_;
  std::chrono::steady_clock::time_point start_, last_progress_;
  std::vector<int> var_offset_, con_offset_;
  std::vector<std::vector<std::vector<std::pair<int, double>>>> linear_;
  std::vector<JacEntry> jac_;
  std::vector<HessEntry> hess_;
  int num_vars_ = 0, num_cons_ = 0;
  Eigen::VectorXd x_;
  double objective_ = 0.0;
};

}  // namespace

Eigen::MatrixXd LmiBlock::Evaluate(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd out = F0;
  for (const auto& [v, Fv] : F) out += x(v) * Fv;
  return out;
}

std::string IpoptVersionString() { return std::string("ipopt ") + IPOPT_VERSION + " (mumps)"; }

namespace {

// One Ipopt solve of the NLP, with the exact Hessian of the factor equations or a limited-memory
// (L-BFGS) one that stops once the objective stalls at a feasible point; `seconds` bounds its CPU time.
SdpSolution SolveOnce(const Sdp& sdp, const IpoptOptions& options, bool limited_memory, double seconds) {
  SdpSolution solution;
  // No console journal unless asked: Ipopt 3.11 prints its banner on any console output.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/options.print_level > 0);
  Ipopt::OptionsList& o = *app->Options();
  bool set = o.SetStringValue("option_file_name", "");
  set = set && o.SetIntegerValue("print_level", options.print_level);
  set = set && o.SetNumericValue("tol", options.tol);
  set = set && o.SetNumericValue("acceptable_tol", std::max(1e3 * options.tol, 1e-8));
  set = set && o.SetIntegerValue("max_iter", options.max_iter);
  set = set && o.SetNumericValue("max_cpu_time", seconds);
  set = set && o.SetNumericValue("bound_relax_factor", 0.0);
  set = set && o.SetStringValue("hessian_approximation", limited_memory ? "limited-memory" : "exact");
  set = set && o.SetStringValue("linear_solver", "mumps");
  set = set && o.SetStringValue("mu_strategy", "adaptive");
  if (!set) {
    solution.status = "Invalid_Option";
    return solution;
  }
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status != Ipopt::Solve_Succeeded) {
    solution.status = StatusName(status);
    return solution;
  }
  Ipopt::SmartPtr<LmiNlp> nlp = new LmiNlp(sdp, options, /*stop_when_stalled=*/limited_memory);
  status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
  solution.status = nlp->stalled() ? "Objective_Stalled" : StatusName(status);
  solution.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level ||
                (nlp->stalled() && status == Ipopt::User_Requested_Stop);
  // Statistics() is null when the solve aborts before the first iteration.
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) solution.iterations = stats->IterationCount();
  solution.x = nlp->x();
  return solution;
}

// The exact-Hessian solve ended in trouble that another Hessian may get past (not an infeasible
// problem, nor a bad definition).
bool WorthALimitedMemorySolve(const std::string& status) {
  return status == "Maximum_CpuTime_Exceeded" || status == "Maximum_Iterations_Exceeded" ||
         status == "Restoration_Failed" || status == "Error_In_Step_Computation" ||
         status == "Search_Direction_Becomes_Too_Small" || status == "Insufficient_Memory";
}

}  // namespace

SdpSolution SolveSdpWithIpopt(const Sdp& sdp, const IpoptOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const double exact_seconds = std::min(options.max_seconds, options.exact_hessian_seconds);
  SdpSolution solution = SolveOnce(sdp, options, /*limited_memory=*/false, exact_seconds);
  const double left =
      options.max_seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!solution.ok && WorthALimitedMemorySolve(solution.status) && left > 0.0) {
    IpoptOptions second = options;
    second.label = options.label.empty() ? "limited-memory Hessian" : options.label + ", limited-memory Hessian";
    const std::string first_status = solution.status;
    const int first_iterations = solution.iterations;
    solution = SolveOnce(sdp, second, /*limited_memory=*/true, left);
    solution.status += " (limited-memory Hessian, after " + first_status + " with the exact one)";
    solution.iterations += first_iterations;
  }
  if (solution.x.size() == sdp.num_vars()) {
    solution.objective = sdp.c.dot(solution.x);
    double lmin = std::numeric_limits<double>::infinity();
    for (const LmiBlock& block : sdp.blocks) {
      const Eigen::MatrixXd F = block.Evaluate(solution.x);
      SymmetricEigenSolver eig = SymmetricEigen(F, Eigen::EigenvaluesOnly);
      lmin = std::min(lmin, eig.eigenvalues()(0));
    }
    solution.min_block_eigenvalue = lmin;
  } else {
    solution.ok = false;
  }
  solution.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return solution;
}

}  // namespace wg2
