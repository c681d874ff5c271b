// Independent verification of a gain certificate (docs/conventions.md sections 6 and 8, docs/design.md): every hypothesis of the NDO
// stability theorem is proven again from the model, or refuted, using none of the certificate's
// numbers except the gains (Y, X) and the workspace it states, and none of design/'s code.
//
//   const wg2::VerifyReport report = wg2::VerifyCertificate(model, certificate);
//   if (!report.AllProven()) std::cerr << report.Summary();
//
// The hypotheses, in report order (ids are stable; verify/README.md has the proofs in full):
//   model           the certificate's model.sha256 is the SHA-256 of this model (model_hash.h).
//   x_invertible    theorem hypothesis 1: the certificate's X is invertible (rigorous lower bound of
//                   sigma_min(X)) and is Y^-1 to rounding (else the certificate is inconsistent). The
//                   other hypotheses use Y, the gain the observer runs, and X = Y^-1 exactly.
//   gamma           Gamma is symmetric positive definite and Gamma_inv is its inverse to rounding.
//   zeta            the certificate's claim zeta.upper >= sup |dM/dt|_2 over the workspace (and
//                   zeta.lower <= that sup); verify's own bound is report.zeta_upper.
//   mass_bounds     the claims M_star >= M(q) and lambda_min(M(q)) >= m_min > 0 on the q-box.
//   lmi             the card's LMI [[Y + Y^T - zeta I, Y^T], [Y, Gamma_inv]] > 0 with verify's
//                   zeta (sufficient for eq 8 by a Schur complement), and the certificate's
//                   lmi_min_eigenvalue is a lower bound of its smallest eigenvalue (at zeta.upper).
//   direct          (instead of lmi, for a certificate of the direct form) Gamma <= 2 alpha X^T M(q) X
//                   on the q-box, which with claim alpha gives eq 8 (docs/design.md).
//   eq8             eq 8 itself: X + X^T - X^T dM/dt X - Gamma >= 0 at every q in the q-box and dq
//                   in the velocity box, proven directly (no zeta), or refuted at a concrete state.
//   bandwidth       eig(L(q)) of L = Y M(q)^-1 in (0, omega_max] on the q-box, as W M(q) W - Y >= 0
//                   with W = diag(sqrt(omega_max_i)) (per-joint caps), and inside the stated range
//                   L_eigenvalues [min, max] (to a relative 1e-6).
//   alpha           the claim: V = e^T X^T M(q) X e decays at least as exp(-2 alpha t) for constant
//                   disturbances, i.e. Y + Y^T - dM/dt - 2 alpha M(q) >= 0 on the workspace.
//   ultimate_bound  the stated ultimate bound per unit kappa is not below the one verify proves,
//                   sqrt(sup lambda_max(X^T M X) / inf lambda_min(X^T M X)) / alpha_proven.
//   discrete        the backward-Euler observer at the certificate's rate (observer/ndo.h) contracts
//                   V_k = e_k^T X^T M(q_k) X e_k on the workspace with q moving, and delivers the
//                   continuous promises within kDiscretizationTolerance (see below).
// Each hypothesis is a separate claim, so a certificate with one wrong fact fails exactly the
// hypothesis about that fact (tests/verify/mutation_test.cc).
//
// The discrete criterion. Backward Euler is A-stable: the error recursion
// e_k = (I + h L_k)^-1 e_{k-1} = M_k (M_k + h Y)^-1 e_{k-1} contracts at every step h > 0, so
// "stable" alone would accept any rate. What a certificate promises is a decay rate alpha and a
// bandwidth up to omega_max; the run-time observer must deliver them. A mode of rate lambda decays
// under backward Euler at ln(1 + h lambda) / h per second instead of lambda, so the hypothesis asks
//   (1) contraction: V_k <= rho^2 V_{k-1} with rho < 1 proven over the workspace for moving q (each
//       step moves q by at most (1 + kTimeStepTolerance) h dq_max: the observer integrates with the
//       nominal h and accepts samples up to 5% early or late, observer/ndo.h; the change of M is h
//       times a mean of dM/dt); the stability margin is 1 - rho and the discrete decay rate
//       alpha_d = -ln(rho) / h;
//   (2) rate:      alpha_d >= (1 - delta) min(alpha, alpha_direct), the claimed rate (capped by what
//                  verify proves, so that a false alpha claim fails only hypothesis alpha);
//   (3) bandwidth: ln(1 + h lambda_max) / (h lambda_max) >= 1 - delta for the largest eigenvalue
//                  lambda_max of L that verify proves, i.e. h lambda_max <= 0.107 for delta = 5%:
//                  lambda_max below about 1/30 of the Nyquist rate pi rate_hz.
// delta = kDiscretizationTolerance = 0.05. WG2 at 1 kHz: h lambda_max ~ 0.02, alpha_d / alpha ~ 0.99;
// at 10-20 Hz both (2) and (3) fail, and no other hypothesis depends on the rate.
#ifndef WG2_VERIFY_VERIFY_CERTIFICATE_H_
#define WG2_VERIFY_VERIFY_CERTIFICATE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "observer/certificate.h"
#include "observer/robot_model.h"

namespace wg2 {

// The discretization tolerance delta of hypothesis "discrete" (file comment).
inline constexpr double kDiscretizationTolerance = 0.05;
// The largest step bandwidth h lambda_max that criterion (3) of hypothesis "discrete" accepts: the
// root x of ln(1 + x) / x = 1 - kDiscretizationTolerance (about 0.107), so that an observer at
// rate_hz can have a bandwidth lambda_max of at most MaxStepBandwidth() * rate_hz [rad/s].
double MaxStepBandwidth();

// Relative tolerance of the stated L_eigenvalues range (a figure for the reader).
inline constexpr double kLRangeTolerance = 1e-6;

enum class HypothesisStatus {
  kProven,     // holds on the whole workspace, with the stated margin
  kRefuted,    // fails; `counterexample_q/dq` hold a state where it fails, when there is one
  kUndecided,  // neither: the time budget or the resolution of the search ran out first
};

const char* ToString(HypothesisStatus status);

struct HypothesisResult {
  std::string id;      // stable identifier, e.g. "eq8", "lmi", "bandwidth" (see the file comment)
  std::string title;   // one line for people
  HypothesisStatus status = HypothesisStatus::kUndecided;
  std::string reason;  // why it holds (with the margin) or why it fails
  double margin = 0.0; // proven margin (>0 when proven), or the violation (<0) when refuted;
                       // +1 / -1 for the checks that have no number (model)
  Eigen::VectorXd counterexample_q, counterexample_dq;  // empty unless a failing state is known
};

struct VerifyOptions {
  double time_budget_seconds = 120.0;  // overall bound on the branch-and-bound work
  bool progress = false;               // progress lines on stderr
  int threads = 1;                     // of the searches (1..kMaxThreads); the report does not depend on it
};

// Verify's own figures (rigorous bounds unless said otherwise), for reports and tests.
struct VerifyFigures {
  double sigma_min_X = 0.0;          // lower bound of sigma_min of the certificate's X
  double inverse_residual = 0.0;     // upper bound of max |XY - I|, |YX - I| entries
  double zeta_lower = 0.0;           // |dM/dt|_2 >= zeta_lower at the state zeta_state_q/dq
  Eigen::VectorXd zeta_state_q, zeta_state_dq;
  double m_lower = 0.0;              // inf_q lambda_min(M(q)) >= m_lower [kg*m^2]
  double lmi_margin = 0.0;           // lambda_min of the LMI at zeta_upper >= lmi_margin
  double eq8_margin = 0.0;           // lambda_min(X + X^T - X^T dM/dt X - Gamma) >= eq8_margin
  double L_min_lower = 0.0, L_max_upper = 0.0;  // eig(Y M(q)^-1) in [L_min_lower, L_max_upper]
  double L_min_attained = 0.0, L_max_attained = 0.0;  // eigenvalues reached at sampled states
  double alpha_lmi = 0.0;            // alpha from Y + Y^T - zeta I - 2 alpha M_star >= 0 (if M_star holds)
  double alpha_direct = 0.0;         // alpha from Y + Y^T - dM/dt - 2 alpha M(q) >= 0 (lower bound)
  double alpha_direct_attained = 0.0;  // the rate at the worst sampled state (upper estimate)
  double ultimate_bound_per_kappa = 0.0;  // verify's bound [s]
  double discrete_rho = 0.0;         // V_k <= discrete_rho^2 V_{k-1}
  double discrete_alpha = 0.0;       // -ln(discrete_rho) / h [1/s]
  double discrete_step_bandwidth = 0.0;  // h lambda_max
  int cells = 0;                     // q-box cells evaluated
};

struct VerifyReport {
  std::vector<HypothesisResult> results;
  double zeta_upper = 0.0;   // verify's own certified bound of |dM/dt|_2 over the workspace
  double alpha_proven = 0.0; // the decay rate verify can prove for these gains [1/s]
  double seconds = 0.0;
  VerifyFigures figures;

  bool AllProven() const;
  // The first result with the given id, or nullptr.
  const HypothesisResult* Find(const std::string& id) const;
  // Human-readable, one block per hypothesis.
  std::string Summary() const;
};

// Throws InputError (file "certificate") when the certificate's sizes do not match the model's
// joint count or a number is not finite or out of its domain (the JSON reader already refuses
// these; certificates built in code are checked here). Never throws for a certificate whose
// hypotheses fail: that is a report.
VerifyReport VerifyCertificate(const RobotModel& model, const Certificate& certificate,
                               const VerifyOptions& options = {});

namespace verify {
class WorkspaceTree;
}

// Verifications that share verify's workspace tree: its cells' enclosures of M and dM/dq, which
// depend on the model and the cell alone. A verification in a session evaluates only the cells that
// an earlier one on the same model and q-box has not, and reports what it would alone (its cells:
// those it reached). For a caller that verifies certificates of one design in turn (the gated
// design: the design's certificate, then the one restated with verify's figures, where the second
// verification of the PUMA 560 redid 36 s of the first's cells). One verification at a time.
class VerifySession {
 public:
  VerifySession();
  ~VerifySession();
  VerifySession(const VerifySession&) = delete;
  VerifySession& operator=(const VerifySession&) = delete;

  // The tree of `model` on [q_min, q_max]: the session's when it is for the same model (SHA-256)
  // and q-box, else a new one, which replaces it.
  verify::WorkspaceTree& TreeFor(const RobotModel& model, const Eigen::VectorXd& q_min, const Eigen::VectorXd& q_max);

 private:
  std::string model_sha256_;
  Eigen::VectorXd q_min_, q_max_;
  std::unique_ptr<verify::WorkspaceTree> tree_;
};

// The same within `session` (nullptr: on its own).
VerifyReport VerifyCertificate(const RobotModel& model, const Certificate& certificate,
                               const VerifyOptions& options, VerifySession* session);

}  // namespace wg2

#endif  // WG2_VERIFY_VERIFY_CERTIFICATE_H_
