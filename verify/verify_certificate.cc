// The hypotheses of verify_certificate.h, each proven or refuted from the model and the gains alone.
// Proof methods (verify/README.md has the long form):
//  - constant matrices (Y, X, Gamma, the LMI): rigorous eigenvalue bounds of verify/interval_linalg.h
//    (interval LDL^T with certainly positive pivots on the midpoint, Weyl's inequality for the rest);
//  - statements over the workspace: best-first interval branch and bound over the q-box
//    (verify/branch_and_bound.h) on enclosures of the templated dynamics (verify/workspace_tree.h),
//    at the velocity-box vertices;
//  - refutations: a concrete state found by sampling, confirmed by an interval Rayleigh quotient
//    evaluated at that state (so the counterexample is rigorous, not a floating-point accident).
#include "verify/verify_certificate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "observer/enum_names.h"
#include "observer/format.h"
#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"
#include "observer/math/constants.h"
#include "observer/math/dense_eigen.h"
#include "observer/math/interval_matrix.h"
#include "observer/ndo.h"
#include "observer/parallel_for.h"
#include "verify/branch_and_bound.h"
#include "verify/interval_linalg.h"
#include "verify/workspace_tree.h"

namespace wg2 {
namespace {

using verify::AffineMatrixFunction;
using verify::AffineObjective;
using verify::SearchOptions;
using verify::SearchResult;

// "To rounding": X Y = I within kInverseToleranceEps n cond(Y) eps (an inverse computed in double has
// a residual of a few n cond eps), Gamma symmetric within kSymmetryToleranceEps eps max|Gamma|, the
// stated lmi_min_eigenvalue within kLmiClaimToleranceEps n eps |LMI| of verify's bound.
constexpr double kInverseToleranceEps = 64.0;
constexpr double kSymmetryToleranceEps = 16.0;
constexpr double kLmiClaimToleranceEps = 64.0;
// Relative gaps the searches close for the reported figures (decisions are refined further on
// demand through the thresholds).
constexpr double kZetaGap = 1e-6;
constexpr double kFigureGap = 1e-4;
constexpr double kEq8Gap = 1e-3;
// std::exp / std::log are within 1 ulp in glibc; results are widened by this many ulps in the
// conservative direction where they feed a decision.
constexpr int kTranscendentalUlps = 4;

const char* const kTitleModel = "the certificate is for this model (SHA-256 of its canonical text)";
const char* const kTitleX = "hypothesis 1: X is invertible and X = Y^-1 to rounding";
const char* const kTitleGamma =
    "Gamma = Gamma^T > 0 and Gamma_inv = Gamma^-1 to rounding (the theorem's Gamma)";
const char* const kTitleZeta = "claim: zeta.upper >= sup |dM/dt|_2 over the workspace (>= zeta.lower)";
const char* const kTitleMass = "claim: M_star >= M(q) and lambda_min(M(q)) >= m_min > 0 on the q-box";
const char* const kTitleLmi =
    "the card's LMI [[Y + Y^T - zeta I, Y^T], [Y, Gamma_inv]] > 0 with verify's zeta";
const char* const kTitleDirect =
    "the direct form's Gamma: Gamma <= 2 alpha X^T M(q) X on the q-box (with claim alpha, eq 8)";
const char* const kTitleEq8 =
    "eq 8: X + X^T - X^T dM/dt X - Gamma >= 0 for every q in the q-box and dq in the velocity box";
const char* const kTitleBandwidth =
    "bandwidth: eig(Y M(q)^-1) in (0, omega_max] (W M W - Y >= 0) and in the stated L range";
const char* const kTitleAlpha =
    "claim alpha: V = e^T X^T M X e decays at least at 2 alpha (constant disturbance)";
const char* const kTitleBound = "claim: ultimate bound per unit kappa not below verify's";
const char* const kTitleDiscrete =
    "the backward-Euler observer at rate_hz contracts V_k and delivers alpha and omega_max within 5%";

std::string Vec(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << std::setprecision(9) << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << ")";
  return s.str();
}

std::string State(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  std::string s = "q = " + Vec(q);
  if (dq.size()) s += ", dq = " + Vec(dq);
  return s;
}

double Condition(const Eigen::MatrixXd& a) {
  const SingularValueDecomposition svd = Svd(a);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() == 0 || !(s(s.size() - 1) > 0.0)) return kInf;
  return s(0) / s(s.size() - 1);
}

double MaxAbs(const Eigen::MatrixXd& a) { return a.size() ? a.cwiseAbs().maxCoeff() : 0.0; }

HypothesisResult Make(const char* id, const char* title) {
  HypothesisResult h;
  h.id = id;
  h.title = title;
  return h;
}

void Prove(HypothesisResult* h, double margin, std::string reason) {
  h->status = HypothesisStatus::kProven;
  h->margin = margin;
  h->reason = std::move(reason);
}

void Refute(HypothesisResult* h, double violation, std::string reason,
            const Eigen::VectorXd& q = {}, const Eigen::VectorXd& dq = {}) {
  h->status = HypothesisStatus::kRefuted;
  h->margin = violation;
  h->reason = std::move(reason);
  h->counterexample_q = q;
  h->counterexample_dq = dq;
}

void Undecide(HypothesisResult* h, std::string reason) {
  h->status = HypothesisStatus::kUndecided;
  h->margin = 0.0;
  h->reason = std::move(reason);
}

std::string SearchNote(const SearchResult& r) {
  std::string s = std::to_string(r.cells) + " cells";
  if (r.budget_exhausted) s += ", time budget exhausted";
  if (r.tree_full) {
    s += ", the workspace tree is full (" + std::to_string(r.tree_cells) + " cells, about " +
         FormatNumber(verify::WorkspaceTree::kMaxCellBytes / (1024.0 * 1024 * 1024)) + " GiB of enclosures)";
  }
  if (r.at_floor || r.stagnated) s += ", gap at the enclosures' resolution";
  return s;
}

bool Incomplete(const SearchResult& r) { return r.budget_exhausted || r.tree_full || r.at_floor; }

[[noreturn]] void Bad(const std::string& field, const std::string& reason) {
  throw InputError("certificate", 0, field, reason);
}

void CheckVector(const std::vector<double>& v, int n, const std::string& field) {
  if (static_cast<int>(v.size()) != n) {
    Bad(field, "has " + std::to_string(v.size()) + " entries; the model has " + std::to_string(n) +
                   " joints");
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) Bad(field + "[" + std::to_string(i) + "]", "must be finite");
  }
}

void CheckMatrix(const Eigen::MatrixXd& m, int n, const std::string& field) {
  if (m.rows() != n || m.cols() != n) {
    Bad(field, "is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + "; the model has " +
                   std::to_string(n) + " joints");
  }
  if (!m.allFinite()) Bad(field, "must be finite");
}

void CheckNumber(double x, const std::string& field) {
  if (!std::isfinite(x)) Bad(field, "must be finite");
}

void ValidateInputs(const RobotModel& model, const Certificate& c) {
  const int n = model.dof();
  if (n < 1) throw InputError("model", 0, "joints", "the model has no joints");
  CheckVector(c.q_min, n, "workspace.q_min");
  CheckVector(c.q_max, n, "workspace.q_max");
  CheckVector(c.dq_max, n, "workspace.dq_max");
  for (int i = 0; i < n; ++i) {
    if (!(c.q_min[i] < c.q_max[i])) {
      Bad("workspace", "joint " + std::to_string(i + 1) + ": q_min must be below q_max");
    }
    if (!(c.dq_max[i] > 0.0)) Bad("workspace.dq_max[" + std::to_string(i) + "]", "must be positive");
  }
  CheckNumber(c.rate_hz, "rate_hz");
  if (!(c.rate_hz > 0.0)) Bad("rate_hz", "must be positive");
  CheckNumber(c.zeta_upper, "zeta.upper");
  CheckNumber(c.zeta_lower, "zeta.lower");
  CheckMatrix(c.M_star, n, "M_star");
  CheckNumber(c.m_min, "m_min");
  CheckVector(c.omega_max, n, "omega_max");
  for (double w : c.omega_max) {
    if (!(w > 0.0)) Bad("omega_max", "must be positive");
  }
  CheckNumber(c.alpha, "alpha");
  if (c.form != "card" && c.form != "direct") Bad("form", "must be 'card' or 'direct', got '" + c.form + "'");
  CheckMatrix(c.Y, n, "Y");
  CheckMatrix(c.X, n, "X");
  CheckMatrix(c.Gamma, n, "Gamma");
  CheckMatrix(c.Gamma_inv, n, "Gamma_inv");
  CheckNumber(c.lmi_min_eigenvalue, "lmi_min_eigenvalue");
  CheckNumber(c.L_eigenvalue_min, "L_eigenvalues.min");
  CheckNumber(c.L_eigenvalue_max, "L_eigenvalues.max");
  CheckNumber(c.ultimate_bound_per_kappa, "ultimate_bound_per_kappa");
}

IntervalMatrix Sym(const IntervalMatrix& a) { return SymmetricPart(a); }

// ---- the stages ----
// Each hypothesis is one stage: a function of the inputs (Context, fixed before the first stage
// runs), of the workspace tree it searches on, and of the results of the earlier stages it needs,
// which it receives as arguments. It returns its HypothesisResult with the figures it found in a
// result struct (XStage, ZetaStage, ...), which names its hypothesis (the report's id and title),
// and reads nothing else: Run (after the stages) calls them in report order and assembles the
// report, so the data flow between hypotheses is visible there.

// The inputs every stage may read.
struct Context {
  Context(const RobotModel& model, const Certificate& cert, const VerifyOptions& options)
      : model(model),
        cert(cert),
        options(options),
        n(model.dof()),
        start(std::chrono::steady_clock::now()),
        deadline(Deadline(start, options)),
        Y(cert.Y),
        Yi(ToInterval(cert.Y)),
        Ysum(Sym(Yi + IntervalMatrix(Yi.transpose()))),
        q_min(Eigen::Map<const Eigen::VectorXd>(cert.q_min.data(), n)),
        q_max(Eigen::Map<const Eigen::VectorXd>(cert.q_max.data(), n)),
        dq_max(Eigen::Map<const Eigen::VectorXd>(cert.dq_max.data(), n)) {}

  // Wall-clock time since the start of the verification [s].
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  const RobotModel& model;
  const Certificate& cert;
  const VerifyOptions options;
  const int n;
  // The searches stop at `deadline`, options.time_budget_seconds after `start` (0 s when the
  // budget is not a positive number).
  const std::chrono::steady_clock::time_point start, deadline;
  const Eigen::MatrixXd Y;  // the gain the observer runs
  const IntervalMatrix Yi, Ysum;   // Y and Sym(Y + Y^T) as intervals
  const Eigen::VectorXd q_min, q_max, dq_max;

 private:
  static std::chrono::steady_clock::time_point Deadline(std::chrono::steady_clock::time_point start,
                                                        const VerifyOptions& options) {
    using Clock = std::chrono::steady_clock;
    const double budget = std::isfinite(options.time_budget_seconds) && options.time_budget_seconds > 0
                              ? options.time_budget_seconds
                              : 0.0;
    // The clock counts nanoseconds in 64 bits: a budget beyond what is left of its range (about
    // 9.2e9 s) would wrap the deadline into the past and refute a valid certificate, so it means
    // "no deadline" instead (the 1 s margin covers the rounding of the conversions).
    const double left = std::chrono::duration<double>(Clock::time_point::max() - start).count();
    if (!(budget < left - 1.0)) return Clock::time_point::max();
    return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget));
  }
};

// The branch and bound of verify/branch_and_bound.h to the context's deadline. `tree` is the one
// workspace tree all searches share (workspace_tree.h: cells evaluated for one hypothesis are reused
// by the next), built once the constant hypotheses are done.
// `velocity_box` (default: the workspace's dq_max) bounds the velocities the objective is minimised over.
SearchResult Search(const Context& ctx, verify::WorkspaceTree* tree, const verify::Objective& objective,
                    std::vector<double> thresholds, double rel_gap, bool refine_refuted = false,
                    const Eigen::VectorXd* velocity_box = nullptr) {
  SearchOptions o;
  o.thresholds = std::move(thresholds);
  o.rel_gap = rel_gap;
  o.refine_refuted = refine_refuted;
  o.deadline = ctx.deadline;
  o.threads = ctx.options.threads;
  const double start = ctx.Seconds();
  SearchResult r = verify::Minimize(tree, objective, velocity_box ? *velocity_box : ctx.dq_max, o);
  if (ctx.options.progress) {
    std::cerr << "[wg2-verify]   search: min in [" << r.lower << ", " << r.upper << "], " << r.cells
              << " cells, " << std::setprecision(3) << ctx.Seconds() - start << std::defaultfloat
              << " s\n";
  }
  return r;
}

// Appends a stage's result to the report (with a progress line).
void Add(const Context& ctx, HypothesisResult h, VerifyReport* report) {
  if (ctx.options.progress) {
    std::cerr << "[wg2-verify] " << std::fixed << std::setprecision(3) << ctx.Seconds()
              << std::defaultfloat << " s  " << h.id << ": " << ToString(h.status) << "\n";
  }
  report->results.push_back(std::move(h));
}

// Rigorous upper bound of lambda_min of a symmetric enclosure (Rayleigh quotient of the double
// eigenvector of its midpoint).
double LambdaMinUpperBound(const IntervalMatrix& a) {
  const verify::EigenEstimate e = verify::GeneralizedLambdaMinEstimate(Midpoint(a), {});
  if (!e.ok) return kInf;
  return verify::RayleighQuotientUpperBound(a, IntervalIdentity(static_cast<int>(a.rows())),
                                            e.vector);
}

bool AllEqual(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return x == v[0]; });
}

// ---- model ----
HypothesisResult CheckModel(const Context& ctx) {
  HypothesisResult h = Make("model", kTitleModel);
  const std::string sha = ModelSha256(ctx.model);
  if (sha == ctx.cert.model_sha256) {
    Prove(&h, 1.0, "model '" + ctx.model.name + "' has SHA-256 " + sha + ", as the certificate states");
  } else {
    Refute(&h, -1.0,
           "the certificate was made for model '" + ctx.cert.model_name + "' with SHA-256 " +
               ctx.cert.model_sha256 + "; the model '" + ctx.model.name + "' given has SHA-256 " + sha +
               " (changed after design?)");
  }
  return h;
}

// ---- x_invertible ----
struct XStage {
  HypothesisResult hypothesis = Make("x_invertible", kTitleX);
  double sigma_min = 0.0;         // figures.sigma_min_X
  double inverse_residual = 0.0;  // figures.inverse_residual
};

XStage CheckX(const Context& ctx) {
  XStage s;
  HypothesisResult& h = s.hypothesis;
  const int n = ctx.n;
  const IntervalMatrix Xi = ToInterval(ctx.cert.X);
  const IntervalMatrix I = IntervalIdentity(n);
  const double lb = verify::LambdaMinLowerBound(IntervalMatrix(Xi.transpose() * Xi));
  const double sigma = lb > 0.0 ? SqrtDown(lb) : 0.0;
  const IntervalMatrix r1 = Xi * ctx.Yi - I, r2 = ctx.Yi * Xi - I;
  const double res_hi = std::max(MaxMagnitude(r1), MaxMagnitude(r2));
  const double res_lo = std::max(MaxMignitude(r1), MaxMignitude(r2));
  const double cond = Condition(ctx.cert.Y);
  const double tol = kInverseToleranceEps * n * kEps * (std::isfinite(cond) ? std::max(1.0, cond) : 1.0);
  s.sigma_min = sigma;
  s.inverse_residual = res_hi;
  const SingularValueDecomposition svd = Svd(ctx.cert.X);
  const double sigma_estimate = svd.singularValues()(n - 1);
  if (sigma > 0.0 && res_hi <= tol) {
    Prove(&h, sigma,
          "sigma_min(X) >= " + FormatNumber(sigma) + " (rigorous); max |XY - I|, |YX - I| <= " + FormatNumber(res_hi) +
              " <= " + FormatNumber(tol) + " (64 n cond(Y) eps)");
  } else if (res_lo > tol) {
    Refute(&h, -res_lo,
           "the certificate is inconsistent: X is not Y^-1, max |XY - I| >= " + FormatDistinct(res_lo, tol).a +
               " > " + FormatDistinct(res_lo, tol).b + " (sigma_min(X) ~ " + FormatNumber(sigma_estimate) +
               " in double); the other hypotheses are checked for the gain Y the observer runs");
  } else {
    Undecide(&h, "could not prove sigma_min(X) > 0 (estimate " + FormatNumber(sigma_estimate) +
                     ") with max |XY - I| <= " + FormatNumber(res_hi));
  }
  return s;
}

// ---- gamma ----
HypothesisResult CheckGamma(const Context& ctx) {
  HypothesisResult h = Make("gamma", kTitleGamma);
  const Eigen::MatrixXd& G = ctx.cert.Gamma;
  const Eigen::MatrixXd& Gi = ctx.cert.Gamma_inv;
  const double asym = std::max(MaxAbs(G - G.transpose()) / std::max(MaxAbs(G), 1e-300),
                               MaxAbs(Gi - Gi.transpose()) / std::max(MaxAbs(Gi), 1e-300));
  const double sym_tol = kSymmetryToleranceEps * kEps;
  const IntervalMatrix Gs = Sym(ToInterval(G)), Gis = Sym(ToInterval(Gi));
  const double lb = verify::LambdaMinLowerBound(Gs);
  const double lb_inv = verify::LambdaMinLowerBound(Gis);
  const IntervalMatrix I = IntervalIdentity(ctx.n);
  const IntervalMatrix r1 = ToInterval(G) * ToInterval(Gi) - I, r2 = ToInterval(Gi) * ToInterval(G) - I;
  const double res_hi = std::max(MaxMagnitude(r1), MaxMagnitude(r2));
  const double res_lo = std::max(MaxMignitude(r1), MaxMignitude(r2));
  const double cond = Condition(G);
  const double tol = kInverseToleranceEps * ctx.n * kEps * (std::isfinite(cond) ? std::max(1.0, cond) : 1.0);
  // Gamma not positive definite: a direction with u^T Gamma u <= 0, certainly.
  const verify::EigenEstimate e = verify::GeneralizedLambdaMinEstimate(Midpoint(Gs), {});
  const double rq = e.ok ? verify::RayleighQuotientUpperBound(Gs, I, e.vector) : kInf;
  if (asym <= sym_tol && lb > 0.0 && lb_inv > 0.0 && res_hi <= tol) {
    Prove(&h, lb,
          "lambda_min(Gamma) >= " + FormatNumber(lb) + ", lambda_min(Gamma_inv) >= " + FormatNumber(lb_inv) +
              "; max |Gamma Gamma_inv - I| <= " + FormatNumber(res_hi) + "; asymmetry " + FormatNumber(asym) +
              " relative");
  } else if (asym > sym_tol) {
    Refute(&h, -asym, "Gamma or Gamma_inv is not symmetric: relative asymmetry " + FormatNumber(asym));
  } else if (rq <= 0.0) {
    Refute(&h, rq, "Gamma is not positive definite: lambda_min(Gamma) <= " + FormatNumber(rq));
  } else if (res_lo > tol) {
    Refute(&h, -res_lo, "Gamma_inv is not Gamma^-1: max |Gamma Gamma_inv - I| >= " + FormatNumber(res_lo) +
                            " > " + FormatNumber(tol));
  } else {
    Undecide(&h, "could not prove Gamma and Gamma_inv positive definite and inverse to rounding");
  }
  return h;
}

// ---- zeta ----
// zeta_true = max over q and the velocity vertices of lambda_max(dM/dt): dM/dt(q, -v) = -dM/dt(q, v)
// makes that the 2-norm, and the 2-norm is convex in dq, so its maximum is at a vertex.
struct ZetaStage {
  HypothesisResult hypothesis = Make("zeta", kTitleZeta);
  // Verify's bracket of sup |dM/dt|_2 (report.zeta_upper, figures.zeta_lower), the lower end
  // attained at (state_q, state_dq) (figures.zeta_state_q/dq).
  double upper = kInf, lower = 0.0;
  Eigen::VectorXd state_q, state_dq;
};

// The largest zeta for which the LMI holds, in double (a goal for the zeta search only):
// by the Schur complement, lambda_min(Y + Y^T - Y^T Gamma_inv^-1 Y).
double LmiZetaEstimate(const Context& ctx) {
  const Eigen::MatrixXd& Y = ctx.Y;
  const Eigen::MatrixXd Gi = 0.5 * (ctx.cert.Gamma_inv + ctx.cert.Gamma_inv.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(Gi);
  if (llt.info() != Eigen::Success) return kInf;
  const Eigen::MatrixXd s = Y + Y.transpose() - Y.transpose() * llt.solve(Y);
  SymmetricEigenSolver solver = SymmetricEigen(0.5 * (s + s.transpose()));
  if (solver.info() != Eigen::Success) return kInf;
  return solver.eigenvalues()(0);
}

ZetaStage CheckZeta(const Context& ctx, verify::WorkspaceTree* tree) {
  ZetaStage s;
  HypothesisResult& h = s.hypothesis;
  AffineMatrixFunction minus_mdot;
  minus_mdot.mdot_coefficient = -1.0;
  const AffineObjective objective(minus_mdot, true);
  // zeta.lower is attained (an equality), so it is no search goal: it is only refuted when it
  // exceeds verify's upper bound.
  std::vector<double> thresholds = {-ctx.cert.zeta_upper};
  const double lmi_zeta = LmiZetaEstimate(ctx);
  if (std::isfinite(lmi_zeta)) thresholds.push_back(-lmi_zeta);
  // Refined even when the claim is refuted: zeta_upper feeds the LMI.
  const SearchResult r = Search(ctx, tree, objective, thresholds, kZetaGap, true);
  s.upper = std::max(0.0, -r.lower);
  s.lower = std::max(0.0, -r.upper);
  s.state_q = r.argmin_q;
  s.state_dq = r.argmin_dq;
  const std::string figures = "verify: sup |dM/dt|_2 in [" + FormatNumber(s.lower) + ", " + FormatNumber(s.upper) +
                              "] (the lower end attained at " + State(r.argmin_q, r.argmin_dq) +
                              "; " + SearchNote(r) + ")";
  const double zu = ctx.cert.zeta_upper, zl = ctx.cert.zeta_lower;
  if (s.lower > zu) {
    Refute(&h, zu - s.lower,
           "zeta.upper = " + FormatDistinct(zu, s.lower).a + " is below |dM/dt|_2 >= " + FormatDistinct(zu, s.lower).b +
               " at " +
               State(r.argmin_q, r.argmin_dq) + "; " + figures,
           r.argmin_q, r.argmin_dq);
  } else if (zl > s.upper || zl > zu) {
    Refute(&h, s.upper - zl,
           "zeta.lower = " + FormatDistinct(zl, s.upper).a + " exceeds the supremum (<= " + FormatDistinct(zl, s.upper).b +
               ") or zeta.upper: no state reaches it; " + figures);
  } else if (s.upper <= zu) {
    Prove(&h, zu - s.upper, "zeta.upper = " + FormatNumber(zu) + " >= " + FormatNumber(s.upper) + "; " + figures);
  } else {
    Undecide(&h, "zeta.upper = " + FormatNumber(zu) + " is inside verify's bracket; " + figures);
  }
  return s;
}

// ---- mass_bounds ----
struct MassStage {
  HypothesisResult hypothesis = Make("mass_bounds", kTitleMass);
  double m_lower = 0.0;       // figures.m_lower: inf_q lambda_min(M(q)) >= m_lower
  bool m_star_proven = false;  // M_star >= M(q) on the q-box (feeds alpha's LMI rate)
};

MassStage CheckMass(const Context& ctx, verify::WorkspaceTree* tree) {
  MassStage s;
  HypothesisResult& h = s.hypothesis;
  const Certificate& cert = ctx.cert;
  AffineMatrixFunction star_minus_m;
  star_minus_m.constant = Sym(ToInterval(cert.M_star));
  star_minus_m.mass_coefficient = -1.0;
  const SearchResult rs = Search(ctx, tree, AffineObjective(star_minus_m, true), {0.0}, kFigureGap);
  // M(q) = diag(armature) + a positive semidefinite sum over the links when every link's inertia is
  // (observer/robot_model.h), so lambda_min(M(q)) >= the least armature everywhere: a proof from the
  // model alone. When it covers m_min the search is not needed (interval bounds of M over a geared
  // 6-DOF arm's box are loose by orders of magnitude; the floor is within 0.4% on the PUMA 560).
  const double armature_floor = ArmatureLowerBound(ctx.model);
  const bool floor_covers = cert.m_min > 0.0 && armature_floor >= cert.m_min;
  SearchResult rm;
  std::string m_figures;
  if (floor_covers) {
    rm.lower = armature_floor;
    m_figures = "lambda_min(M(q)) >= " + FormatNumber(armature_floor) +
                ", the least armature (M = diag(armature) + the links' positive semidefinite terms)";
  } else {
    AffineMatrixFunction mass;
    mass.mass_coefficient = 1.0;
    rm = Search(ctx, tree, AffineObjective(mass, true), {cert.m_min}, kFigureGap);
    rm.lower = std::max(rm.lower, armature_floor);
    m_figures = "lambda_min(M(q)) in [" + FormatNumber(rm.lower) + ", " + FormatNumber(rm.upper) + "] (" +
                SearchNote(rm) + (armature_floor > 0.0 ? "; the least armature " + FormatNumber(armature_floor) : "") +
                ")";
  }
  s.m_lower = rm.lower;
  s.m_star_proven = rs.lower >= 0.0;
  const std::string figures =
      "lambda_min(M_star - M(q)) >= " + FormatNumber(rs.lower) + " (" + SearchNote(rs) + "); " + m_figures;
  const double m_margin = SubDown(rm.lower, cert.m_min);
  if (rs.upper < 0.0) {
    Refute(&h, rs.upper, "M_star >= M(q) fails at q = " + Vec(rs.argmin_q) +
                             ": lambda_min(M_star - M(q)) <= " + FormatNumber(rs.upper) + "; " + figures,
           rs.argmin_q);
  } else if (rm.upper < cert.m_min) {
    Refute(&h, rm.upper - cert.m_min,
           "m_min = " + FormatDistinct(cert.m_min, rm.upper).a + " exceeds lambda_min(M(q)) <= " +
               FormatDistinct(cert.m_min, rm.upper).b +
               " at q = " + Vec(rm.argmin_q) + "; " + figures,
           rm.argmin_q);
  } else if (!(cert.m_min > 0.0)) {
    Refute(&h, cert.m_min, "m_min = " + FormatNumber(cert.m_min) +
                               " must be positive (the ultimate bound divides by it); " + figures);
  } else if (s.m_star_proven && m_margin >= 0.0) {
    Prove(&h, std::min(rs.lower, m_margin),
          "M_star - M(q) >= " + FormatNumber(rs.lower) + " I and lambda_min(M(q)) - m_min >= " + FormatNumber(m_margin) +
              "; " + figures);
  } else {
    Undecide(&h, "the claims are within verify's brackets; " + figures);
  }
  return s;
}

// ---- lmi ----
struct LmiStage {
  HypothesisResult hypothesis = Make("lmi", kTitleLmi);
  double margin = 0.0;  // figures.lmi_margin (0 when no zeta was proven)
};

IntervalMatrix Lmi(const Context& ctx, const Interval& zeta) {
  const int n = ctx.n;
  IntervalMatrix lmi(2 * n, 2 * n);
  IntervalMatrix top = ctx.Ysum;
  for (int i = 0; i < n; ++i) top(i, i) -= zeta;
  lmi.topLeftCorner(n, n) = top;
  lmi.topRightCorner(n, n) = ctx.Yi.transpose();
  lmi.bottomLeftCorner(n, n) = ctx.Yi;
  lmi.bottomRightCorner(n, n) = Sym(ToInterval(ctx.cert.Gamma_inv));
  return Sym(lmi);
}

LmiStage CheckLmi(const Context& ctx, const ZetaStage& zeta) {
  LmiStage s;
  HypothesisResult& h = s.hypothesis;
  if (!std::isfinite(zeta.upper)) {
    Undecide(&h, "no bound of |dM/dt|_2 was proven");
    return s;
  }
  const Certificate& cert = ctx.cert;
  const double lb = verify::LambdaMinLowerBound(Lmi(ctx, Interval(zeta.upper)));
  const double ub_at_lower = LambdaMinUpperBound(Lmi(ctx, Interval(zeta.lower)));
  s.margin = lb;
  // The stated lmi_min_eigenvalue: a lower bound of lambda_min of the LMI at the certificate's zeta.
  const IntervalMatrix at_claim = Lmi(ctx, Interval(cert.zeta_upper));
  const double claim_lb = verify::LambdaMinLowerBound(at_claim);
  const double claim_ub = LambdaMinUpperBound(at_claim);
  const double claim_tol = kLmiClaimToleranceEps * 2 * ctx.n * kEps * MaxMagnitude(at_claim);
  const std::string figures = "lambda_min(LMI(zeta = " + FormatNumber(zeta.upper) + ")) >= " + FormatNumber(lb) +
                              "; stated lmi_min_eigenvalue " + FormatNumber(cert.lmi_min_eigenvalue) +
                              ", verify's at zeta.upper in [" + FormatNumber(claim_lb) + ", " + FormatNumber(claim_ub) + "]";
  if (ub_at_lower < 0.0) {
    Refute(&h, ub_at_lower,
           "the LMI fails for every zeta >= sup |dM/dt|_2 >= " + FormatNumber(zeta.lower) +
               ": lambda_min(LMI(" + FormatNumber(zeta.lower) + ")) <= " + FormatNumber(ub_at_lower) + "; " + figures);
  } else if (claim_ub < cert.lmi_min_eigenvalue - claim_tol) {
    Refute(&h, claim_ub - cert.lmi_min_eigenvalue,
           "lmi_min_eigenvalue = " + FormatNumber(cert.lmi_min_eigenvalue) +
               " exceeds the LMI's smallest eigenvalue at zeta.upper; " + figures);
  } else if (lb > 0.0 && cert.lmi_min_eigenvalue <= claim_lb + claim_tol) {
    Prove(&h, lb, figures + " (Schur complement: eq 8 holds with this zeta)");
  } else {
    Undecide(&h, "the LMI's margin is inside verify's bracket of zeta; " + figures);
  }
  return s;
}

// ---- direct ----
// A direct-form certificate (docs/design.md) states no card LMI: its argument for eq 8 is
// X^T (Y + Y^T - dM/dt) X >= 2 alpha X^T M(q) X >= Gamma, the first from claim alpha (hypothesis
// alpha), the second this hypothesis. By congruence with Y (X = Y^-1, hypothesis x_invertible)
// Gamma <= 2 alpha X^T M X is 2 alpha M(q) - Y^T Gamma Y >= 0, affine in M: proven over the q-box.
// It takes the place of hypothesis lmi in the report; eq 8 is proven directly all the same.
LmiStage CheckDirect(const Context& ctx, verify::WorkspaceTree* tree, const MassStage& mass) {
  LmiStage s;
  s.hypothesis = Make("direct", kTitleDirect);
  HypothesisResult& h = s.hypothesis;
  const Certificate& cert = ctx.cert;
  if (!(cert.alpha > 0.0)) {
    Refute(&h, cert.alpha, "alpha = " + FormatNumber(cert.alpha) + " is not positive: Gamma <= 2 alpha X^T M X "
                           "cannot hold for a positive definite Gamma");
    return s;
  }
  const IntervalMatrix YtGY = Sym(ctx.Yi.transpose().lazyProduct(ToInterval(cert.Gamma).lazyProduct(ctx.Yi)));
  // Weyl: lambda_min(2 alpha M(q) - Y^T Gamma Y) >= 2 alpha inf lambda_min(M) - lambda_max(Y^T Gamma Y),
  // with the proven lower bound of hypothesis mass_bounds. It decides the usual Gamma = 2 alpha X^T
  // M_lo X (M_lo a multiple of I below m_min) without a search over the q-box.
  const double weyl =
      (Interval(2.0 * cert.alpha) * Interval(mass.m_lower) - Interval(verify::LambdaMaxUpperBound(YtGY))).lower();
  if (weyl > 0.0) {
    Prove(&h, weyl, "lambda_min(2 alpha M(q) - Y^T Gamma Y) >= 2 alpha inf lambda_min(M) - lambda_max(Y^T Gamma Y) "
                    ">= " + FormatNumber(weyl) + " (Weyl, with inf lambda_min(M) >= " + FormatNumber(mass.m_lower) +
                    " of mass_bounds); with claim alpha this gives eq 8");
    s.margin = weyl;
    return s;
  }
  AffineMatrixFunction f;
  f.constant = -YtGY;
  f.mass_coefficient = 2.0 * cert.alpha;  // exact: a power-of-two multiple
  const SearchResult r = Search(ctx, tree, AffineObjective(f, true), {0.0}, kFigureGap);
  const std::string figures = "lambda_min(2 alpha M(q) - Y^T Gamma Y) in [" + FormatNumber(r.lower) + ", " +
                              FormatNumber(r.upper) + "] (" + SearchNote(r) + ")";
  if (r.upper < 0.0) {
    Refute(&h, r.upper, "at q = " + Vec(r.argmin_q) + " Gamma exceeds 2 alpha X^T M(q) X; " + figures,
           r.argmin_q);
  } else if (r.lower > 0.0) {
    Prove(&h, r.lower, figures + "; with claim alpha this gives eq 8");
  } else {
    Undecide(&h, "within verify's bracket; " + figures);
  }
  s.margin = r.lower;
  return s;
}

// ---- eq8 ----
// In the congruent form Y^T (eq 8) Y = Y + Y^T - dM/dt - Y^T Gamma Y >= 0 (Y invertible), which
// needs no inverse; lambda_min of eq 8 itself >= lambda_min(that) / sigma_max(Y)^2.
struct Eq8Stage {
  HypothesisResult hypothesis = Make("eq8", kTitleEq8);
  double margin = 0.0;  // figures.eq8_margin (0 unless proven)
};

// The smallest eigenvalue of eq 8 itself at the state (q, dq), in double with X = Y^-1.
double Eq8EigenvalueAt(const Context& ctx, const verify::WorkspaceTree& tree, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& dq) {
  const int n = ctx.n;
  const verify::MassValues mass = tree.EvaluatePoint(q);
  Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) mdot += dq(k) * mass.dM[k];
  const Eigen::MatrixXd X = ctx.Y.inverse();
  const Eigen::MatrixXd e8 = X + X.transpose() - X.transpose() * mdot * X - ctx.cert.Gamma;
  SymmetricEigenSolver solver = SymmetricEigen(0.5 * (e8 + e8.transpose()));
  return solver.eigenvalues()(0);
}

Eq8Stage CheckEq8(const Context& ctx, verify::WorkspaceTree* tree) {
  Eq8Stage s;
  HypothesisResult& h = s.hypothesis;
  const IntervalMatrix& Yi = ctx.Yi;
  const IntervalMatrix G = Sym(ToInterval(ctx.cert.Gamma));
  AffineMatrixFunction f;
  f.constant = Sym(Yi + IntervalMatrix(Yi.transpose()) - IntervalMatrix(Yi.transpose() * G * Yi));
  f.mdot_coefficient = -1.0;
  const SearchResult r = Search(ctx, tree, AffineObjective(f, true), {0.0}, kEq8Gap);
  const IntervalMatrix YtY = Yi.transpose() * Yi;
  const double y_lo = verify::LambdaMinLowerBound(YtY);
  const double y_hi = verify::LambdaMaxUpperBound(YtY);
  const std::string figures = "lambda_min(Y + Y^T - dM/dt - Y^T Gamma Y) in [" + FormatNumber(r.lower) + ", " +
                              FormatNumber(r.upper) + "] (" + SearchNote(r) + ")";
  if (r.upper < 0.0) {
    // The negative eigenvalue of eq 8 itself at the counterexample, in double.
    const double lambda = Eq8EigenvalueAt(ctx, *tree, r.argmin_q, r.argmin_dq);
    Refute(&h, lambda,
           "eq 8 fails at " + State(r.argmin_q, r.argmin_dq) +
               ": X + X^T - X^T dM/dt X - Gamma has the eigenvalue " + FormatNumber(lambda) +
               " there (double, X = Y^-1), confirmed by an interval Rayleigh quotient <= " +
               FormatNumber(r.upper) + " < 0 of the congruent form; " + figures,
           r.argmin_q, r.argmin_dq);
  } else if (r.lower > 0.0 && y_lo > 0.0) {
    const double margin = DivDown(r.lower, y_hi);
    s.margin = margin;
    Prove(&h, margin,
          "lambda_min(X + X^T - X^T dM/dt X - Gamma) >= " + FormatNumber(margin) + " on the workspace (" +
              figures + "; sigma_max(Y)^2 <= " + FormatNumber(y_hi) + ")");
  } else {
    Undecide(&h, "no proof within the budget (time, or the tree's cells: see the search note); " + figures);
  }
  return s;
}

// ---- bandwidth ----
struct BandwidthStage {
  HypothesisResult hypothesis = Make("bandwidth", kTitleBandwidth);
  // Verify's bracket of the largest eigenvalue of L over the q-box, the lower end at lambda_max_q
  // (for hypothesis discrete; no bound when Y is not symmetric positive definite).
  double lambda_max_upper = kInf, lambda_max_lower = 0.0;
  Eigen::VectorXd lambda_max_q;
  // figures.L_*, left at 0 when Y is not symmetric positive definite (no search was made).
  double L_min_lower = 0.0, L_max_upper = 0.0, L_min_attained = 0.0, L_max_attained = 0.0;
};

// The stated L_eigenvalues range, widened by kLRangeTolerance.
struct StatedLRange {
  explicit StatedLRange(const Certificate& cert)
      : stated(cert.L_eigenvalue_max > 0.0),
        hi(cert.L_eigenvalue_max * (1.0 + kLRangeTolerance)),
        lo(cert.L_eigenvalue_min * (1.0 - kLRangeTolerance)) {}
  bool stated;  // a range is stated
  double hi, lo;
};

// The searches of the hypothesis.
struct BandwidthSearches {
  SearchResult cap;   // lambda_min(W M W, Y): the cap omega_max holds where >= 1
  SearchResult fmax;  // lambda_min(M, Y) = 1 / lambda_max(L)
  SearchResult fmin;  // lambda_min(Y, M) = lambda_min(L)
};

// Y symmetric positive definite, which the hypothesis rests on: false (with *h decided) when it
// is not proven.
bool BandwidthPrecondition(const Context& ctx, HypothesisResult* h) {
  const Certificate& cert = ctx.cert;
  if (!(cert.Y == cert.Y.transpose())) {
    Undecide(h, "Y is not symmetric (max |Y - Y^T| = " + FormatNumber(MaxAbs(cert.Y - cert.Y.transpose())) +
                    "): the eigenvalues of Y M^-1 are then not known to be real");
    return false;
  }
  const double y_lo = verify::LambdaMinLowerBound(ctx.Yi);
  if (!(y_lo > 0.0)) {
    const double y_ub = LambdaMinUpperBound(ctx.Yi);
    if (y_ub <= 0.0) {
      Refute(h, y_ub, "Y is not positive definite (lambda_min(Y) <= " + FormatNumber(y_ub) +
                          "): L = Y M^-1 has an eigenvalue <= 0 at every q");
    } else {
      Undecide(h, "could not prove Y positive definite");
    }
    return false;
  }
  return true;
}

BandwidthSearches SearchBandwidth(const Context& ctx, verify::WorkspaceTree* tree) {
  const int n = ctx.n;
  AffineMatrixFunction y;
  y.constant = ctx.Yi;
  AffineMatrixFunction wmw;
  wmw.mass_coefficient = 1.0;
  wmw.weights.resize(n);
  for (int i = 0; i < n; ++i) wmw.weights(i) = sqrt(Interval(ctx.cert.omega_max[i]));
  AffineMatrixFunction mass;
  mass.mass_coefficient = 1.0;
  BandwidthSearches s;
  s.cap = Search(ctx, tree, AffineObjective(wmw, false, y), {1.0}, kFigureGap);
  const StatedLRange range(ctx.cert);
  // 1 / lambda_max(L) = lambda_min(M, Y); lambda_min(L) = lambda_min(Y, M).
  // Refined even when the range claim is refuted: lambda_max feeds hypothesis discrete.
  s.fmax = Search(ctx, tree, AffineObjective(mass, false, y),
                  range.stated ? std::vector<double>{1.0 / range.hi} : std::vector<double>{},
                  kFigureGap, true);
  s.fmin = Search(ctx, tree, AffineObjective(y, false, mass),
                  range.stated ? std::vector<double>{range.lo} : std::vector<double>{}, kFigureGap);
  return s;
}

// The decision, from the searches and the bounds of lambda_max in *s.
void DecideBandwidth(const Context& ctx, const BandwidthSearches& b, BandwidthStage* s) {
  const Certificate& cert = ctx.cert;
  const SearchResult &cap = b.cap, &fmax = b.fmax, &fmin = b.fmin;
  const StatedLRange range(cert);
  HypothesisResult* h = &s->hypothesis;
  const std::string figures =
      "eig(Y M(q)^-1) in [" + FormatNumber(fmin.lower) + ", " + FormatNumber(s->lambda_max_upper) + "], reaching " +
      FormatNumber(fmin.estimate) + " and " + FormatNumber(1.0 / fmax.estimate) + "; lambda_min(W M W, Y) >= " +
      FormatNumber(cap.lower) + " (" + SearchNote(cap) + ")";
  const bool range_proven =
      !range.stated || (s->lambda_max_upper <= range.hi && fmin.lower >= range.lo);
  if (cap.upper < 1.0) {
    Refute(h, cap.upper - 1.0,
           "the cap fails at q = " + Vec(cap.argmin_q) + ": W M W - Y has a negative direction (" +
               "lambda_min(W M W, Y) <= " + FormatNumber(cap.upper) + " < 1" +
               (AllEqual(cert.omega_max) ? ", an eigenvalue of L above omega_max = " +
                                               FormatNumber(cert.omega_max[0])
                                         : std::string()) +
               "); " + figures,
           cap.argmin_q);
  } else if (range.stated && fmax.upper < 1.0 / range.hi) {
    Refute(h, -1.0,
           "at q = " + Vec(fmax.argmin_q) + " L has an eigenvalue >= " +
               FormatDistinct(s->lambda_max_lower, cert.L_eigenvalue_max).a + " above the stated L_eigenvalues.max = " +
               FormatDistinct(s->lambda_max_lower, cert.L_eigenvalue_max).b + "; " + figures,
           fmax.argmin_q);
  } else if (range.stated && fmin.upper < range.lo) {
    Refute(h, -1.0,
           "at q = " + Vec(fmin.argmin_q) + " L has an eigenvalue <= " + FormatDistinct(fmin.upper, cert.L_eigenvalue_min).a +
               " below the stated L_eigenvalues.min = " + FormatDistinct(fmin.upper, cert.L_eigenvalue_min).b + "; " + figures,
           fmin.argmin_q);
  } else if (cap.lower >= 1.0 && range_proven) {
    Prove(h, cap.lower - 1.0,
          "W M(q) W - Y >= 0 (lambda_min(W M W, Y) - 1 >= " + FormatNumber(cap.lower - 1.0) + "), Y > 0; " +
              figures + (range.stated ? "; inside the stated range" : ""));
  } else {
    Undecide(h, "within verify's brackets; " + figures);
  }
}

BandwidthStage CheckBandwidth(const Context& ctx, verify::WorkspaceTree* tree) {
  BandwidthStage s;
  if (!BandwidthPrecondition(ctx, &s.hypothesis)) return s;
  const BandwidthSearches b = SearchBandwidth(ctx, tree);
  const SearchResult &fmax = b.fmax, &fmin = b.fmin;
  s.lambda_max_upper = fmax.lower > 0.0 ? DivUp(1.0, fmax.lower) : kInf;
  s.lambda_max_lower =
      std::isfinite(fmax.upper) && fmax.upper > 0.0 ? DivDown(1.0, fmax.upper) : 0.0;
  s.lambda_max_q = fmax.argmin_q;
  s.L_min_lower = fmin.lower;
  s.L_max_upper = s.lambda_max_upper;
  s.L_min_attained = fmin.estimate;
  s.L_max_attained = 1.0 / fmax.estimate;
  DecideBandwidth(ctx, b, &s);
  return s;
}

// ---- alpha ----
// dV/dt = -u^T (Y + Y^T - dM/dt) u with u = X e and V = u^T M u, so V decays at least at 2 alpha
// exactly where Y + Y^T - dM/dt - 2 alpha M >= 0: alpha_direct = min lambda_min(Y + Y^T - dM/dt, 2M).
struct AlphaStage {
  HypothesisResult hypothesis = Make("alpha", kTitleAlpha);
  // The search for alpha_direct (figures.alpha_direct = search.lower, alpha_direct_attained =
  // search.estimate), which hypotheses ultimate_bound and discrete use.
  SearchResult search;
  double lmi = -kInf;     // figures.alpha_lmi (-inf when M_star or zeta is unproven)
  double proven = -kInf;  // report.alpha_proven = max(search.lower, lmi)
};

AlphaStage CheckAlpha(const Context& ctx, verify::WorkspaceTree* tree, const ZetaStage& zeta,
                      const MassStage& mass) {
  AlphaStage s;
  HypothesisResult& h = s.hypothesis;
  const Certificate& cert = ctx.cert;
  AffineMatrixFunction a;
  a.constant = ctx.Ysum;
  a.mdot_coefficient = -1.0;
  AffineMatrixFunction b;
  b.mass_coefficient = 2.0;
  // Refined even when the claim is refuted: alpha_direct feeds ultimate_bound and discrete.
  s.search = Search(ctx, tree, AffineObjective(a, false, b),
                    cert.alpha > 0.0 ? std::vector<double>{cert.alpha} : std::vector<double>{},
                    kFigureGap, true);
  const SearchResult& r = s.search;
  if (mass.m_star_proven && std::isfinite(zeta.upper)) {
    IntervalMatrix c = ctx.Ysum;
    for (int i = 0; i < ctx.n; ++i) c(i, i) -= Interval(zeta.upper);
    s.lmi = verify::GeneralizedLambdaMinLowerBound(c, Interval(2.0) * Sym(ToInterval(cert.M_star)));
  }
  s.proven = std::max(r.lower, s.lmi);
  const std::string figures =
      "rate from eq 8 directly in [" + FormatNumber(r.lower) + ", " + FormatNumber(r.upper) + "] (" + SearchNote(r) +
      "); from Y + Y^T - zeta I - 2 alpha M_star >= 0: " +
      (std::isfinite(s.lmi) ? FormatNumber(s.lmi) : std::string("not available (M_star unproven)"));
  if (cert.alpha > r.upper) {
    Refute(&h, r.upper - cert.alpha,
           "alpha = " + FormatDistinct(cert.alpha, r.upper).a + " is too good: at " + State(r.argmin_q, r.argmin_dq) +
               " V decays at most at 2 x " + FormatDistinct(cert.alpha, r.upper).b + " (e = Y u, u the worst direction); " +
               figures,
           r.argmin_q, r.argmin_dq);
  } else if (cert.alpha <= s.proven) {
    Prove(&h, s.proven - cert.alpha,
          "alpha = " + FormatNumber(cert.alpha) + " <= " + FormatNumber(s.proven) + " proven; " + figures);
  } else {
    Undecide(&h, "alpha = " + FormatNumber(cert.alpha) + " is inside verify's bracket; " + figures);
  }
  return s;
}

// ---- ultimate_bound ----
// With Y + Y^T - dM/dt >= 2 alpha M and |d tau_d/dt| <= kappa: d sqrt(V)/dt <= -alpha sqrt(V) +
// sqrt(P_max) kappa, and |e|^2 <= V / P_min, where P_max, P_min bound the eigenvalues of X^T M X,
// which are those of the pencil (M, Y^T Y). So |e| is ultimately below sqrt(P_max / P_min) kappa / alpha.
struct UltimateBoundStage {
  HypothesisResult hypothesis = Make("ultimate_bound", kTitleBound);
  double bound = kInf;  // figures.ultimate_bound_per_kappa [s]
};

UltimateBoundStage CheckUltimateBound(const Context& ctx, verify::WorkspaceTree* tree,
                                      const AlphaStage& alpha) {
  UltimateBoundStage s;
  HypothesisResult& h = s.hypothesis;
  AffineMatrixFunction yty;
  yty.constant = ctx.Yi.transpose() * ctx.Yi;
  AffineMatrixFunction mass, minus_mass;
  mass.mass_coefficient = 1.0;
  minus_mass.mass_coefficient = -1.0;
  const SearchResult pmin = Search(ctx, tree, AffineObjective(mass, false, yty), {}, 1e-3);
  const SearchResult pmax = Search(ctx, tree, AffineObjective(minus_mass, false, yty), {}, 1e-3);
  if (pmin.lower > 0.0 && alpha.proven > 0.0 && std::isfinite(pmax.lower)) {
    const Interval ratio = Interval(-pmax.lower) / Interval(pmin.lower);
    s.bound = (sqrt(ratio) / Interval(alpha.proven)).upper();
  }
  const double bound = s.bound;
  const std::string figures = "verify's bound sqrt(" + FormatNumber(-pmax.lower) + " / " + FormatNumber(pmin.lower) +
                              ") / " + FormatNumber(alpha.proven) + " = " + FormatNumber(bound) + " s";
  const double claim = ctx.cert.ultimate_bound_per_kappa;
  if (!(claim > 0.0)) {
    Prove(&h, 1.0, "no bound stated; " + figures);
  } else if (bound <= claim) {
    Prove(&h, claim - bound, "stated " + FormatNumber(claim) + " s >= " + figures);
  } else if (Incomplete(pmin) || Incomplete(pmax) || Incomplete(alpha.search)) {
    Undecide(&h, "stated " + FormatNumber(claim) + " s; searches incomplete; " + figures);
  } else {
    const DistinctNumbers shown = FormatDistinct(claim, bound);
    Refute(&h, claim - bound, "stated " + shown.a + " s is better than verify can prove (" + shown.b + " s): " + figures);
  }
  return s;
}

// ---- discrete ----
struct DiscreteStage {
  HypothesisResult hypothesis = Make("discrete", kTitleDiscrete);
  double rho = kInf;                // figures.discrete_rho: V_k <= rho^2 V_{k-1}
  double alpha_d = -kInf;           // figures.discrete_alpha = -ln(rho) / h, lower bound
  double step_bandwidth = kInf;     // figures.discrete_step_bandwidth: h lambda_max, upper bound
};

// The numbers the decision of hypothesis discrete is made on (file comment of the header).
struct DiscreteBounds {
  Interval step;                                 // h = 1 / rate_hz
  double h_lo = 0.0, h_up = 0.0;                 // its bounds
  double alpha_ref_hi = 0.0, alpha_ref_lo = 0.0;  // min(alpha, alpha_direct): estimate, lower bound
  SearchResult r;                                // the one-step rate f
  double rho = kInf, alpha_d = -kInf;  // the contraction and the rate it proves (none: inf, -inf)
  double alpha_d_at = -kInf;           // the discrete rate of the worst state at rest (upper bound)
  double x_up = kInf, x_lo = 0.0;      // h lambda_max: upper, lower bound
  double g_lo = 0.0, g_hi = 0.0;       // ln(1 + x) / x of the fastest mode: lower, upper bound
};

DiscreteBounds BoundDiscrete(const Context& ctx, verify::WorkspaceTree* tree, const AlphaStage& alpha,
                             const BandwidthStage& bandwidth) {
  const Certificate& cert = ctx.cert;
  DiscreteBounds d;
  d.step = Interval(1.0) / Interval(cert.rate_hz);
  const double h_lo = d.h_lo = d.step.lower(), h_up = d.h_up = d.step.upper();
  const double delta = kDiscretizationTolerance;
  const SearchResult& ra = alpha.search;
  d.alpha_ref_hi = cert.alpha > 0.0 ? std::min(cert.alpha, ra.estimate) : ra.estimate;
  d.alpha_ref_lo = cert.alpha > 0.0 ? std::min(cert.alpha, ra.lower) : ra.lower;
  // V_k <= V_{k-1} / (1 + 2 h f) (DiscreteObjective): alpha_d = ln(1 + 2 h f) / (2 h), and
  // alpha_d >= (1 - delta) alpha_ref exactly when f >= expm1(2 h (1 - delta) alpha_ref) / (2 h).
  auto f_for = [&](double alpha, double h) {
    return alpha > 0.0 ? std::expm1(2.0 * h * (1.0 - delta) * alpha) / (2.0 * h) : 0.0;
  };
  const double f_hi = WidenUp(f_for(d.alpha_ref_hi, h_up), kTranscendentalUlps);
  const double f_lo = WidenDown(f_for(d.alpha_ref_lo, h_lo), kTranscendentalUlps);
  // The observer integrates with the nominal h, but a sample may arrive up to kTimeStepTolerance h
  // early or late (observer/ndo.h): q then moves by up to (1 + tolerance) h dq_max between samples,
  // which is a step h at velocities up to (1 + tolerance) dq_max. The contraction is proven for that
  // velocity box, so that every step the observer accepts is covered.
  const Eigen::VectorXd motion = ctx.dq_max * (1.0 + kTimeStepTolerance);
  const verify::DiscreteObjective objective(ctx.Y, d.step, motion,
                                            tree->cell(verify::WorkspaceTree::kRoot),
                                            tree->branch_joints());
  d.r = Search(ctx, tree, objective, {0.0, f_hi, f_lo}, kFigureGap, false, &motion);
  const SearchResult& r = d.r;
  // ln(1 + 2 h f) / (2 h) falls with h: the lower bound uses h_up, the attained value h_lo.
  auto rate = [](double f, double h) { return std::log1p(2.0 * h * f) / (2.0 * h); };
  if (r.lower > 0.0) {
    d.rho = (Interval(1.0) / sqrt(Interval(1.0) + Interval(2.0) * d.step * Interval(r.lower))).upper();
    d.alpha_d = WidenDown(rate(r.lower, h_up), kTranscendentalUlps);
  }
  d.alpha_d_at =
      std::isfinite(r.upper) && r.upper > -0.5 / h_lo ? WidenUp(rate(r.upper, h_lo), kTranscendentalUlps) : -kInf;
  // (3): g(x) = ln(1 + x) / x, decreasing; the fastest mode's discrete rate relative to its own.
  auto g = [](double x) { return x > 0.0 ? std::log1p(x) / x : 1.0; };
  d.x_up = std::isfinite(bandwidth.lambda_max_upper)
               ? AddUp(h_up * bandwidth.lambda_max_upper, 0.0)
               : kInf;
  d.x_lo = h_lo * bandwidth.lambda_max_lower;
  d.g_lo = std::isfinite(d.x_up) ? WidenDown(g(WidenUp(d.x_up, kTranscendentalUlps)), kTranscendentalUlps) : 0.0;
  d.g_hi = WidenUp(g(WidenDown(d.x_lo, kTranscendentalUlps)), kTranscendentalUlps);
  return d;
}

// The figures of the reason, from the bounds.
std::string DiscreteFigures(const Context& ctx, const DiscreteBounds& d, const BandwidthStage& bandwidth) {
  const double delta = kDiscretizationTolerance;
  const double nyquist = kPi * ctx.cert.rate_hz;
  const std::string contraction =
      std::isfinite(d.rho) ? "V_k <= rho^2 V_{k-1} with rho <= " + FormatNumber(d.rho) + " (margin " +
                                 FormatNumber(1.0 - d.rho) + "), discrete rate alpha_d >= " + FormatNumber(d.alpha_d) +
                                 " 1/s"
                           : std::string("no contraction proven with q moving at this step (lower bound ") +
                                 FormatNumber(d.r.lower) + " of the one-step rate f)";
  return "h = " + FormatNumber(d.h_up) + " s; " + contraction + " against (1 - " + FormatNumber(delta) + ") x " +
         FormatNumber(d.alpha_ref_hi) + "; at rest the worst step gives " + FormatNumber(d.alpha_d_at) +
         " 1/s at q = " + Vec(d.r.argmin_q) + "; h lambda_max <= " + FormatNumber(d.x_up) + ", ln(1 + x)/x >= " +
         FormatNumber(d.g_lo) + " (lambda_max <= " + FormatNumber(bandwidth.lambda_max_upper) +
         " rad/s, Nyquist pi rate_hz = " + FormatNumber(nyquist) + " rad/s) (" + SearchNote(d.r) + ")";
}

DiscreteStage CheckDiscrete(const Context& ctx, verify::WorkspaceTree* tree, const AlphaStage& alpha,
                            const BandwidthStage& bandwidth) {
  DiscreteStage s;
  HypothesisResult& h = s.hypothesis;
  const Certificate& cert = ctx.cert;
  const int n = ctx.n;
  const double delta = kDiscretizationTolerance;
  const DiscreteBounds d = BoundDiscrete(ctx, tree, alpha, bandwidth);
  const SearchResult& r = d.r;
  s.rho = d.rho;
  s.alpha_d = d.alpha_d;
  s.step_bandwidth = d.x_up;
  const std::string figures = DiscreteFigures(ctx, d, bandwidth);
  const bool stable = r.lower > 0.0;
  const bool rate_ok = d.alpha_d >= (1.0 - delta) * d.alpha_ref_hi;
  const bool fast_ok = d.g_lo >= 1.0 - delta;
  if (r.upper <= 0.0) {
    Refute(&h, 1.0 - r.upper,
           "the recursion does not contract at rest at q = " + Vec(r.argmin_q) + "; " + figures,
           r.argmin_q, Eigen::VectorXd::Zero(n));
  } else if (d.alpha_d_at < (1.0 - delta) * d.alpha_ref_lo) {
    Refute(&h, d.alpha_d_at / std::max(d.alpha_ref_lo, 1e-300) - (1.0 - delta),
           "at rate_hz = " + FormatNumber(cert.rate_hz) + " the observer at rest at q = " + Vec(r.argmin_q) +
               " decays at " + FormatDistinct(d.alpha_d_at, (1.0 - delta) * d.alpha_ref_lo).a +
               " 1/s, below (1 - delta) x " + FormatNumber(d.alpha_ref_lo) + " = " +
               FormatDistinct(d.alpha_d_at, (1.0 - delta) * d.alpha_ref_lo).b +
               "; " + figures,
           r.argmin_q, Eigen::VectorXd::Zero(n));
  } else if (d.g_hi < 1.0 - delta) {
    Refute(&h, d.g_hi - (1.0 - delta),
           "at rate_hz = " + FormatNumber(cert.rate_hz) + " the fastest mode (lambda >= " +
               FormatNumber(bandwidth.lambda_max_lower) + " rad/s at q = " + Vec(bandwidth.lambda_max_q) +
               ") decays at only " + FormatNumber(d.g_hi) + " of its rate (h lambda >= " + FormatNumber(d.x_lo) + "); " +
               figures,
           bandwidth.lambda_max_q, Eigen::VectorXd::Zero(n));
  } else if (stable && rate_ok && fast_ok) {
    Prove(&h, 1.0 - d.rho, figures);
  } else {
    Undecide(&h, "within verify's brackets; " + figures);
  }
  return s;
}

// ---- the report ----
VerifyFigures Figures(const XStage& x, const ZetaStage& zeta, const MassStage& mass, const LmiStage& lmi,
                      const Eq8Stage& eq8, const BandwidthStage& bandwidth, const AlphaStage& alpha,
                      const UltimateBoundStage& bound, const DiscreteStage& discrete) {
  VerifyFigures f;
  f.sigma_min_X = x.sigma_min;
  f.inverse_residual = x.inverse_residual;
  f.zeta_lower = zeta.lower;
  f.zeta_state_q = zeta.state_q;
  f.zeta_state_dq = zeta.state_dq;
  f.m_lower = mass.m_lower;
  f.lmi_margin = lmi.margin;
  f.eq8_margin = eq8.margin;
  f.L_min_lower = bandwidth.L_min_lower;
  f.L_max_upper = bandwidth.L_max_upper;
  f.L_min_attained = bandwidth.L_min_attained;
  f.L_max_attained = bandwidth.L_max_attained;
  f.alpha_lmi = alpha.lmi;
  f.alpha_direct = alpha.search.lower;
  f.alpha_direct_attained = alpha.search.estimate;
  f.ultimate_bound_per_kappa = bound.bound;
  f.discrete_rho = discrete.rho;
  f.discrete_alpha = discrete.alpha_d;
  f.discrete_step_bandwidth = discrete.step_bandwidth;
  return f;
}

// Runs the stages in report order; each receives the results of the earlier ones it needs.
VerifyReport Run(const Context& ctx, verify::WorkspaceTree& tree) {
  VerifyReport report;
  Add(ctx, CheckModel(ctx), &report);
  const XStage x = CheckX(ctx);
  Add(ctx, x.hypothesis, &report);
  Add(ctx, CheckGamma(ctx), &report);
  tree.ResetReached();
  const ZetaStage zeta = CheckZeta(ctx, &tree);
  Add(ctx, zeta.hypothesis, &report);
  const MassStage mass = CheckMass(ctx, &tree);
  Add(ctx, mass.hypothesis, &report);
  const LmiStage lmi = ctx.cert.form == "direct" ? CheckDirect(ctx, &tree, mass) : CheckLmi(ctx, zeta);
  Add(ctx, lmi.hypothesis, &report);
  const Eq8Stage eq8 = CheckEq8(ctx, &tree);
  Add(ctx, eq8.hypothesis, &report);
  const BandwidthStage bandwidth = CheckBandwidth(ctx, &tree);
  Add(ctx, bandwidth.hypothesis, &report);
  const AlphaStage alpha = CheckAlpha(ctx, &tree, zeta, mass);
  Add(ctx, alpha.hypothesis, &report);
  const UltimateBoundStage bound = CheckUltimateBound(ctx, &tree, alpha);
  Add(ctx, bound.hypothesis, &report);
  const DiscreteStage discrete = CheckDiscrete(ctx, &tree, alpha, bandwidth);
  Add(ctx, discrete.hypothesis, &report);
  report.zeta_upper = zeta.upper;
  report.alpha_proven = alpha.proven;
  report.figures = Figures(x, zeta, mass, lmi, eq8, bandwidth, alpha, bound, discrete);
  report.figures.cells = tree.reached_cells();
  report.seconds = ctx.Seconds();
  if (ctx.options.progress) {
    std::cerr << "[wg2-verify] done in " << FormatNumber(report.seconds) << " s, " << report.figures.cells
              << " cells\n";
  }
  return report;
}

}  // namespace

const char* ToString(HypothesisStatus status) {
  static constexpr EnumNames<HypothesisStatus, 3> kNames{{{{HypothesisStatus::kProven, "proven"},
                                                           {HypothesisStatus::kRefuted, "refuted"},
                                                           {HypothesisStatus::kUndecided, "undecided"}}}};
  return kNames.Name(status);
}

bool VerifyReport::AllProven() const {
  return !results.empty() && std::all_of(results.begin(), results.end(), [](const HypothesisResult& h) {
           return h.status == HypothesisStatus::kProven;
         });
}

const HypothesisResult* VerifyReport::Find(const std::string& id) const {
  for (const HypothesisResult& h : results) {
    if (h.id == id) return &h;
  }
  return nullptr;
}

std::string VerifyReport::Summary() const {
  int proven = 0, refuted = 0, undecided = 0;
  for (const HypothesisResult& h : results) {
    if (h.status == HypothesisStatus::kProven) {
      ++proven;
    } else if (h.status == HypothesisStatus::kRefuted) {
      ++refuted;
    } else {
      ++undecided;
    }
  }
  std::ostringstream s;
  s << (AllProven() ? "CERTIFIED" : "NOT CERTIFIED") << ": " << proven << " proven, " << refuted
    << " refuted, " << undecided << " undecided (" << std::setprecision(3) << seconds << " s, "
    << figures.cells << " cells); verify's zeta <= " << std::setprecision(6) << zeta_upper
    << ", alpha >= " << alpha_proven << " 1/s\n";
  for (const HypothesisResult& h : results) {
    s << "[" << ToString(h.status) << "] " << h.id << ": " << h.title << "\n    " << h.reason << "\n";
    if (h.counterexample_q.size()) {
      s << "    counterexample: " << State(h.counterexample_q, h.counterexample_dq) << "\n";
    }
  }
  return s.str();
}

double MaxStepBandwidth() {
  // g(x) = ln(1 + x) / x falls from 1 at x = 0; bisection on [0, 1], where g(1) = ln 2 < 0.95.
  const double target = 1.0 - kDiscretizationTolerance;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::log1p(mid) / mid >= target ? lo : hi) = mid;
  }
  return lo;
}

VerifyReport VerifyCertificate(const RobotModel& model, const Certificate& certificate,
                               const VerifyOptions& options) {
  return VerifyCertificate(model, certificate, options, nullptr);
}

VerifyReport VerifyCertificate(const RobotModel& model, const Certificate& certificate,
                               const VerifyOptions& options, VerifySession* session) {
  if (!(options.threads >= 1 && options.threads <= kMaxThreads)) {
    throw std::invalid_argument("VerifyOptions::threads: must be in [1, " + std::to_string(kMaxThreads) +
                                "], got " + std::to_string(options.threads));
  }
  ValidateInputs(model, certificate);
  const Context ctx(model, certificate, options);
  if (session != nullptr) return Run(ctx, session->TreeFor(model, ctx.q_min, ctx.q_max));
  verify::WorkspaceTree tree(model, ctx.q_min, ctx.q_max);
  return Run(ctx, tree);
}

VerifySession::VerifySession() = default;
VerifySession::~VerifySession() = default;

verify::WorkspaceTree& VerifySession::TreeFor(const RobotModel& model, const Eigen::VectorXd& q_min,
                                              const Eigen::VectorXd& q_max) {
  const std::string sha = ModelSha256(model);
  const bool same = tree_ && sha == model_sha256_ && q_min_.size() == q_min.size() && q_min_ == q_min &&
                    q_max_ == q_max;
  if (!same) {
    tree_ = std::make_unique<verify::WorkspaceTree>(model, q_min, q_max);
    model_sha256_ = sha;
    q_min_ = q_min;
    q_max_ = q_max;
  }
  return *tree_;
}

}  // namespace wg2
