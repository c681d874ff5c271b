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

#include "observer/io/input_error.h"
#include "observer/io/model_hash.h"
#include "verify/branch_and_bound.h"
#include "verify/interval_linalg.h"
#include "verify/workspace_tree.h"

namespace wg2 {
namespace {

using verify::AffineMatrixFunction;
using verify::AffineObjective;
using verify::IMatrix;
using verify::Midpoint;
using verify::SearchOptions;
using verify::SearchResult;
using verify::ToInterval;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;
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
const char* const kTitleEq8 =
    "eq 8: X + X^T - X^T dM/dt X - Gamma >= 0 for every q in the q-box and dq in the velocity box";
const char* const kTitleBandwidth =
    "bandwidth: eig(Y M(q)^-1) in (0, omega_max] (W M W - Y >= 0) and in the stated L range";
const char* const kTitleAlpha =
    "claim alpha: V = e^T X^T M X e decays at least at 2 alpha (constant disturbance)";
const char* const kTitleBound = "claim: ultimate bound per unit kappa not below verify's";
const char* const kTitleDiscrete =
    "the backward-Euler observer at rate_hz contracts V_k and delivers alpha and omega_max within 5%";

std::string Num(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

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

double WidenUp(double x) {
  for (int i = 0; i < kTranscendentalUlps; ++i) x = std::nextafter(x, kInf);
  return x;
}
double WidenDown(double x) {
  for (int i = 0; i < kTranscendentalUlps; ++i) x = std::nextafter(x, -kInf);
  return x;
}

double Condition(const Eigen::MatrixXd& a) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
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
  if (r.at_floor || r.stagnated) s += ", gap at the enclosures' resolution";
  return s;
}

bool Incomplete(const SearchResult& r) { return r.budget_exhausted || r.at_floor; }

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
  CheckMatrix(c.Y, n, "Y");
  CheckMatrix(c.X, n, "X");
  CheckMatrix(c.Gamma, n, "Gamma");
  CheckMatrix(c.Gamma_inv, n, "Gamma_inv");
  CheckNumber(c.lmi_min_eigenvalue, "lmi_min_eigenvalue");
  CheckNumber(c.L_eigenvalue_min, "L_eigenvalues.min");
  CheckNumber(c.L_eigenvalue_max, "L_eigenvalues.max");
  CheckNumber(c.ultimate_bound_per_kappa, "ultimate_bound_per_kappa");
}

IMatrix Sym(const IMatrix& a) { return verify::SymmetricPart(a); }

class Verifier {
 public:
  Verifier(const RobotModel& model, const Certificate& cert, const VerifyOptions& options)
      : model_(model),
        cert_(cert),
        options_(options),
        n_(model.dof()),
        start_(std::chrono::steady_clock::now()),
        Y_(cert.Y),
        Yi_(ToInterval(cert.Y)) {
    const double budget = std::isfinite(options.time_budget_seconds) && options.time_budget_seconds > 0
                              ? options.time_budget_seconds
                              : 0.0;
    deadline_ = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(budget));
    q_min_ = Eigen::Map<const Eigen::VectorXd>(cert.q_min.data(), n_);
    q_max_ = Eigen::Map<const Eigen::VectorXd>(cert.q_max.data(), n_);
    dq_max_ = Eigen::Map<const Eigen::VectorXd>(cert.dq_max.data(), n_);
    Ysum_ = Sym(Yi_ + IMatrix(Yi_.transpose()));
  }

  VerifyReport Run() {
    Add(CheckModel());
    Add(CheckX());
    Add(CheckGamma());
    tree_ = std::make_unique<verify::WorkspaceTree>(model_, q_min_, q_max_);
    Add(CheckZeta());
    Add(CheckMass());
    Add(CheckLmi());
    Add(CheckEq8());
    Add(CheckBandwidth());
    Add(CheckAlpha());
    Add(CheckUltimateBound());
    Add(CheckDiscrete());
    report_.zeta_upper = zeta_upper_;
    report_.alpha_proven = alpha_proven_;
    report_.figures.cells = tree_->evaluated_cells();
    report_.seconds = Seconds();
    if (options_.progress) {
      std::cerr << "[wg2-verify] done in " << Num(report_.seconds) << " s, "
                << report_.figures.cells << " cells\n";
    }
    return report_;
  }

 private:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  void Add(HypothesisResult h) {
    if (options_.progress) {
      std::cerr << "[wg2-verify] " << std::fixed << std::setprecision(3) << Seconds()
                << std::defaultfloat << " s  " << h.id << ": " << ToString(h.status) << "\n";
    }
    report_.results.push_back(std::move(h));
  }

  SearchResult Search(const verify::Objective& objective, std::vector<double> thresholds,
                      double rel_gap, bool refine_refuted = false) {
    SearchOptions o;
    o.thresholds = std::move(thresholds);
    o.rel_gap = rel_gap;
    o.refine_refuted = refine_refuted;
    o.deadline = deadline_;
    const double start = Seconds();
    SearchResult r = verify::Minimize(tree_.get(), objective, dq_max_, o);
    if (options_.progress) {
      std::cerr << "[wg2-verify]   search: min in [" << r.lower << ", " << r.upper << "], " << r.cells
                << " cells, " << std::setprecision(3) << Seconds() - start << std::defaultfloat
                << " s\n";
    }
    return r;
  }

  // ---- model ----
  HypothesisResult CheckModel() {
    HypothesisResult h = Make("model", kTitleModel);
    const std::string sha = ModelSha256(model_);
    if (sha == cert_.model_sha256) {
      Prove(&h, 1.0, "model '" + model_.name + "' has SHA-256 " + sha + ", as the certificate states");
    } else {
      Refute(&h, -1.0,
             "the certificate was made for model '" + cert_.model_name + "' with SHA-256 " +
                 cert_.model_sha256 + "; the model '" + model_.name + "' given has SHA-256 " + sha +
                 " (changed after design?)");
    }
    return h;
  }

  // ---- x_invertible ----
  HypothesisResult CheckX() {
    HypothesisResult h = Make("x_invertible", kTitleX);
    const IMatrix Xi = ToInterval(cert_.X);
    const IMatrix I = verify::IntervalIdentity(n_);
    const double lb = verify::LambdaMinLowerBound(IMatrix(Xi.transpose() * Xi));
    const double sigma = lb > 0.0 ? verify::SqrtDown(lb) : 0.0;
    const IMatrix r1 = Xi * Yi_ - I, r2 = Yi_ * Xi - I;
    const double res_hi = std::max(verify::MaxMagnitude(r1), verify::MaxMagnitude(r2));
    const double res_lo = std::max(verify::MaxMignitude(r1), verify::MaxMignitude(r2));
    const double cond = Condition(cert_.Y);
    const double tol = kInverseToleranceEps * n_ * kEps * (std::isfinite(cond) ? std::max(1.0, cond) : 1.0);
    report_.figures.sigma_min_X = sigma;
    report_.figures.inverse_residual = res_hi;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(cert_.X);
    const double sigma_estimate = svd.singularValues()(n_ - 1);
    if (sigma > 0.0 && res_hi <= tol) {
      Prove(&h, sigma,
            "sigma_min(X) >= " + Num(sigma) + " (rigorous); max |XY - I|, |YX - I| <= " + Num(res_hi) +
                " <= " + Num(tol) + " (64 n cond(Y) eps)");
    } else if (res_lo > tol) {
      Refute(&h, -res_lo,
             "the certificate is inconsistent: X is not Y^-1, max |XY - I| >= " + Num(res_lo) +
                 " > " + Num(tol) + " (sigma_min(X) ~ " + Num(sigma_estimate) +
                 " in double); the other hypotheses are checked for the gain Y the observer runs");
    } else {
      Undecided(&h, "could not prove sigma_min(X) > 0 (estimate " + Num(sigma_estimate) +
                        ") with max |XY - I| <= " + Num(res_hi));
    }
    return h;
  }

  static void Undecided(HypothesisResult* h, std::string reason) { Undecide(h, std::move(reason)); }

  // ---- gamma ----
  HypothesisResult CheckGamma() {
    HypothesisResult h = Make("gamma", kTitleGamma);
    const Eigen::MatrixXd& G = cert_.Gamma;
    const Eigen::MatrixXd& Gi = cert_.Gamma_inv;
    const double asym = std::max(MaxAbs(G - G.transpose()) / std::max(MaxAbs(G), 1e-300),
                                 MaxAbs(Gi - Gi.transpose()) / std::max(MaxAbs(Gi), 1e-300));
    const double sym_tol = kSymmetryToleranceEps * kEps;
    const IMatrix Gs = Sym(ToInterval(G)), Gis = Sym(ToInterval(Gi));
    const double lb = verify::LambdaMinLowerBound(Gs);
    const double lb_inv = verify::LambdaMinLowerBound(Gis);
    const IMatrix I = verify::IntervalIdentity(n_);
    const IMatrix r1 = ToInterval(G) * ToInterval(Gi) - I, r2 = ToInterval(Gi) * ToInterval(G) - I;
    const double res_hi = std::max(verify::MaxMagnitude(r1), verify::MaxMagnitude(r2));
    const double res_lo = std::max(verify::MaxMignitude(r1), verify::MaxMignitude(r2));
    const double cond = Condition(G);
    const double tol = kInverseToleranceEps * n_ * kEps * (std::isfinite(cond) ? std::max(1.0, cond) : 1.0);
    // Gamma not positive definite: a direction with u^T Gamma u <= 0, certainly.
    const verify::EigenEstimate e = verify::GeneralizedLambdaMinEstimate(Midpoint(Gs), {});
    const double rq = e.ok ? verify::RayleighQuotientUpperBound(Gs, I, e.vector) : kInf;
    if (asym <= sym_tol && lb > 0.0 && lb_inv > 0.0 && res_hi <= tol) {
      Prove(&h, lb,
            "lambda_min(Gamma) >= " + Num(lb) + ", lambda_min(Gamma_inv) >= " + Num(lb_inv) +
                "; max |Gamma Gamma_inv - I| <= " + Num(res_hi) + "; asymmetry " + Num(asym) +
                " relative");
    } else if (asym > sym_tol) {
      Refute(&h, -asym, "Gamma or Gamma_inv is not symmetric: relative asymmetry " + Num(asym));
    } else if (rq <= 0.0) {
      Refute(&h, rq, "Gamma is not positive definite: lambda_min(Gamma) <= " + Num(rq));
    } else if (res_lo > tol) {
      Refute(&h, -res_lo, "Gamma_inv is not Gamma^-1: max |Gamma Gamma_inv - I| >= " + Num(res_lo) +
                              " > " + Num(tol));
    } else {
      Undecided(&h, "could not prove Gamma and Gamma_inv positive definite and inverse to rounding");
    }
    return h;
  }

  // ---- zeta ----
  // zeta_true = max over q and the velocity vertices of lambda_max(dM/dt): dM/dt(q, -v) = -dM/dt(q, v)
  // makes that the 2-norm, and the 2-norm is convex in dq, so its maximum is at a vertex.
  HypothesisResult CheckZeta() {
    HypothesisResult h = Make("zeta", kTitleZeta);
    AffineMatrixFunction minus_mdot;
    minus_mdot.mdot_coefficient = -1.0;
    const AffineObjective objective(minus_mdot, true);
    // zeta.lower is attained (an equality), so it is no search goal: it is only refuted when it
    // exceeds verify's upper bound.
    std::vector<double> thresholds = {-cert_.zeta_upper};
    const double lmi_zeta = LmiZetaEstimate();
    if (std::isfinite(lmi_zeta)) thresholds.push_back(-lmi_zeta);
    // Refined even when the claim is refuted: zeta_upper feeds the LMI.
    const SearchResult r = Search(objective, thresholds, kZetaGap, true);
    zeta_upper_ = std::max(0.0, -r.lower);
    zeta_lower_ = std::max(0.0, -r.upper);
    report_.figures.zeta_lower = zeta_lower_;
    report_.figures.zeta_state_q = r.argmin_q;
    report_.figures.zeta_state_dq = r.argmin_dq;
    const std::string figures = "verify: sup |dM/dt|_2 in [" + Num(zeta_lower_) + ", " + Num(zeta_upper_) +
                                "] (the lower end attained at " + State(r.argmin_q, r.argmin_dq) +
                                "; " + SearchNote(r) + ")";
    const double zu = cert_.zeta_upper, zl = cert_.zeta_lower;
    if (zeta_lower_ > zu) {
      Refute(&h, zu - zeta_lower_,
             "zeta.upper = " + Num(zu) + " is below |dM/dt|_2 >= " + Num(zeta_lower_) + " at " +
                 State(r.argmin_q, r.argmin_dq) + "; " + figures,
             r.argmin_q, r.argmin_dq);
    } else if (zl > zeta_upper_ || zl > zu) {
      Refute(&h, zeta_upper_ - zl,
             "zeta.lower = " + Num(zl) + " exceeds the supremum (<= " + Num(zeta_upper_) +
                 ") or zeta.upper: no state reaches it; " + figures);
    } else if (zeta_upper_ <= zu) {
      Prove(&h, zu - zeta_upper_, "zeta.upper = " + Num(zu) + " >= " + Num(zeta_upper_) + "; " + figures);
    } else {
      Undecided(&h, "zeta.upper = " + Num(zu) + " is inside verify's bracket; " + figures);
    }
    return h;
  }

  // The largest zeta for which the LMI holds, in double (a goal for the zeta search only):
  // by the Schur complement, lambda_min(Y + Y^T - Y^T Gamma_inv^-1 Y).
  double LmiZetaEstimate() const {
    const Eigen::MatrixXd Gi = 0.5 * (cert_.Gamma_inv + cert_.Gamma_inv.transpose());
    const Eigen::LLT<Eigen::MatrixXd> llt(Gi);
    if (llt.info() != Eigen::Success) return kInf;
    const Eigen::MatrixXd s = Y_ + Y_.transpose() - Y_.transpose() * llt.solve(Y_);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (s + s.transpose()));
    if (solver.info() != Eigen::Success) return kInf;
    return solver.eigenvalues()(0);
  }

  // ---- mass_bounds ----
  HypothesisResult CheckMass() {
    HypothesisResult h = Make("mass_bounds", kTitleMass);
    AffineMatrixFunction star_minus_m;
    star_minus_m.constant = Sym(ToInterval(cert_.M_star));
    star_minus_m.mass_coefficient = -1.0;
    const SearchResult rs = Search(AffineObjective(star_minus_m, true), {0.0}, kFigureGap);
    AffineMatrixFunction mass;
    mass.mass_coefficient = 1.0;
    const SearchResult rm = Search(AffineObjective(mass, true), {cert_.m_min}, kFigureGap);
    report_.figures.m_lower = rm.lower;
    m_star_proven_ = rs.lower >= 0.0;
    const std::string figures = "lambda_min(M_star - M(q)) >= " + Num(rs.lower) + " (" + SearchNote(rs) +
                                "); lambda_min(M(q)) in [" + Num(rm.lower) + ", " + Num(rm.upper) +
                                "] (" + SearchNote(rm) + ")";
    const double m_margin = verify::SubDown(rm.lower, cert_.m_min);
    if (rs.upper < 0.0) {
      Refute(&h, rs.upper, "M_star >= M(q) fails at q = " + Vec(rs.argmin_q) +
                               ": lambda_min(M_star - M(q)) <= " + Num(rs.upper) + "; " + figures,
             rs.argmin_q);
    } else if (rm.upper < cert_.m_min) {
      Refute(&h, rm.upper - cert_.m_min,
             "m_min = " + Num(cert_.m_min) + " exceeds lambda_min(M(q)) <= " + Num(rm.upper) +
                 " at q = " + Vec(rm.argmin_q) + "; " + figures,
             rm.argmin_q);
    } else if (!(cert_.m_min > 0.0)) {
      Refute(&h, cert_.m_min, "m_min = " + Num(cert_.m_min) +
                                  " must be positive (the ultimate bound divides by it); " + figures);
    } else if (m_star_proven_ && m_margin >= 0.0) {
      Prove(&h, std::min(rs.lower, m_margin),
            "M_star - M(q) >= " + Num(rs.lower) + " I and lambda_min(M(q)) - m_min >= " + Num(m_margin) +
                "; " + figures);
    } else {
      Undecided(&h, "the claims are within verify's brackets; " + figures);
    }
    return h;
  }

  // ---- lmi ----
  IMatrix Lmi(const Interval& zeta) const {
    IMatrix lmi(2 * n_, 2 * n_);
    IMatrix top = Ysum_;
    for (int i = 0; i < n_; ++i) top(i, i) -= zeta;
    lmi.topLeftCorner(n_, n_) = top;
    lmi.topRightCorner(n_, n_) = Yi_.transpose();
    lmi.bottomLeftCorner(n_, n_) = Yi_;
    lmi.bottomRightCorner(n_, n_) = Sym(ToInterval(cert_.Gamma_inv));
    return Sym(lmi);
  }

  // Rigorous upper bound of lambda_min of a symmetric enclosure (Rayleigh quotient of the double
  // eigenvector of its midpoint).
  static double LambdaMinUpperBound(const IMatrix& a) {
    const verify::EigenEstimate e = verify::GeneralizedLambdaMinEstimate(Midpoint(a), {});
    if (!e.ok) return kInf;
    return verify::RayleighQuotientUpperBound(a, verify::IntervalIdentity(static_cast<int>(a.rows())),
                                              e.vector);
  }

  HypothesisResult CheckLmi() {
    HypothesisResult h = Make("lmi", kTitleLmi);
    if (!std::isfinite(zeta_upper_)) {
      Undecided(&h, "no bound of |dM/dt|_2 was proven");
      return h;
    }
    const double lb = verify::LambdaMinLowerBound(Lmi(Interval(zeta_upper_)));
    const double ub_at_lower = LambdaMinUpperBound(Lmi(Interval(zeta_lower_)));
    report_.figures.lmi_margin = lb;
    // The stated lmi_min_eigenvalue: a lower bound of lambda_min of the LMI at the certificate's zeta.
    const IMatrix at_claim = Lmi(Interval(cert_.zeta_upper));
    const double claim_lb = verify::LambdaMinLowerBound(at_claim);
    const double claim_ub = LambdaMinUpperBound(at_claim);
    const double claim_tol = kLmiClaimToleranceEps * 2 * n_ * kEps * verify::MaxMagnitude(at_claim);
    const std::string figures = "lambda_min(LMI(zeta = " + Num(zeta_upper_) + ")) >= " + Num(lb) +
                                "; stated lmi_min_eigenvalue " + Num(cert_.lmi_min_eigenvalue) +
                                ", verify's at zeta.upper in [" + Num(claim_lb) + ", " + Num(claim_ub) + "]";
    if (ub_at_lower < 0.0) {
      Refute(&h, ub_at_lower,
             "the LMI fails for every zeta >= sup |dM/dt|_2 >= " + Num(zeta_lower_) +
                 ": lambda_min(LMI(" + Num(zeta_lower_) + ")) <= " + Num(ub_at_lower) + "; " + figures);
    } else if (claim_ub < cert_.lmi_min_eigenvalue - claim_tol) {
      Refute(&h, claim_ub - cert_.lmi_min_eigenvalue,
             "lmi_min_eigenvalue = " + Num(cert_.lmi_min_eigenvalue) +
                 " exceeds the LMI's smallest eigenvalue at zeta.upper; " + figures);
    } else if (lb > 0.0 && cert_.lmi_min_eigenvalue <= claim_lb + claim_tol) {
      Prove(&h, lb, figures + " (Schur complement: eq 8 holds with this zeta)");
    } else {
      Undecided(&h, "the LMI's margin is inside verify's bracket of zeta; " + figures);
    }
    return h;
  }

  // ---- eq8 ----
  // In the congruent form Y^T (eq 8) Y = Y + Y^T - dM/dt - Y^T Gamma Y >= 0 (Y invertible), which
  // needs no inverse; lambda_min of eq 8 itself >= lambda_min(that) / sigma_max(Y)^2.
  HypothesisResult CheckEq8() {
    HypothesisResult h = Make("eq8", kTitleEq8);
    const IMatrix G = Sym(ToInterval(cert_.Gamma));
    AffineMatrixFunction f;
    f.constant = Sym(Yi_ + IMatrix(Yi_.transpose()) - IMatrix(Yi_.transpose() * G * Yi_));
    f.mdot_coefficient = -1.0;
    const SearchResult r = Search(AffineObjective(f, true), {0.0}, kEq8Gap);
    const IMatrix YtY = Yi_.transpose() * Yi_;
    const double y_lo = verify::LambdaMinLowerBound(YtY);
    const double y_hi = verify::LambdaMaxUpperBound(YtY);
    const std::string figures = "lambda_min(Y + Y^T - dM/dt - Y^T Gamma Y) in [" + Num(r.lower) + ", " +
                                Num(r.upper) + "] (" + SearchNote(r) + ")";
    if (r.upper < 0.0) {
      // The negative eigenvalue of eq 8 itself at the counterexample, in double.
      Eigen::MatrixXd M;
      std::vector<Eigen::MatrixXd> dM;
      tree_->EvaluatePoint(r.argmin_q, &M, &dM);
      Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(n_, n_);
      for (int k = 0; k < n_; ++k) mdot += r.argmin_dq(k) * dM[k];
      const Eigen::MatrixXd X = Y_.inverse();
      const Eigen::MatrixXd e8 = X + X.transpose() - X.transpose() * mdot * X - cert_.Gamma;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (e8 + e8.transpose()));
      const double lambda = solver.eigenvalues()(0);
      Refute(&h, lambda,
             "eq 8 fails at " + State(r.argmin_q, r.argmin_dq) +
                 ": X + X^T - X^T dM/dt X - Gamma has the eigenvalue " + Num(lambda) +
                 " there (double, X = Y^-1), confirmed by an interval Rayleigh quotient <= " +
                 Num(r.upper) + " < 0 of the congruent form; " + figures,
             r.argmin_q, r.argmin_dq);
    } else if (r.lower > 0.0 && y_lo > 0.0) {
      const double margin = verify::DivDown(r.lower, y_hi);
      report_.figures.eq8_margin = margin;
      Prove(&h, margin,
            "lambda_min(X + X^T - X^T dM/dt X - Gamma) >= " + Num(margin) + " on the workspace (" +
                figures + "; sigma_max(Y)^2 <= " + Num(y_hi) + ")");
    } else {
      Undecided(&h, "no proof within the budget; " + figures);
    }
    return h;
  }

  // ---- bandwidth ----
  HypothesisResult CheckBandwidth() {
    HypothesisResult h = Make("bandwidth", kTitleBandwidth);
    if (!(cert_.Y == cert_.Y.transpose())) {
      Undecided(&h, "Y is not symmetric (max |Y - Y^T| = " + Num(MaxAbs(cert_.Y - cert_.Y.transpose())) +
                        "): the eigenvalues of Y M^-1 are then not known to be real");
      return h;
    }
    const double y_lo = verify::LambdaMinLowerBound(Yi_);
    if (!(y_lo > 0.0)) {
      const double y_ub = LambdaMinUpperBound(Yi_);
      if (y_ub <= 0.0) {
        Refute(&h, y_ub, "Y is not positive definite (lambda_min(Y) <= " + Num(y_ub) +
                             "): L = Y M^-1 has an eigenvalue <= 0 at every q");
      } else {
        Undecided(&h, "could not prove Y positive definite");
      }
      return h;
    }
    AffineMatrixFunction y;
    y.constant = Yi_;
    AffineMatrixFunction wmw;
    wmw.mass_coefficient = 1.0;
    wmw.weights.resize(n_);
    for (int i = 0; i < n_; ++i) wmw.weights(i) = sqrt(Interval(cert_.omega_max[i]));
    AffineMatrixFunction mass;
    mass.mass_coefficient = 1.0;
    const SearchResult cap = Search(AffineObjective(wmw, false, y), {1.0}, kFigureGap);
    const bool stated = cert_.L_eigenvalue_max > 0.0;
    const double range_hi = cert_.L_eigenvalue_max * (1.0 + kLRangeTolerance);
    const double range_lo = cert_.L_eigenvalue_min * (1.0 - kLRangeTolerance);
    // 1 / lambda_max(L) = lambda_min(M, Y); lambda_min(L) = lambda_min(Y, M).
    // Refined even when the range claim is refuted: lambda_max feeds hypothesis discrete.
    const SearchResult fmax = Search(AffineObjective(mass, false, y),
                                     stated ? std::vector<double>{1.0 / range_hi} : std::vector<double>{},
                                     kFigureGap, true);
    const SearchResult fmin = Search(AffineObjective(y, false, mass),
                                     stated ? std::vector<double>{range_lo} : std::vector<double>{},
                                     kFigureGap);
    lambda_max_upper_ = fmax.lower > 0.0 ? verify::DivUp(1.0, fmax.lower) : kInf;
    lambda_max_lower_ = std::isfinite(fmax.upper) && fmax.upper > 0.0 ? verify::DivDown(1.0, fmax.upper) : 0.0;
    lambda_max_q_ = fmax.argmin_q;
    report_.figures.L_min_lower = fmin.lower;
    report_.figures.L_max_upper = lambda_max_upper_;
    report_.figures.L_min_attained = fmin.estimate;
    report_.figures.L_max_attained = 1.0 / fmax.estimate;
    const std::string figures =
        "eig(Y M(q)^-1) in [" + Num(fmin.lower) + ", " + Num(lambda_max_upper_) + "], reaching " +
        Num(fmin.estimate) + " and " + Num(1.0 / fmax.estimate) + "; lambda_min(W M W, Y) >= " +
        Num(cap.lower) + " (" + SearchNote(cap) + ")";
    const bool range_proven = !stated || (lambda_max_upper_ <= range_hi && fmin.lower >= range_lo);
    if (cap.upper < 1.0) {
      Refute(&h, cap.upper - 1.0,
             "the cap fails at q = " + Vec(cap.argmin_q) + ": W M W - Y has a negative direction (" +
                 "lambda_min(W M W, Y) <= " + Num(cap.upper) + " < 1" +
                 (AllEqual(cert_.omega_max) ? ", an eigenvalue of L above omega_max = " +
                                                  Num(cert_.omega_max[0])
                                            : std::string()) +
                 "); " + figures,
             cap.argmin_q);
    } else if (stated && fmax.upper < 1.0 / range_hi) {
      Refute(&h, -1.0,
             "at q = " + Vec(fmax.argmin_q) + " L has an eigenvalue >= " + Num(lambda_max_lower_) +
                 " above the stated L_eigenvalues.max = " + Num(cert_.L_eigenvalue_max) + "; " + figures,
             fmax.argmin_q);
    } else if (stated && fmin.upper < range_lo) {
      Refute(&h, -1.0,
             "at q = " + Vec(fmin.argmin_q) + " L has an eigenvalue <= " + Num(fmin.upper) +
                 " below the stated L_eigenvalues.min = " + Num(cert_.L_eigenvalue_min) + "; " + figures,
             fmin.argmin_q);
    } else if (cap.lower >= 1.0 && range_proven) {
      Prove(&h, cap.lower - 1.0,
            "W M(q) W - Y >= 0 (lambda_min(W M W, Y) - 1 >= " + Num(cap.lower - 1.0) + "), Y > 0; " +
                figures + (stated ? "; inside the stated range" : ""));
    } else {
      Undecided(&h, "within verify's brackets; " + figures);
    }
    return h;
  }

  static bool AllEqual(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [&](double x) { return x == v[0]; });
  }

  // ---- alpha ----
  // dV/dt = -u^T (Y + Y^T - dM/dt) u with u = X e and V = u^T M u, so V decays at least at 2 alpha
  // exactly where Y + Y^T - dM/dt - 2 alpha M >= 0: alpha_direct = min lambda_min(Y + Y^T - dM/dt, 2M).
  HypothesisResult CheckAlpha() {
    HypothesisResult h = Make("alpha", kTitleAlpha);
    AffineMatrixFunction a;
    a.constant = Ysum_;
    a.mdot_coefficient = -1.0;
    AffineMatrixFunction b;
    b.mass_coefficient = 2.0;
    // Refined even when the claim is refuted: alpha_direct feeds ultimate_bound and discrete.
    const SearchResult r = Search(AffineObjective(a, false, b),
                                  cert_.alpha > 0.0 ? std::vector<double>{cert_.alpha} : std::vector<double>{},
                                  kFigureGap, true);
    alpha_search_ = r;
    double alpha_lmi = -kInf;
    if (m_star_proven_ && std::isfinite(zeta_upper_)) {
      IMatrix c = Ysum_;
      for (int i = 0; i < n_; ++i) c(i, i) -= Interval(zeta_upper_);
      alpha_lmi = verify::GeneralizedLambdaMinLowerBound(
          c, Interval(2.0) * Sym(ToInterval(cert_.M_star)));
    }
    alpha_proven_ = std::max(r.lower, alpha_lmi);
    report_.figures.alpha_lmi = alpha_lmi;
    report_.figures.alpha_direct = r.lower;
    report_.figures.alpha_direct_attained = r.estimate;
    const std::string figures =
        "rate from eq 8 directly in [" + Num(r.lower) + ", " + Num(r.upper) + "] (" + SearchNote(r) +
        "); from Y + Y^T - zeta I - 2 alpha M_star >= 0: " +
        (std::isfinite(alpha_lmi) ? Num(alpha_lmi) : std::string("not available (M_star unproven)"));
    if (cert_.alpha > r.upper) {
      Refute(&h, r.upper - cert_.alpha,
             "alpha = " + Num(cert_.alpha) + " is too good: at " + State(r.argmin_q, r.argmin_dq) +
                 " V decays at most at 2 x " + Num(r.upper) + " (e = Y u, u the worst direction); " +
                 figures,
             r.argmin_q, r.argmin_dq);
    } else if (cert_.alpha <= alpha_proven_) {
      Prove(&h, alpha_proven_ - cert_.alpha,
            "alpha = " + Num(cert_.alpha) + " <= " + Num(alpha_proven_) + " proven; " + figures);
    } else {
      Undecided(&h, "alpha = " + Num(cert_.alpha) + " is inside verify's bracket; " + figures);
    }
    return h;
  }

  // ---- ultimate_bound ----
  // With Y + Y^T - dM/dt >= 2 alpha M and |d tau_d/dt| <= kappa: d sqrt(V)/dt <= -alpha sqrt(V) +
  // sqrt(P_max) kappa, and |e|^2 <= V / P_min, where P_max, P_min bound the eigenvalues of X^T M X,
  // which are those of the pencil (M, Y^T Y). So |e| is ultimately below sqrt(P_max / P_min) kappa / alpha.
  HypothesisResult CheckUltimateBound() {
    HypothesisResult h = Make("ultimate_bound", kTitleBound);
    AffineMatrixFunction yty;
    yty.constant = Yi_.transpose() * Yi_;
    AffineMatrixFunction mass, minus_mass;
    mass.mass_coefficient = 1.0;
    minus_mass.mass_coefficient = -1.0;
    const SearchResult pmin = Search(AffineObjective(mass, false, yty), {}, 1e-3);
    const SearchResult pmax = Search(AffineObjective(minus_mass, false, yty), {}, 1e-3);
    double bound = kInf;
    if (pmin.lower > 0.0 && alpha_proven_ > 0.0 && std::isfinite(pmax.lower)) {
      const Interval ratio = Interval(-pmax.lower) / Interval(pmin.lower);
      bound = (sqrt(ratio) / Interval(alpha_proven_)).upper();
    }
    report_.figures.ultimate_bound_per_kappa = bound;
    const std::string figures = "verify's bound sqrt(" + Num(-pmax.lower) + " / " + Num(pmin.lower) +
                                ") / " + Num(alpha_proven_) + " = " + Num(bound) + " s";
    const double claim = cert_.ultimate_bound_per_kappa;
    if (!(claim > 0.0)) {
      Prove(&h, 1.0, "no bound stated; " + figures);
    } else if (bound <= claim) {
      Prove(&h, claim - bound, "stated " + Num(claim) + " s >= " + figures);
    } else if (Incomplete(pmin) || Incomplete(pmax) || Incomplete(alpha_search_)) {
      Undecided(&h, "stated " + Num(claim) + " s; searches incomplete; " + figures);
    } else {
      Refute(&h, claim - bound,
             "stated " + Num(claim) + " s is better than verify can prove: " + figures);
    }
    return h;
  }

  // ---- discrete ----
  HypothesisResult CheckDiscrete() {
    HypothesisResult h = Make("discrete", kTitleDiscrete);
    const Interval hi_step = Interval(1.0) / Interval(cert_.rate_hz);
    const double h_lo = hi_step.lower(), h_up = hi_step.upper();
    const double delta = kDiscretizationTolerance;
    const SearchResult& ra = alpha_search_;
    const double alpha_ref_hi = cert_.alpha > 0.0 ? std::min(cert_.alpha, ra.estimate) : ra.estimate;
    const double alpha_ref_lo = cert_.alpha > 0.0 ? std::min(cert_.alpha, ra.lower) : ra.lower;
    // V_k <= V_{k-1} / (1 + 2 h f) (DiscreteObjective): alpha_d = ln(1 + 2 h f) / (2 h), and
    // alpha_d >= (1 - delta) alpha_ref exactly when f >= expm1(2 h (1 - delta) alpha_ref) / (2 h).
    auto f_for = [&](double alpha, double h) {
      return alpha > 0.0 ? std::expm1(2.0 * h * (1.0 - delta) * alpha) / (2.0 * h) : 0.0;
    };
    const double f_hi = WidenUp(f_for(alpha_ref_hi, h_up));
    const double f_lo = WidenDown(f_for(alpha_ref_lo, h_lo));
    const verify::DiscreteObjective objective(Y_, hi_step, dq_max_, tree_->cell(verify::WorkspaceTree::kRoot),
                                              tree_->branch_joints());
    const SearchResult r = Search(objective, {0.0, f_hi, f_lo}, kFigureGap);
    // ln(1 + 2 h f) / (2 h) falls with h: the lower bound uses h_up, the attained value h_lo.
    auto rate = [](double f, double h) { return std::log1p(2.0 * h * f) / (2.0 * h); };
    double rho = kInf, alpha_d = -kInf;
    if (r.lower > 0.0) {
      rho = (Interval(1.0) / sqrt(Interval(1.0) + Interval(2.0) * hi_step * Interval(r.lower))).upper();
      alpha_d = WidenDown(rate(r.lower, h_up));
    }
    const double alpha_d_at = std::isfinite(r.upper) && r.upper > -0.5 / h_lo ? WidenUp(rate(r.upper, h_lo)) : -kInf;
    // (3): g(x) = ln(1 + x) / x, decreasing; the fastest mode's discrete rate relative to its own.
    auto g = [](double x) { return x > 0.0 ? std::log1p(x) / x : 1.0; };
    const double x_up = std::isfinite(lambda_max_upper_) ? AddUp(h_up * lambda_max_upper_, 0.0) : kInf;
    const double x_lo = h_lo * lambda_max_lower_;
    const double g_lo = std::isfinite(x_up) ? WidenDown(g(WidenUp(x_up))) : 0.0;
    const double g_hi = WidenUp(g(WidenDown(x_lo)));
    report_.figures.discrete_rho = rho;
    report_.figures.discrete_alpha = alpha_d;
    report_.figures.discrete_step_bandwidth = x_up;
    const double nyquist = kPi * cert_.rate_hz;
    const std::string contraction =
        std::isfinite(rho) ? "V_k <= rho^2 V_{k-1} with rho <= " + Num(rho) + " (margin " + Num(1.0 - rho) +
                                 "), discrete rate alpha_d >= " + Num(alpha_d) + " 1/s"
                           : std::string("no contraction proven with q moving at this step (lower bound ") +
                                 Num(r.lower) + " of the one-step rate f)";
    const std::string figures =
        "h = " + Num(h_up) + " s; " + contraction + " against (1 - " +
        Num(delta) + ") x " + Num(alpha_ref_hi) + "; at rest the worst step gives " + Num(alpha_d_at) +
        " 1/s at q = " + Vec(r.argmin_q) + "; h lambda_max <= " + Num(x_up) + ", ln(1 + x)/x >= " +
        Num(g_lo) + " (lambda_max <= " + Num(lambda_max_upper_) + " rad/s, Nyquist pi rate_hz = " +
        Num(nyquist) + " rad/s) (" + SearchNote(r) + ")";
    const bool stable = r.lower > 0.0;
    const bool rate_ok = alpha_d >= (1.0 - delta) * alpha_ref_hi;
    const bool fast_ok = g_lo >= 1.0 - delta;
    if (r.upper <= 0.0) {
      Refute(&h, 1.0 - r.upper, "the recursion does not contract at rest at q = " + Vec(r.argmin_q) + "; " + figures,
             r.argmin_q, Eigen::VectorXd::Zero(n_));
    } else if (alpha_d_at < (1.0 - delta) * alpha_ref_lo) {
      Refute(&h, alpha_d_at / std::max(alpha_ref_lo, 1e-300) - (1.0 - delta),
             "at rate_hz = " + Num(cert_.rate_hz) + " the observer at rest at q = " + Vec(r.argmin_q) +
                 " decays at " + Num(alpha_d_at) + " 1/s, below (1 - delta) x " + Num(alpha_ref_lo) +
                 "; " + figures,
             r.argmin_q, Eigen::VectorXd::Zero(n_));
    } else if (g_hi < 1.0 - delta) {
      Refute(&h, g_hi - (1.0 - delta),
             "at rate_hz = " + Num(cert_.rate_hz) + " the fastest mode (lambda >= " + Num(lambda_max_lower_) +
                 " rad/s at q = " + Vec(lambda_max_q_) + ") decays at only " + Num(g_hi) +
                 " of its rate (h lambda >= " + Num(x_lo) + "); " + figures,
             lambda_max_q_, Eigen::VectorXd::Zero(n_));
    } else if (stable && rate_ok && fast_ok) {
      Prove(&h, 1.0 - rho, figures);
    } else {
      Undecided(&h, "within verify's brackets; " + figures);
    }
    return h;
  }

  static double AddUp(double a, double b) { return verify::AddUp(a, b); }

  const RobotModel& model_;
  const Certificate& cert_;
  VerifyOptions options_;
  int n_;
  std::chrono::steady_clock::time_point start_, deadline_;
  Eigen::MatrixXd Y_;
  IMatrix Yi_, Ysum_;
  Eigen::VectorXd q_min_, q_max_, dq_max_;
  std::unique_ptr<verify::WorkspaceTree> tree_;
  VerifyReport report_;
  double zeta_upper_ = kInf, zeta_lower_ = 0.0;
  SearchResult alpha_search_;
  bool m_star_proven_ = false;
  double alpha_proven_ = -kInf;
  double lambda_max_upper_ = kInf, lambda_max_lower_ = 0.0;
  Eigen::VectorXd lambda_max_q_;
};

}  // namespace

const char* ToString(HypothesisStatus status) {
  switch (status) {
    case HypothesisStatus::kProven:
      return "proven";
    case HypothesisStatus::kRefuted:
      return "refuted";
    case HypothesisStatus::kUndecided:
      return "undecided";
  }
  return "?";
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

VerifyReport VerifyCertificate(const RobotModel& model, const Certificate& certificate,
                               const VerifyOptions& options) {
  ValidateInputs(model, certificate);
  return Verifier(model, certificate, options).Run();
}

}  // namespace wg2
