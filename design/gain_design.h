// The observer gain design of docs/design.md (`wg2-design-gains`): certified workspace bounds,
// the two-stage SDP through Ipopt with cutting planes on the bandwidth cap, back-off, and the
// certification of the result.
//
//   DesignResult r = wg2::DesignGains(model, options);
//   if (r.status == wg2::DesignStatus::kCertified) wg2::WriteCertificateFile(path, r.certificate);
//
// Stages (each callable alone, for tests and benchmarks):
//  1. Bounds (workspace_bounds.h): zeta >= |dM/dt|_2, M_* >= M(q), m_min <= lambda_min(M(q)).
//     Feasibility: an alpha > 0 exists iff some Y has zeta/2 I < Y <= W M(q) W for all q, i.e. iff
//     inf_q lambda_min(W M(q) W) > zeta / 2 (then Y = (zeta/2 + eps) I works; conversely
//     W M W >= Y > zeta/2 I). With the certified bounds this gives the smallest omega_max that
//     works, reported when the input is infeasible: omega_max > zeta / (2 m_min) for a single cap.
//  2. SDP (objective "rate"), in the unknowns Y = Y^T and alpha:
//       stage 1: maximize alpha  s.t.  2Y - zeta I - 2 alpha M_* >= 0,  W M(q_s) W - Y >= 0 (s in S);
//       stage 2: maximize tr(M_*^-1 Y)  s.t. the same and alpha >= (1 - 1e-3) alpha*;
//     (Y > 0 follows from the first constraint.) Objective "paper" (feasp-like): maximize t over Y,
//     Gamma^-1 s.t. [[2Y - zeta I, Y], [Y, Gamma^-1]] - t I >= 0, the caps on S, and
//     Gamma^-1 <= W M_* W (the bound on the decision variables that feasp's radius plays).
//     Each stage is an Sdp (sdp.h) solved by Ipopt, scaled so that its numbers are O(1)
//     (Y / (omega lambda_max(M_*)), alpha / omega). The sample set S starts as a grid over the
//     coordinates M depends on; after each solve an interval branch-and-bound maximizes
//     lambda_max(Y - W M(q) W) over the whole q-box: if it proves the maximum < 0 the cap holds
//     everywhere; if it finds q with a violation above 1e-7 omega lambda_max(M_*), q joins S
//     (a cutting plane) and the stages are solved again.
//  3. Certification: back-off Y <- Y - t I with t above the certified violation bound, until the
//     branch-and-bound proves W M(q) W - Y > 0 on the whole q-box; alpha = (1 - eps) lambda_min of
//     the pencil (2Y - zeta I, M_*) / 2, eps = 1e-6 (grown if needed); X = Y^-1,
//     Gamma = 2 alpha X^T M_* X, Gamma^-1 = Y M_*^-1 Y / (2 alpha) (Schur: the card's LMI then holds
//     with margin); then the card's 2n x 2n LMI (paper eq 9) with these final double numbers is
//     evaluated in interval arithmetic and its lambda_min is bounded below rigorously
//     (interval_linalg.h): that bound, > 0, is "lmi_min_eigenvalue". 2Y - zeta I - 2 alpha M_* > 0
//     is proven the same way (the decay rate), and for "paper" also Gamma - 2 alpha X^T M_* X > 0.
#ifndef WG2_DESIGN_GAIN_DESIGN_H_
#define WG2_DESIGN_GAIN_DESIGN_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "design/sdp.h"
#include "design/workspace_bounds.h"
#include "observer/certificate.h"
#include "observer/robot_model.h"

namespace wg2 {

enum class DesignObjective { kRate, kPaper };
const char* ToString(DesignObjective objective);

// The sufficient condition for eq 8 the gains are designed for (docs/design.md, "Two forms"):
//   card    the card's LMI, with the isotropic zeta I and the upper bound M_*:
//           2Y - zeta I - 2 alpha M_* >= 0 (rate objective) or eq 9 (paper);
//   direct  Y + Y^T - dM/dt(q, v) - 2 alpha M(q) >= 0 at every q of the q-box and every vertex v
//           of the velocity box, with Gamma = 2 alpha X^T M_lo X, M_lo = (1 - kDirectGammaMargin)
//           m_min I <= M(q). No zeta I and no M_*: it fits arms whose M spreads over decades.
enum class DesignForm { kCard, kDirect };
const char* ToString(DesignForm form);

// M_lo's margin below the certified m_min (so that verify's own m_min proves Gamma <= 2 alpha X^T M X).
inline constexpr double kDirectGammaMargin = 1e-2;

inline constexpr double kStage2AlphaFraction = 1.0 - 1e-3;  // docs/design.md

// The largest bandwidth cap a design takes [rad/s]: far above the Nyquist frequency pi rate_hz of any
// loop rate (a cap there can never be certified, hypothesis `discrete`), and below the caps whose
// squares overflow the solvers' numbers (1e200 rad/s ran without end).
inline constexpr double kMaxOmegaMax = 1e9;

struct DesignOptions {
  std::vector<double> omega_max{20.0};  // bandwidth cap [rad/s]: one value, or one per joint
  DesignObjective objective = DesignObjective::kRate;
  DesignForm form = DesignForm::kCard;  // kDirect only with the rate objective
  double tol = 1e-4;                    // relative tolerance of the workspace bounds
  // [s] DesignGains: the whole design's (the workspace bounds 3/4 of it, the SDP and the
  // certification what is left); SolveGainSdp, CertifyGains alone: all their searches together.
  double time_budget_seconds = 60.0;
  bool progress = false;                // progress lines on stderr
  // Threads of the branch-and-bound searches (1..kMaxThreads); the certificate does not depend on it.
  int threads = 1;
  int max_cut_rounds = 40;
  // The direct form's designed margin below the bandwidth cap, in [0, 0.5]: the SDP's sampled caps
  // are (1 - cap_margin) W M(q_s) W - Y >= 0, while the certificate proves W M(q) W - Y >= 0 on the
  // q-box. Where the armature dominates M (a wrist), the cap is nearly the same at every q and
  // stage 2 pushes Y against it, a flat landscape that no branch-and-bound proves below 0 without a
  // margin (docs/design.md 3c); the margin costs about as much of alpha.
  double cap_margin = 0.0;
  // Set by DesignAndGate (design/gated_design.h), whose certificate states the rate verify proves
  // when it is the larger. With the decay proof the SDP's last round hands on, the direct form's
  // certification then tries only the smallest back-off (which proves at once where the condition
  // has room between the samples) and not the ones between it and the handed proof, which close
  // rarely: on the PUMA 560 the 1e-2 attempt ran 3075 boxes (7 s) without closing, and the
  // restatement gives 7.80 1/s against the design's 7.13.
  bool rate_restated_by_verify = false;
  IpoptOptions ipopt;
  // False when a value is unusable, with "option: reason" in *why (the Ceres habit).
  bool IsValid(int dof, std::string* why = nullptr) const;
};

// The data of one SDP solve: zeta, M_*, per-joint caps w and the mass matrices at the samples.
struct GainSdpInput {
  double zeta = 0.0;
  Eigen::MatrixXd M_star;
  Eigen::VectorXd omega;                 // w_i [rad/s]
  std::vector<Eigen::MatrixXd> M_samples;
  // The direct form (empty for the card's): Mdot_samples[s][l] = dM/dt(q_s, v_l) over every vertex
  // v_l of the velocity box; its rate blocks replace the card's 2Y - zeta I - 2 alpha M_*.
  std::vector<std::vector<Eigen::MatrixXd>> Mdot_samples;
  // The sampled caps are cap_fraction W M(q_s) W - Y >= 0: 1 - DesignOptions::cap_margin.
  double cap_fraction = 1.0;
};

// Stage 1 and stage 2 of the rate objective (card form, or direct when input.Mdot_samples is set:
// 2Y - dM/dt(q_s, v_l) - 2 alpha M(q_s) >= 0 for every sample and vertex).
struct RateStages {
  SdpSolution stage1, stage2;
  bool warm_started = false;  // stage 1 started near the `warm` point given (SolveRateStages)
  double alpha_star = 0.0;    // stage-1 optimum [1/s]
  double alpha_floor = 0.0;   // kStage2AlphaFraction * alpha_star [1/s]
  double alpha = 0.0;         // alpha at the stage-2 optimum [1/s]
  double trace = 0.0;         // stage-2 optimum tr(M_*^-1 Y) [1/s]
  Eigen::MatrixXd Y;          // stage-2 optimum [kg*m^2/s]
  bool ok = false;
};
// `warm`: the stage-1 point of an earlier solve on fewer samples (a cutting-plane round's), which
// stage 1 starts near.
RateStages SolveRateStages(const GainSdpInput& input, const IpoptOptions& options,
                           const Eigen::VectorXd* warm = nullptr);

// The paper (feasp-like) objective.
struct PaperStage {
  SdpSolution solution;
  double margin = 0.0;            // optimum t [kg*m^2/s]
  Eigen::MatrixXd Y, Gamma_inv;
  bool ok = false;
};
PaperStage SolvePaperStage(const GainSdpInput& input, const IpoptOptions& options);

// Stage 2 of DesignGains: the SDP with cutting planes.
// A proof of the direct form's decay condition (GainSdpResult::decay_proof).
struct DecayProof {
  double alpha = 0.0;   // [1/s]; 0: none
  double margin = 0.0;  // certified lower bound of inf lambda_min(Y + Y^T - dM/dt - 2 alpha M) [kg*m^2/s]
  long boxes = 0;       // of the branch-and-bound that proved it
};

struct GainSdpResult {
  bool ok = false;
  std::string message;
  std::vector<Eigen::VectorXd> samples;  // final sample set S of the cap (joint positions)
  GainSdpInput input;                    // the last SDP's data (M at the final samples)
  RateStages rate;                       // rate objective: the last solve
  PaperStage paper;                      // paper objective: the last solve
  Eigen::MatrixXd Y, Gamma_inv;          // optimum before back-off (Gamma_inv: paper only)
  double cap_violation_upper = 0.0;      // certified sup_q lambda_max(Y - W M(q) W)
  // Direct form: certified sup over the workspace of lambda_max(dM/dt + 2 alpha M - (Y + Y^T)), the
  // last search's (its alpha: the optimum's, or decay_proof's).
  double decay_violation_upper = 0.0;
  // Direct form with a designed cap margin: Y + Y^T - dM/dt - 2 alpha M(q) >= margin on the whole
  // workspace, proven in the last round for Y at alpha (0: no proof) on `boxes` boxes, which the
  // certification takes as its first proven rate.
  DecayProof decay_proof;
  // The last round's cut searches stopped at their time share, undecided (no cut was added for them).
  bool cuts_undecided = false;
  int cut_rounds = 0;
  int iterations = 0;                    // Ipopt iterations, all solves
  std::string status;                    // Ipopt status of the last solve
  double seconds = 0.0;
};
GainSdpResult SolveGainSdp(const RobotModel& model, const WorkspaceBounds& bounds,
                           const Eigen::VectorXd& omega, const DesignOptions& options);

// Certified lower bound of lambda_min([[Y + Y^T - zeta I, Y^T], [Y, Gamma_inv]]) (paper eq 9) for
// the given double numbers, by interval arithmetic (interval_linalg.h).
struct LmiCheck {
  bool certified = false;       // min_eigenvalue_lower > 0
  double min_eigenvalue_lower = 0.0;
  double min_eigenvalue = 0.0;  // double estimate
};
LmiCheck CertifyCardLmi(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& Gamma_inv, double zeta);

// Stage 3 of DesignGains.
struct GainCertification {
  bool certified = false;
  std::string message;
  Eigen::MatrixXd Y, X, Gamma, Gamma_inv;
  double alpha = 0.0;
  double backoff = 0.0;              // t of Y <- Y - t I [kg*m^2/s]
  double cap_margin = 0.0;           // certified lower bound of inf_q lambda_min(W M W - Y)
  // Direct form: certified lower bound of inf lambda_min(Y + Y^T - dM/dt - 2 alpha M) [kg*m^2/s].
  double decay_margin = 0.0;
  // Direct form: the SDP's last-round proof of the decay condition (GainSdpResult::decay_proof) was
  // taken as the first proven rate.
  bool decay_proof_taken = false;
  LmiCheck lmi;
  // The stated range of eig(Y M(q)^-1): LEigenvalueRange's extremes, widened in the direct form
  // (CertifyGains); the extremes themselves, attained at states, in L_attained_*.
  double L_eigenvalue_min = 0.0, L_eigenvalue_max = 0.0;
  double L_attained_min = 0.0, L_attained_max = 0.0;
  double ultimate_bound_per_kappa = 0.0;
  double seconds = 0.0;
};
GainCertification CertifyGains(const RobotModel& model, const WorkspaceBounds& bounds,
                               const Eigen::VectorXd& omega, const GainSdpResult& sdp,
                               const DesignOptions& options);

// Range of eig(Y M(q)^-1) over the q-box, found by local search (not certified: verify proves it).
void LEigenvalueRange(const RobotModel& model, const WorkspaceBounds& bounds,
                      const Eigen::MatrixXd& Y, double* min, double* max);

// kInfeasible: proven, from bounds whose searches converged; kNotCertifiable: no certificate, for the
// reason in DesignResult::message (among them searches that did not close within the time budget).
enum class DesignStatus { kCertified, kInfeasible, kNotCertifiable };
const char* ToString(DesignStatus status);

struct DesignResult {
  DesignStatus status = DesignStatus::kNotCertifiable;
  std::string message;             // why not certified (which constraint blocks, what would work)
  Certificate certificate;         // filled when certified
  WorkspaceBounds bounds;
  Eigen::VectorXd omega;           // per-joint caps used [rad/s]
  DesignForm form = DesignForm::kCard;
  std::vector<std::string> joint_names;  // the model's, for the summary
  double cap_mass_min = 0.0;       // certified lower bound of inf lambda_min(W M(q) W)
  bool cap_mass_converged = false; // its search converged (else the bound is loose, maybe <= 0)
  double omega_scale_needed = 0.0; // caps must be scaled by more than this for alpha > 0
  GainSdpResult sdp;
  GainCertification certification;
  double seconds_bounds = 0.0, seconds_sdp = 0.0, seconds_certification = 0.0, seconds_total = 0.0;
  // Set by DesignAndGate (design/gated_design.h) when the certificate states verify's figures for
  // alpha and the ultimate bound; the design's own are then certification.alpha (the M_* relaxation)
  // and certification.ultimate_bound_per_kappa.
  bool figures_from_verify = false;
};
DesignResult DesignGains(const RobotModel& model, const DesignOptions& options);

// The human summary the command prints on stdout.
std::string DesignSummary(const DesignResult& result);

}  // namespace wg2

#endif  // WG2_DESIGN_GAIN_DESIGN_H_
