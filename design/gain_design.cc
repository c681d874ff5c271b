#include "design/gain_design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "design/box_samples.h"
#include "design/branch_and_bound.h"
#include "design/interval_linalg.h"
#include "design/matrix_family.h"
#include "observer/format.h"
#include "observer/io/model_hash.h"
#include "observer/math/constants.h"
#include "observer/math/dense_eigen.h"
#include "observer/math/mass_matrix_eval.h"
#include "observer/stopwatch.h"

namespace wg2 {
namespace {

using Clock = std::chrono::steady_clock;

// Cutting planes: a violation of the cap above this (relative to omega lambda_max(M_*)) adds the
// worst q to the sample set; below it, the back-off absorbs it (it costs alpha about as much).
constexpr double kCutViolation = 1e-7;
// Ceres refinements from the best grid points of a violation search (its incumbent, and the cut
// it adds): on the PUMA 560's 4-D box two of them found a cap violation of -1e-9 where 40 find
// 3.1e-3 (a narrow peak between the grid points), so no cut was added and the search ran its whole
// share undecided; 64 take 0.05 s there, nothing beside the search's boxes.
constexpr int kViolationLocalStarts = 64;
// Back-off of Y beyond the certified violation, relative to omega lambda_max(M_*).
constexpr double kBackoffMargin = 1e-9;
constexpr int kBackoffAttempts = 8;
// alpha = (1 - eps) lambda_min(2Y - zeta I, M_*) / 2: the first eps, and its growth.
constexpr double kAlphaBackoff = 1e-6;
constexpr int kAlphaAttempts = 8;
// The direct form's rate: the back-offs alpha (1 - eps) tried, each proven or refused by a search
// (a larger one is no certificate worth having). The smallest first, which proves at once where
// the decay condition has room between the samples (WG2, the 3-DOF arms); then the largest, and
// down from it while the proofs close: at the optimum the condition is tight over a flat landscape
// on the PUMA 560, where 1e-6 .. 1e-2 took a share each (16 s) without closing and 1e-1 closed in
// 13 s.
constexpr double kDirectRateBackoffs[] = {1e-6, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
constexpr int kDirectRateAttempts = 6;
// With a designed cap margin, the SDP's last round proves the decay condition at this attempt's
// back-off (SolveGainSdp), and the certification refines from there (CertifyDirectRate) with
// as many boxes as that proof took, and at least this many.
constexpr int kDirectProvenFirst = 1;
constexpr long kMinRefinementBoxes = 256;
// The direct form's stated range of eig(L), widened by these below and above (CertifyGains). verify
// proves the stated max through lambda_min(M, Y) over the workspace, a pencil whose bound closes
// slowly: on the PUMA 560, 5% of room took 12591 cells (7 s of verify's 29), 10% 0.8 s; the min
// side is cheap.
constexpr double kDirectLRangeMarginBelow = 0.05;
constexpr double kDirectLRangeMarginAbove = 0.1;
static_assert(sizeof(kDirectRateBackoffs) / sizeof(kDirectRateBackoffs[0]) == kDirectRateAttempts);
// The cap search: find the worst q within a factor 2 (a cut need not be the worst point; a
// tighter search costs many boxes in 2-D valleys), near 0 to this scale.
constexpr double kCapSearchTol = 0.5;
// The proof after back-off: the search must resolve the margin (~kBackoffMargin) to reach max < 0.
constexpr double kCapProofTol = 0.1;
constexpr double kCapSearchScale = 1e-9;
// A cutting-plane round's searches get 1/this of the design's time left each.
constexpr int kCutSearchShares = 4;
// With a designed cap margin (DesignOptions::cap_margin), the direct form's cut search cuts a state
// whose true cap margin is below this share of the designed one, cap_margin inf lambda_min(W M W)
// (the designed cap is violated there by the rest); smaller shortfalls are left to the margin.
constexpr double kCapCutShare = 0.5;
// A cutting-plane round's stage 1 (direct form) starts on the segment from the last round's optimum to
// the interior point, at the first of these fractions towards the interior that is inside every block
// (SolveRateStages). Ipopt's path is sensitive to it: on the PUMA 560 the last round took 0.5 s from
// 5%, 25 s from 10% (the exact Hessian stalled in a restoration phase), about 13 s from 30%.
constexpr double kWarmStartSteps[] = {0.05, 0.1, 0.2, 0.4, 0.8};
// Velocity vertices the direct form's SDP writes at a new sample (SolveGainSdp).
constexpr int kVerticesPerSample = 4;
// The summary names --form direct when verify proves this many times the card relaxation's alpha.
constexpr double kLooseCardFactor = 1.5;
// The workspace bounds' share of the design's time budget; the rest is the SDP's and the
// certification's.
constexpr double kBoundsBudgetShare = 0.75;


// S_ij: the symmetric basis matrix of the entry (i, j), i >= j, of Y.
Eigen::MatrixXd Basis(int n, int i, int j) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  S(i, j) = 1.0;
  S(j, i) = 1.0;
  return S;
}

Eigen::MatrixXd SymmetricFrom(const Eigen::VectorXd& x, int offset, int n) {
  Eigen::MatrixXd Y(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) Y(i, j) = Y(j, i) = x(offset + PackedLowerIndex(i, j));
  }
  return Y;
}

Eigen::MatrixXd Sym(const Eigen::MatrixXd& a) { return 0.5 * (a + a.transpose()); }

Eigen::MatrixXd WeightedMass(const Eigen::MatrixXd& M, const Eigen::VectorXd& omega) {
  const Eigen::VectorXd s = omega.cwiseSqrt();
  return s.asDiagonal() * M * s.asDiagonal();
}

// The sizes of the gain SDPs of GainSdpInput: n joints, p = n(n+1)/2 entries of a symmetric n x n
// matrix (Y, Gamma_inv) stored by PackedLowerIndex.
struct SdpSizes {
  explicit SdpSizes(const GainSdpInput& in) : n(static_cast<int>(in.M_star.rows())), p(n * (n + 1) / 2) {}
  int n, p;
};

// Scales of GainSdpInput: Y / y_scale and alpha / alpha_scale are O(1).
struct Scales {
  double y = 1.0, alpha = 1.0, m = 1.0;
};
Scales ScalesOf(const GainSdpInput& in) {
  Scales s;
  s.m = LambdaMax(in.M_star);
  s.alpha = in.omega.maxCoeff();
  s.y = s.alpha * s.m;
  return s;
}

// min over the samples of lambda_min(cap_fraction W M_s W) / y_scale.
double SmallestCap(const GainSdpInput& in, const Scales& s) {
  double gamma = kInf;
  for (const Eigen::MatrixXd& M : in.M_samples) {
    gamma = std::min(gamma, in.cap_fraction * LambdaMin(WeightedMass(M, in.omega)) / s.y);
  }
  return gamma;
}

void AddCapBlocks(const GainSdpInput& in, const Scales& s, int y_offset, Sdp* sdp) {
  const int n = SdpSizes(in).n;
  for (std::size_t k = 0; k < in.M_samples.size(); ++k) {
    LmiBlock cap;
    cap.name = "cap" + std::to_string(k);
    cap.F0 = in.cap_fraction * WeightedMass(in.M_samples[k], in.omega) / s.y;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) cap.F.push_back({y_offset + PackedLowerIndex(i, j), -Basis(n, i, j)});
    }
    sdp->blocks.push_back(std::move(cap));
  }
}

// Stage 1 (alpha_floor < 0) or stage 2 of the rate objective, scaled. Variables: y (n(n+1)/2),
// alpha.
Sdp RateSdp(const GainSdpInput& in, const Scales& s, double alpha_floor_scaled) {
  const auto [n, p] = SdpSizes(in);
  const int a = p;  // index of alpha
  const bool stage2 = alpha_floor_scaled >= 0.0;
  Sdp sdp;
  sdp.c = Eigen::VectorXd::Zero(p + 1);
  const Eigen::MatrixXd M_hat = in.M_star / s.m;
  if (stage2) {
    const Eigen::MatrixXd M_inv = M_hat.inverse();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) sdp.c(PackedLowerIndex(i, j)) = -(M_inv * Basis(n, i, j)).trace() / n;
    }
  } else {
    sdp.c(a) = -1.0;
  }
  // The rate: the card's one block 2Y - zeta I - 2 alpha M_*, or the direct form's
  // 2Y - dM/dt(q_s, v_l) - 2 alpha M(q_s) at every sample s and velocity vertex l.
  const int size = n;  // a structured binding cannot be captured (C++17)
  auto add_rate = [&](std::string name, const Eigen::MatrixXd& F0, const Eigen::MatrixXd& M_scaled) {
    LmiBlock rate;
    rate.name = std::move(name);
    rate.F0 = F0;
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j <= i; ++j) rate.F.push_back({PackedLowerIndex(i, j), 2.0 * Basis(size, i, j)});
    }
    rate.F.push_back({a, -2.0 * M_scaled});
    sdp.blocks.push_back(std::move(rate));
  };
  if (in.Mdot_samples.empty()) {
    add_rate("rate", -(in.zeta / s.y) * Eigen::MatrixXd::Identity(n, n), M_hat);
  } else {
    for (std::size_t k = 0; k < in.M_samples.size(); ++k) {
      for (std::size_t l = 0; l < in.Mdot_samples[k].size(); ++l) {
        add_rate("rate" + std::to_string(k) + "_" + std::to_string(l), -in.Mdot_samples[k][l] / s.y,
                 in.M_samples[k] / s.m);
      }
    }
  }
  AddCapBlocks(in, s, 0, &sdp);
  if (stage2) {
    LmiBlock floor;
    floor.name = "alpha_floor";
    floor.F0 = Eigen::MatrixXd::Constant(1, 1, -alpha_floor_scaled);
    floor.F.push_back({a, Eigen::MatrixXd::Ones(1, 1)});
    sdp.blocks.push_back(std::move(floor));
  }
  return sdp;
}

// A strictly feasible point of stage 1: Y = gamma I below every sampled cap, alpha low enough.
Eigen::VectorXd RateInterior(const GainSdpInput& in, const Scales& s) {
  const auto [n, p] = SdpSizes(in);
  const Eigen::MatrixXd M_hat = in.M_star / s.m;
  const double gamma = 0.5 * SmallestCap(in, s);
  // lambda_min of the rate blocks at alpha = 0, and the extreme eigenvalues of their M.
  double slack = 2.0 * gamma - in.zeta / s.y;  // 2Y - zeta I
  double m_hi = LambdaMax(M_hat), m_lo = LambdaMin(M_hat);
  if (!in.Mdot_samples.empty()) {
    slack = kInf;
    m_hi = 0.0;
    m_lo = kInf;
    for (std::size_t k = 0; k < in.M_samples.size(); ++k) {
      for (const Eigen::MatrixXd& D : in.Mdot_samples[k]) {
        slack = std::min(slack, 2.0 * gamma - LambdaMax(D) / s.y);
      }
      m_hi = std::max(m_hi, LambdaMax(in.M_samples[k]) / s.m);
      m_lo = std::min(m_lo, LambdaMin(in.M_samples[k]) / s.m);
    }
  }
  const double alpha = slack > 0.0 ? slack / (4.0 * m_hi) : slack / m_lo;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p + 1);
  for (int i = 0; i < n; ++i) x(PackedLowerIndex(i, i)) = gamma;
  x(p) = alpha;
  return x;
}

}  // namespace

const char* ToString(DesignObjective objective) {
  return objective == DesignObjective::kRate ? "rate" : "paper";
}

const char* ToString(DesignForm form) { return form == DesignForm::kCard ? "card" : "direct"; }

const char* ToString(DesignStatus status) {
  switch (status) {
    case DesignStatus::kCertified: return "certified";
    case DesignStatus::kInfeasible: return "infeasible";
    case DesignStatus::kNotCertifiable: return "not certifiable";
  }
  return "?";
}

bool DesignOptions::IsValid(int dof, std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (omega_max.size() != 1 && static_cast<int>(omega_max.size()) != dof) {
    return fail("omega_max: expected 1 or " + std::to_string(dof) + " values, got " +
                std::to_string(omega_max.size()));
  }
  for (double w : omega_max) {
    if (!(w > 0.0 && w <= kMaxOmegaMax)) return fail("omega_max: every value must be positive and at most 1e9 rad/s");
  }
  if (!(tol > 0.0 && tol < 1.0)) return fail("tol: must be in (0, 1)");
  if (!(threads >= 1 && threads <= kMaxThreads)) {
    return fail("threads: must be in [1, " + std::to_string(kMaxThreads) + "]");
  }
  if (form == DesignForm::kDirect && objective != DesignObjective::kRate) {
    return fail("form: 'direct' is designed with the objective 'rate' (maximize alpha)");
  }
  if (!(cap_margin >= 0.0 && cap_margin <= 0.5)) return fail("cap_margin: must be in [0, 0.5]");
  if (cap_margin > 0.0 && form != DesignForm::kDirect) {
    return fail("cap_margin: a designed margin below the cap is the direct form's (the card's cap is proven "
                "on M's certified bounds)");
  }
  if (!(time_budget_seconds > 0.0) || !std::isfinite(time_budget_seconds)) {
    return fail("time_budget: must be positive and finite");
  }
  return true;
}

RateStages SolveRateStages(const GainSdpInput& in, const IpoptOptions& options, const Eigen::VectorXd* warm) {
  RateStages out;
  const Scales s = ScalesOf(in);
  const auto [n, p] = SdpSizes(in);
  Sdp stage1 = RateSdp(in, s, -1.0);
  const Eigen::VectorXd interior = RateInterior(in, s);
  stage1.x0 = interior;
  if (warm != nullptr && warm->size() == interior.size()) {
    // The point nearest `warm` on its segment to the interior point (x0 = (1 - theta) warm + theta
    // interior) that keeps every block's lambda_min at theta / 2 of the interior point's or more (F is
    // affine: F(x0) = (1 - theta) F(warm) + theta F(interior)).
    std::vector<double> room;
    for (const LmiBlock& block : stage1.blocks) room.push_back(LambdaMin(block.Evaluate(interior)));
    for (const double theta : kWarmStartSteps) {
      const Eigen::VectorXd x0 = (1.0 - theta) * *warm + theta * interior;
      bool inside = true;
      for (std::size_t b = 0; b < stage1.blocks.size() && inside; ++b) {
        inside = LambdaMin(stage1.blocks[b].Evaluate(x0)) >= 0.5 * theta * room[b];
      }
      if (inside) {
        stage1.x0 = x0;
        out.warm_started = true;
        break;
      }
    }
  }
  IpoptOptions stage_options = options;
  stage_options.label = "stage 1 (maximize alpha)";
  out.stage1 = SolveSdpWithIpopt(stage1, stage_options);
  if (!out.stage1.ok) return out;
  const double alpha_star = out.stage1.x(p);
  out.alpha_star = alpha_star * s.alpha;
  const double floor = kStage2AlphaFraction * alpha_star;
  out.alpha_floor = floor * s.alpha;
  Sdp stage2 = RateSdp(in, s, std::max(floor, 0.0));
  // Start between the stage-1 optimum and the interior point, just above the alpha floor.
  const double gap = alpha_star - interior(p);
  const double theta = gap > 0.0 ? std::min(0.5, 0.5 * (alpha_star - floor) / gap) : 0.0;
  stage2.x0 = (1.0 - theta) * out.stage1.x + theta * interior;
  if (floor < 0.0) {
    // alpha* <= 0: nothing to widen; stage 2 keeps stage 1's point.
    out.stage2 = out.stage1;
  } else {
    stage_options.label = "stage 2 (widen the bandwidth at that alpha)";
    out.stage2 = SolveSdpWithIpopt(stage2, stage_options);
  }
  if (!out.stage2.ok) return out;
  out.Y = Sym(SymmetricFrom(out.stage2.x, 0, n) * s.y);
  out.alpha = out.stage2.x(p) * s.alpha;
  out.trace = (in.M_star.inverse() * out.Y).trace();
  out.ok = true;
  return out;
}

PaperStage SolvePaperStage(const GainSdpInput& in, const IpoptOptions& options) {
  PaperStage out;
  const Scales s = ScalesOf(in);
  const auto [n, p] = SdpSizes(in);
  const int t = 2 * p;  // variables: y (p), g (p), t
  Sdp sdp;
  sdp.c = Eigen::VectorXd::Zero(2 * p + 1);
  sdp.c(t) = -1.0;
  LmiBlock lmi;
  lmi.name = "lmi";
  lmi.F0 = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  lmi.F0.topLeftCorner(n, n) = -(in.zeta / s.y) * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      const Eigen::MatrixXd S = Basis(n, i, j);
      Eigen::MatrixXd Fy = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      Fy.topLeftCorner(n, n) = 2.0 * S;
      Fy.topRightCorner(n, n) = S;
      Fy.bottomLeftCorner(n, n) = S;
      lmi.F.push_back({PackedLowerIndex(i, j), Fy});
      Eigen::MatrixXd Fg = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      Fg.bottomRightCorner(n, n) = S;
      lmi.F.push_back({p + PackedLowerIndex(i, j), Fg});
    }
  }
  lmi.F.push_back({t, -Eigen::MatrixXd::Identity(2 * n, 2 * n)});
  sdp.blocks.push_back(std::move(lmi));
  AddCapBlocks(in, s, 0, &sdp);
  LmiBlock bound;
  bound.name = "gamma_inv_bound";
  bound.F0 = WeightedMass(in.M_star, in.omega) / s.y;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) bound.F.push_back({p + PackedLowerIndex(i, j), -Basis(n, i, j)});
  }
  sdp.blocks.push_back(std::move(bound));
  // Interior start: Y = gamma I, Gamma^-1 = gamma_g I, t below lambda_min of the LMI.
  const double gamma = 0.5 * SmallestCap(in, s);
  const double gamma_g = 0.5 * LambdaMin(WeightedMass(in.M_star, in.omega)) / s.y;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * p + 1);
  for (int i = 0; i < n; ++i) {
    x0(PackedLowerIndex(i, i)) = gamma;
    x0(p + PackedLowerIndex(i, i)) = gamma_g;
  }
  const double lmin = LambdaMin(sdp.blocks[0].Evaluate(x0));
  x0(t) = lmin - 0.1 * (std::fabs(lmin) + 1e-6);
  sdp.x0 = x0;
  out.solution = SolveSdpWithIpopt(sdp, options);
  if (!out.solution.ok) return out;
  out.Y = Sym(SymmetricFrom(out.solution.x, 0, n) * s.y);
  out.Gamma_inv = Sym(SymmetricFrom(out.solution.x, p, n) * s.y);
  out.margin = out.solution.x(t) * s.y;
  out.ok = true;
  return out;
}

namespace {

// Initial samples of the cap: 3 points (faces and centre) per coordinate M depends on, 2 when
// there are more than 3 such coordinates, plus the centre.
std::vector<Eigen::VectorXd> InitialSamples(const WorkspaceBounds& bounds) {
  const Eigen::VectorXd centre = 0.5 * (bounds.q_lo + bounds.q_hi);
  const int d = static_cast<int>(bounds.dependent.size());
  std::vector<Eigen::VectorXd> samples;
  if (d == 0) return {centre};
  const int g = d <= 3 ? 3 : 2;
  long total = 1;
  for (int s = 0; s < d && total < 4096; ++s) total *= g;
  for (long index = 0; index < total; ++index) {
    Eigen::VectorXd q = centre;
    long rest = index;
    for (int s = 0; s < d; ++s) {
      const int k = bounds.dependent[s];
      const int i = static_cast<int>(rest % g);
      rest /= g;
      q(k) = bounds.q_lo(k) + (bounds.q_hi(k) - bounds.q_lo(k)) * i / (g - 1);
    }
    samples.push_back(q);
  }
  if (g == 2) samples.push_back(centre);
  return samples;
}

// What a search for a violation is for: a cut (it stops once it has found a state violated beyond
// kCutViolation, typically one from the local search of its first round, or proven that none is) or
// a proof (to rel_tol).
enum class ViolationSearch { kCut, kProof };

// The options of a search for the violation of a condition `lambda_max(...) <= 0` at Y's scale: it
// stops once the condition is proven (upper < 0), or the violation is pinned down to rel_tol, or, for
// a cut, once a state violates it beyond kCutViolation.
BranchAndBoundOptions ViolationSearchOptions(const char* label, double y_scale, const DesignOptions& options,
                                             double rel_tol, ViolationSearch purpose) {
  BranchAndBoundOptions o;
  o.rel_tol = rel_tol;
  o.scale = kCapSearchScale * y_scale;
  o.prove_below = 0.0;
  if (purpose == ViolationSearch::kCut) {
    // A cut is decided at kCutViolation either way: the back-off absorbs a violation below it.
    o.refute_above = kCutViolation * y_scale;
    o.prove_below = kCutViolation * y_scale;
  }
  o.time_budget_seconds = options.time_budget_seconds;
  // A proof can take minutes on a 6-DOF arm: it reports; a cut search is decided in its first boxes
  // when it cuts, and its round's line says how it ended.
  o.progress = options.progress && purpose == ViolationSearch::kProof;
  o.threads = options.threads;
  o.label = label;
  o.local_starts = kViolationLocalStarts;
  return o;
}

// Certified sup_q lambda_max(Y - W M(q) W) over the q-box, and the worst q found.
BranchAndBoundResult SearchCapViolation(const RobotModel& model, const WorkspaceBounds& bounds,
                                        const Eigen::VectorXd& omega, const Eigen::MatrixXd& Y,
                                        const BranchAndBoundOptions& search) {
  AffineMassFamily family(model, Y, -1.0, omega);
  return MaximizeLambdaMax(family, bounds.q_lo, bounds.q_hi, bounds.dependent, search);
}

// The direct form's decay condition fails where lambda_max(dM/dt(q, v) + 2 alpha M(q) - (Y + Y^T))
// > 0: its certified sup over the q-box and the velocity vertices, and the worst q found.
BranchAndBoundResult SearchDecayViolation(const RobotModel& model, const WorkspaceBounds& bounds,
                                          const Eigen::MatrixXd& Y, double alpha,
                                          const BranchAndBoundOptions& search) {
  const int n = model.dof();
  // 2 alpha M = sigma W M W with W = sqrt(|2 alpha|) I.
  auto mass = std::make_unique<AffineMassFamily>(model, -(Y + Y.transpose()), alpha >= 0.0 ? 1.0 : -1.0,
                                                 Eigen::VectorXd::Constant(n, std::fabs(2.0 * alpha)));
  std::unique_ptr<MatrixFamily> family;
  if (bounds.dependent.empty()) {
    family = std::move(mass);  // M constant: dM/dt = 0
  } else {
    family = std::make_unique<SumFamily>(std::make_unique<MdotFamily>(model, bounds.dependent),
                                         std::move(mass));
  }
  return MaximizeLambdaMax(*family, bounds.q_lo, bounds.q_hi, bounds.dependent, search);
}

// dM/dt(q, v) at every vertex v of the velocity box (the members of MdotFamily: +-v over half of them).
std::vector<Eigen::MatrixXd> MdotAtVertices(MdotFamily& mdot, const Eigen::VectorXd& q,
                                            const std::vector<int>& dependent) {
  if (mdot.count() == 0) return {Eigen::MatrixXd::Zero(q.size(), q.size())};
  return mdot.Evaluate(q, dependent, false).values;
}

// Smallest eigenvalue of the pencil (A, B), B positive definite.
double PencilMin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  GeneralizedSymmetricEigenSolver eig = GeneralizedSymmetricEigen(Sym(A), Sym(B), Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

// The direct form's rate of Y at q: min over the velocity vertices v of lambda_min(2Y - dM/dt(q, v), 2M(q)),
// the largest alpha with Y + Y^T - dM/dt - 2 alpha M(q) >= 0 there.
double DirectRateAt(MassMatrixDouble& mass, MdotFamily& mdot, const Eigen::MatrixXd& Y, const Eigen::VectorXd& q,
                    const std::vector<int>& dependent) {
  Eigen::MatrixXd M;
  mass.Evaluate(q, &M, nullptr);
  double rate = kInf;
  for (const Eigen::MatrixXd& D : MdotAtVertices(mdot, q, dependent)) {
    rate = std::min(rate, PencilMin(2.0 * Y - D, 2.0 * Sym(M)));
  }
  return rate;
}

// The smallest DirectRateAt over the samples: where the certification's alpha starts.
double SampledDirectRate(MassMatrixDouble& mass, MdotFamily& mdot, const Eigen::MatrixXd& Y,
                         const std::vector<Eigen::VectorXd>& samples, const std::vector<int>& dependent) {
  double rate = kInf;
  for (const Eigen::VectorXd& q : samples) rate = std::min(rate, DirectRateAt(mass, mdot, Y, q, dependent));
  return rate;
}

// `options` with the time budget that is left of it `start` ago (0 when spent: a search then
// stops after its first box, with bounds that are valid but loose).
DesignOptions RemainingOf(const DesignOptions& options, Clock::time_point start) {
  DesignOptions rest = options;
  rest.time_budget_seconds = std::max(0.0, options.time_budget_seconds - SecondsSince(start));
  return rest;
}

// The same with 1/`shares` of what is left: for one of several searches in turn, so that one that
// cannot decide leaves time to those after it (the last of them gets all that is left).
DesignOptions ShareOf(const DesignOptions& options, Clock::time_point start, int shares) {
  DesignOptions rest = RemainingOf(options, start);
  rest.time_budget_seconds /= std::max(1, shares);
  return rest;
}

// Ipopt's options with its CPU time bounded by what is left of the design's budget (at least a
// second: a solve that cannot finish says so with its status, Maximum_CpuTime_Exceeded).
IpoptOptions IpoptWithin(const DesignOptions& options, Clock::time_point start) {
  IpoptOptions ipopt = options.ipopt;
  ipopt.max_seconds = std::min(ipopt.max_seconds, std::max(1.0, RemainingOf(options, start).time_budget_seconds));
  return ipopt;
}

double Distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

GainSdpResult SolveGainSdp(const RobotModel& model, const WorkspaceBounds& bounds,
                           const Eigen::VectorXd& omega, const DesignOptions& options) {
  const Clock::time_point start = Clock::now();
  GainSdpResult result;
  result.samples = InitialSamples(bounds);
  MassMatrixDouble mass(model);
  result.input.zeta = bounds.zeta.upper;
  result.input.M_star = bounds.M_star;
  result.input.omega = omega;
  const double y_scale = omega.maxCoeff() * LambdaMax(bounds.M_star);
  const bool direct = options.form == DesignForm::kDirect;
  const bool cap_margin = direct && options.cap_margin > 0.0;
  if (cap_margin) result.input.cap_fraction = 1.0 - options.cap_margin;
  // inf lambda_min(W M(q) W) >= min_i w_i m_min: the scale of the designed cap margin.
  const double cap_floor = std::max(0.0, (Interval(omega.minCoeff()) * Interval(bounds.m_min)).lower());
  MdotFamily mdot(model, bounds.dependent);
  // Direct form: the velocity vertices written at each sample. All 2^d of them at every sample is
  // 2^d blocks per sample (a 6-DOF arm: 32, over a thousand blocks for Ipopt); a sample starts with
  // the kVerticesPerSample whose dM/dt is largest, and the certified search's worst state adds its
  // vertex (a cutting plane in the velocity as in q).
  std::vector<std::vector<int>> members;
  auto initial_members = [&](const Eigen::VectorXd& q) {
    const std::vector<Eigen::MatrixXd> all = MdotAtVertices(mdot, q, bounds.dependent);
    std::vector<int> order(all.size());
    for (std::size_t l = 0; l < all.size(); ++l) order[l] = static_cast<int>(l);
    std::vector<double> size(all.size());
    for (std::size_t l = 0; l < all.size(); ++l) size[l] = LambdaMax(all[l]);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
    if (static_cast<int>(order.size()) > kVerticesPerSample) order.resize(kVerticesPerSample);
    std::sort(order.begin(), order.end());
    return order;
  };
  if (direct) {
    for (const Eigen::VectorXd& q : result.samples) members.push_back(initial_members(q));
  }
  for (int round = 1; round <= options.max_cut_rounds; ++round) {
    result.cut_rounds = round;
    result.input.M_samples.clear();
    result.input.Mdot_samples.clear();
    for (const Eigen::VectorXd& q : result.samples) {
      Eigen::MatrixXd M;
      mass.Evaluate(q, &M, nullptr);
      result.input.M_samples.push_back(Sym(M));
    }
    for (std::size_t k = 0; direct && k < result.samples.size(); ++k) {
      const std::vector<Eigen::MatrixXd> all = MdotAtVertices(mdot, result.samples[k], bounds.dependent);
      std::vector<Eigen::MatrixXd> chosen;
      for (int l : members[k]) chosen.push_back(all[l]);
      result.input.Mdot_samples.push_back(std::move(chosen));
    }
    IpoptOptions ipopt = IpoptWithin(options, start);
    if (options.progress) {
      std::size_t decay_blocks = 0;
      for (const auto& at_sample : result.input.Mdot_samples) decay_blocks += at_sample.size();
      const std::string rate_blocks =
          direct ? std::to_string(decay_blocks) + " decay blocks (samples x velocity vertices)"
                 : (options.objective == DesignObjective::kRate ? "the card's rate block" : "the card's LMI");
      std::fprintf(stderr, "[sdp] round %d: Ipopt on %zu samples: %zu cap blocks, %s\n", round,
                   result.samples.size(), result.samples.size(), rate_blocks.c_str());
      ipopt.on_progress = [round](const SdpIteration& it) {
        std::fprintf(stderr, "[sdp] round %d, %s: Ipopt iteration %d, objective %.6g, infeasibility %.2g, %.1f s\n",
                     round, it.label.c_str(), it.iteration, it.objective, it.infeasibility, it.seconds);
      };
    }
    if (options.objective == DesignObjective::kRate) {
      // The direct form starts near the last round's stage-1 optimum (the same variables, feasible for
      // all but the new cuts): its SDP has a block per sample and velocity vertex, which Ipopt took 2 to
      // 13 s a round to solve from the interior point on the PUMA 560 and 0.5 to 1.3 s from there. The
      // card's few blocks solve fastest from the interior point (WG2: 110 ms against 138 ms warm).
      const Eigen::VectorXd warm = direct && result.rate.stage1.ok ? result.rate.stage1.x : Eigen::VectorXd();
      result.rate = SolveRateStages(result.input, ipopt, warm.size() > 0 ? &warm : nullptr);
      result.iterations += result.rate.stage1.iterations + result.rate.stage2.iterations;
      // The status of the stage that ended the solve: stage 2 runs only after stage 1 succeeded.
      const bool in_stage2 = result.rate.stage1.ok;
      result.status = in_stage2 ? result.rate.stage2.status : result.rate.stage1.status;
      if (!result.rate.ok) {
        result.message = std::string("Ipopt did not solve the SDP (") + (in_stage2 ? "stage 2" : "stage 1") +
                         ", " + result.status + ")";
        break;
      }
      result.Y = result.rate.Y;
    } else {
      ipopt.label = "the paper's objective";
      result.paper = SolvePaperStage(result.input, ipopt);
      result.iterations += result.paper.solution.iterations;
      result.status = result.paper.solution.status;
      if (!result.paper.ok) {
        result.message = "Ipopt did not solve the SDP (" + result.status + ")";
        break;
      }
      result.Y = result.paper.Y;
      result.Gamma_inv = result.paper.Gamma_inv;
    }
    int added = 0;
    // Adds the cut (q, member: the velocity vertex's, or -1) unless it is sampled already.
    auto add_cut = [&](const Eigen::VectorXd& cut, int member) {
      int same = -1;
      for (std::size_t k = 0; k < result.samples.size(); ++k) {
        if (Distance(result.samples[k], cut) <= 1e-12 * (1.0 + cut.cwiseAbs().maxCoeff())) same = static_cast<int>(k);
      }
      if (same < 0) {
        result.samples.push_back(cut);
        if (direct) members.push_back(initial_members(cut));
        same = static_cast<int>(result.samples.size()) - 1;
        ++added;
      }
      if (direct && member >= 0 &&
          std::find(members[same].begin(), members[same].end(), member) == members[same].end()) {
        members[same].push_back(member);
        std::sort(members[same].begin(), members[same].end());
        ++added;
      }
    };
    // A search cuts at its worst state when that state violates the condition beyond what the
    // certification absorbs (its refute_above), whatever stopped it.
    auto cuts_at = [](const BranchAndBoundResult& r, double threshold) {
      return !(r.stop == BoundStop::kProved || r.lower <= threshold);
    };
    auto report = [&](const char* what, const BranchAndBoundResult& r) {
      if (!options.progress) return;
      std::fprintf(stderr, "[sdp] round %d: %s in [%.3g, %.3g] (%s, %ld boxes)\n", round, what, r.lower, r.upper,
                   ToString(r.stop), r.boxes);
    };
    result.decay_proof = DecayProof{};
    BranchAndBoundOptions cap_options = ViolationSearchOptions("cap", y_scale, ShareOf(options, start, kCutSearchShares),
                                                               kCapSearchTol, ViolationSearch::kCut);
    BranchAndBoundResult cap;
    if (cap_margin) {
      // With a designed cap margin both conditions are decided on the true workspace, each first
      // screened (the local search and the root box), and proven only once no screen cuts: the
      // proofs are needed in the last round only (PUMA 560: 8 s a round saved on the cap, and a
      // 20 s search that could not decide the decay condition at the optimum's alpha).
      // The cap: proven (sup < 0, which the certification then takes as it is, so Y stays the SDP's),
      // or cut at a state where less than kCapCutShare of the margin is left.
      cap_options.prove_below = 0.0;
      cap_options.refute_above = -kCapCutShare * options.cap_margin * cap_floor;
      const long cap_max_boxes = cap_options.max_boxes;
      cap_options.max_boxes = 1;
      cap = SearchCapViolation(model, bounds, omega, result.Y, cap_options);
      report("cap screen: max lambda(Y - W M W)", cap);
      if (cuts_at(cap, cap_options.refute_above)) add_cut(cap.argmax, -1);
      // The decay condition at the optimum's alpha: a state beyond kCutViolation is a cut.
      BranchAndBoundOptions decay_options = ViolationSearchOptions(
          "decay", y_scale, ShareOf(options, start, kCutSearchShares), kCapSearchTol, ViolationSearch::kCut);
      decay_options.max_boxes = 1;
      BranchAndBoundResult decay = SearchDecayViolation(model, bounds, result.Y, result.rate.alpha, decay_options);
      report("decay screen: max lambda(dM/dt + 2 alpha M - Y - Y^T)", decay);
      if (cuts_at(decay, decay_options.refute_above)) add_cut(decay.argmax, mdot.count() == 0 ? -1 : decay.argmax_member);
      if (added == 0) {
        cap_options.max_boxes = cap_max_boxes;
        cap_options.time_budget_seconds = ShareOf(options, start, kCutSearchShares).time_budget_seconds;
        cap = SearchCapViolation(model, bounds, omega, result.Y, cap_options);
        report("cap: max lambda(Y - W M W)", cap);
        if (cuts_at(cap, cap_options.refute_above)) add_cut(cap.argmax, -1);
      }
      // The decay condition where the certification starts (CertifyDirectRate): the samples' rate
      // backed off by kDirectRateBackoffs[kDirectProvenFirst], on the whole workspace. A state where
      // it fails is a cut (the samples miss a rate that far below theirs); the proof is handed on.
      const double alpha = added == 0 && cap.stop == BoundStop::kProved
                               ? SampledDirectRate(mass, mdot, result.Y, result.samples, bounds.dependent) *
                                     (1.0 - kDirectRateBackoffs[kDirectProvenFirst])
                               : 0.0;
      bool decay_proof_undecided = false;
      if (alpha > 0.0) {
        decay_options = ViolationSearchOptions("decay", y_scale, ShareOf(options, start, kCutSearchShares),
                                               kCapProofTol, ViolationSearch::kProof);
        decay_options.refute_above = kCutViolation * y_scale;
        decay = SearchDecayViolation(model, bounds, result.Y, alpha, decay_options);
        report("decay at the certification's first alpha: max lambda(dM/dt + 2 alpha M - Y - Y^T)", decay);
        if (decay.stop == BoundStop::kProved) {
          result.decay_proof = DecayProof{alpha, -decay.upper, decay.boxes};
        } else if (cuts_at(decay, decay_options.refute_above)) {
          add_cut(decay.argmax, mdot.count() == 0 ? -1 : decay.argmax_member);
        }
        decay_proof_undecided = decay.stop == BoundStop::kBudget;
      }
      result.decay_violation_upper = decay.upper;
      // Undecided: a proof that ran out of its share (a one-box screen always stops so).
      result.cuts_undecided = added == 0 && (cap.stop == BoundStop::kBudget || decay_proof_undecided);
    } else {
      // A cut search that cannot decide within its share (a violation below the cut threshold that
      // the bounds cannot resolve) adds no cut: the certification's back-off takes what is left.
      cap = SearchCapViolation(model, bounds, omega, result.Y, cap_options);
      // The cuts of this round: the worst state of each condition that is violated beyond what the
      // back-off absorbs (the cap's, and the direct form's decay condition).
      if (cuts_at(cap, cap_options.refute_above)) add_cut(cap.argmax, -1);
      bool decay_undecided = false;
      if (direct) {
        const BranchAndBoundResult decay =
            SearchDecayViolation(model, bounds, result.Y, result.rate.alpha,
                                 ViolationSearchOptions("decay", y_scale, ShareOf(options, start, kCutSearchShares),
                                                        kCapSearchTol, ViolationSearch::kCut));
        result.decay_violation_upper = decay.upper;
        decay_undecided = decay.stop == BoundStop::kBudget;
        report("decay: max lambda(dM/dt + 2 alpha M - Y - Y^T)", decay);
        if (cuts_at(decay, kCutViolation * y_scale)) add_cut(decay.argmax, mdot.count() == 0 ? -1 : decay.argmax_member);
      }
      result.cuts_undecided = decay_undecided || cap.stop == BoundStop::kBudget;
      report("cap: max lambda(Y - W M W)", cap);
    }
    result.cap_violation_upper = cap.upper;
    if (options.progress) {
      const double ipopt_seconds = options.objective == DesignObjective::kRate
                                       ? result.rate.stage1.seconds +
                                             (result.rate.alpha_floor < 0.0 ? 0.0 : result.rate.stage2.seconds)
                                       : result.paper.solution.seconds;
      std::fprintf(stderr, "[sdp] round %d: %zu samples, %s, %d cuts; Ipopt %.1f s, %.1f s since the SDP began\n",
                   round, result.samples.size(), result.status.c_str(), added, ipopt_seconds, SecondsSince(start));
    }
    // None left (or only states already sampled: the solver's own tolerance): the back-off takes it,
    // and needs the violation's bound to the search tolerance, which a cut search stops short of
    // (refuted, or proven below the cut threshold but not below 0).
    if (added == 0) {
      if (cap.stop == BoundStop::kRefuted || (cap.stop == BoundStop::kProved && cap.upper >= 0.0)) {
        result.cap_violation_upper =
            SearchCapViolation(model, bounds, omega, result.Y,
                               ViolationSearchOptions("cap", y_scale, ShareOf(options, start, kCutSearchShares),
                                                      kCapSearchTol, ViolationSearch::kProof))
                .upper;
      }
      result.ok = true;
      break;
    }
  }
  if (!result.ok && result.message.empty()) {
    result.message = "the cutting planes did not converge in " +
                     std::to_string(options.max_cut_rounds) + " rounds";
  }
  result.seconds = SecondsSince(start);
  return result;
}

LmiCheck CertifyCardLmi(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& Gamma_inv, double zeta) {
  const Eigen::Index n = Y.rows();
  IntervalMatrix P(2 * n, 2 * n);
  Eigen::MatrixXd P_double(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const Interval top = Interval(Y(i, j)) + Interval(Y(j, i)) -
                           (i == j ? Interval(zeta) : Interval(0.0));
      P(i, j) = top;
      P(i, n + j) = Interval(Y(j, i));  // Y^T
      P(n + i, j) = Interval(Y(i, j));
      P(n + i, n + j) = Interval(Gamma_inv(i, j));
      P_double(i, j) = Y(i, j) + Y(j, i) - (i == j ? zeta : 0.0);
      P_double(i, n + j) = Y(j, i);
      P_double(n + i, j) = Y(i, j);
      P_double(n + i, n + j) = Gamma_inv(i, j);
    }
  }
  LmiCheck check;
  check.min_eigenvalue_lower = LambdaMinLower(P);
  check.min_eigenvalue = LambdaMin(Sym(P_double));
  check.certified = check.min_eigenvalue_lower > 0.0;
  return check;
}

namespace {

// Certified lambda_min of 2Y - zeta I - 2 alpha M_* (the decay-rate inequality) from the doubles.
double RateMarginLower(const Eigen::MatrixXd& Y, double zeta, double alpha,
                       const Eigen::MatrixXd& M_star) {
  const Eigen::Index n = Y.rows();
  IntervalMatrix A(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      A(i, j) = Interval(Y(i, j)) + Interval(Y(j, i)) - (i == j ? Interval(zeta) : Interval(0.0)) -
                Interval(2.0) * Interval(alpha) * Interval(M_star(i, j));
    }
  }
  return LambdaMinLower(A);
}

// Certified lambda_min of Gamma - 2 alpha X^T M_* X.
double GammaMarginLower(const Eigen::MatrixXd& Gamma, const Eigen::MatrixXd& X, double alpha,
                        const Eigen::MatrixXd& M_star) {
  const IntervalMatrix Xi = ToInterval(X);
  const IntervalMatrix XtMX = Xi.transpose().lazyProduct(ToInterval(M_star).lazyProduct(Xi));
  const IntervalMatrix A = ToInterval(Gamma) - XtMX * (Interval(2.0) * Interval(alpha));
  return LambdaMinLower(A);
}

}  // namespace

namespace {

// The figures of certified gains for the reader: the L range, and the ultimate bound through cond(X).
void FinishCertification(const RobotModel& model, const WorkspaceBounds& bounds, GainCertification* cert) {
  LEigenvalueRange(model, bounds, cert->Y, &cert->L_eigenvalue_min, &cert->L_eigenvalue_max);
  cert->L_attained_min = cert->L_eigenvalue_min;
  cert->L_attained_max = cert->L_eigenvalue_max;
  SingularValueDecomposition svd = Svd(cert->X);
  const Eigen::Index n = cert->X.rows();
  const double cond = svd.singularValues()(0) / svd.singularValues()(n - 1);
  cert->ultimate_bound_per_kappa = std::sqrt(LambdaMax(bounds.M_star) / bounds.m_min) * cond / cert->alpha;
}

// The direct form's rate for the backed-off Y (docs/design.md): the smallest rate of the pencils
// (2Y - dM/dt(q_s, v), 2 M(q_s)) over the SDP's samples and the velocity vertices, backed off by
// (1 - eps) for eps in kDirectRateBackoffs, and lowered to the pencil's rate at the worst state a
// failed proof finds; the largest alpha for which the branch-and-bound proves
// dM/dt + 2 alpha M - (Y + Y^T) < 0 over the whole workspace is kept. Then
// Gamma = 2 alpha X^T M_lo X with M_lo = (1 - kDirectGammaMargin) m_min I <= M(q), so that
// X^T (Y + Y^T - dM/dt) X >= 2 alpha X^T M(q) X >= Gamma: eq 8.
// A proof the SDP's last round made for this Y (GainSdpResult::decay_proof, with a designed cap
// margin) is taken as the attempt at kDirectRateBackoffs[kDirectProvenFirst]; the smallest back-off
// is then tried with kMinRefinementBoxes, and those below the handed one down from it with the boxes
// that proof took (at least kMinRefinementBoxes) each, so that one that cannot close costs no more
// than the proof did (PUMA 560: 7 s, where a time share was 20 s); with
// DesignOptions::rate_restated_by_verify only the smallest.
void CertifyDirectRate(const RobotModel& model, const WorkspaceBounds& bounds, const GainSdpResult& sdp,
                       const DesignOptions& options, GainCertification* cert) {
  const Clock::time_point start = Clock::now();
  if (!(bounds.m_min > 0.0)) {  // M_lo = 0.99 m_min I must be positive definite for Gamma > 0
    cert->message = "no positive lower bound of lambda_min(M(q)) was certified (m_min " +
                    FormatNumber(bounds.m_min) + "), which the direct form's Gamma = 2 alpha X^T M_lo X needs";
    return;
  }
  const Eigen::MatrixXd& Y = cert->Y;
  const double y_scale = sdp.input.omega.maxCoeff() * LambdaMax(bounds.M_star);
  MdotFamily mdot(model, bounds.dependent);
  MassMatrixDouble mass(model);
  const double sampled = SampledDirectRate(mass, mdot, Y, sdp.samples, bounds.dependent);  // the smallest over the samples
  bool proven = false;
  double best = 0.0;                     // the largest alpha proven
  double alpha = sampled;                // the last one tried
  Eigen::VectorXd worst;                 // the state that lowered alpha last
  double worst_rate = kInf;              // the gains' rate there (double)
  long max_boxes = BranchAndBoundOptions{}.max_boxes;
  const bool handed = sdp.decay_proof.alpha > 0.0 && Y == sdp.Y &&
                      sdp.decay_proof.alpha == sampled * (1.0 - kDirectRateBackoffs[kDirectProvenFirst]);
  if (handed) {
    proven = true;
    alpha = best = sdp.decay_proof.alpha;
    cert->decay_margin = sdp.decay_proof.margin;
    cert->decay_proof_taken = true;
    max_boxes = std::max(sdp.decay_proof.boxes, kMinRefinementBoxes);
  }
  for (int attempt = 0; attempt < kDirectRateAttempts; ++attempt) {
    if (handed && attempt == kDirectProvenFirst) continue;  // the SDP's proof
    if (handed && attempt > kDirectProvenFirst && options.rate_restated_by_verify) break;
    alpha = std::min(sampled, worst_rate) * (1.0 - kDirectRateBackoffs[attempt]);
    if (!(alpha > best)) break;  // nothing to gain (or alpha <= 0)
    BranchAndBoundOptions search =
        ViolationSearchOptions("decay", y_scale, ShareOf(options, start, kDirectRateAttempts - attempt),
                               kCapProofTol, ViolationSearch::kProof);
    // After a handed proof the smallest back-off gets kMinRefinementBoxes: it proves at once where
    // the condition has room between the samples, or not at all (PUMA 560: 0.6 s to find out).
    search.max_boxes = handed && attempt == 0 ? kMinRefinementBoxes : max_boxes;
    const BranchAndBoundResult decay = SearchDecayViolation(model, bounds, Y, alpha, search);
    if (decay.stop == BoundStop::kProved) {
      proven = true;
      best = alpha;
      cert->decay_margin = -decay.upper;
      if (attempt == 0) break;  // the smallest back-off: nothing to refine
      continue;
    }
    if (handed && attempt == 0) continue;  // down from the handed proof's back-off
    if (proven) break;  // a smaller back-off than the one proven does not close: keep that
    worst = decay.argmax;
    worst_rate = std::min(worst_rate, DirectRateAt(mass, mdot, Y, worst, bounds.dependent));
  }
  if (proven) alpha = best;
  cert->alpha = alpha;
  if (!proven) {
    if (!(worst_rate <= 0.0) && alpha > 0.0) {
      cert->message = "the direct form's decay condition Y + Y^T - dM/dt - 2 alpha M(q) >= 0 could not be "
                      "proven on the workspace (time budget or back-off attempts)";
    } else {
      std::string where = "at a sample of the SDP";
      if (worst.size() > 0) {
        where = "at q = [";
        for (Eigen::Index i = 0; i < worst.size(); ++i) where += (i ? ", " : "") + FormatNumber(worst(i));
        where += "], which no sample of the SDP covers";
      }
      cert->message = "no alpha > 0 for these gains (the SDP's Y backed off by " + FormatNumber(cert->backoff) +
                      " I for the cap): Y + Y^T - dM/dt - 2 alpha M(q) >= 0 fails for every alpha > 0 " + where;
      if (sdp.cuts_undecided) {
        cert->message += "; the last cutting-plane round's searches stopped undecided at their time share, so "
                         "the cuts may be missing and the back-off was taken from a loose bound: a larger "
                         "--time-budget lets them decide";
      }
    }
    return;
  }
  const double m_lo = (1.0 - kDirectGammaMargin) * bounds.m_min;
  cert->Gamma = Sym(2.0 * alpha * m_lo * cert->X.transpose() * cert->X);
  cert->Gamma_inv = Sym(Y * Y.transpose() / (2.0 * alpha * m_lo));
  cert->lmi = LmiCheck{};  // the card's LMI is not the direct form's claim
  cert->certified = true;
}

}  // namespace

void LEigenvalueRange(const RobotModel& model, const WorkspaceBounds& bounds,
                      const Eigen::MatrixXd& Y, double* min, double* max) {
  // With S = Y^-1/2, eig(L) = eig(Y M^-1) are the inverses of eig(S M(q) S): the extremes of L
  // are the maxima of lambda_max(+-S M S), found by the branch-and-bound's local search (a grid,
  // then Ceres from its best points); a grid alone missed a 3-DOF arm's minimum by 2e-5, beyond
  // what the gate's check of the stated range allows (kLRangeTolerance).
  SymmetricEigenSolver y_eig = SymmetricEigen(Sym(Y));
  const Eigen::VectorXd y_values = y_eig.eigenvalues();
  *min = kInf;
  *max = -kInf;
  if (!(y_values.minCoeff() > 0.0)) return;
  const Eigen::MatrixXd S = y_eig.eigenvectors() * y_values.cwiseSqrt().cwiseInverse().asDiagonal() *
                            y_eig.eigenvectors().transpose();
  MassMatrixDouble mass(model);
  auto widen_at = [&](const Eigen::VectorXd& q) {
    Eigen::MatrixXd M;
    mass.Evaluate(q, &M, nullptr);
    // eig(Y M^-1) = eig(M^-1 Y): the pencil (Y, M).
    GeneralizedSymmetricEigenSolver eig = GeneralizedSymmetricEigen(Sym(Y), Sym(M), Eigen::EigenvaluesOnly);
    *min = std::min(*min, eig.eigenvalues().minCoeff());
    *max = std::max(*max, eig.eigenvalues().maxCoeff());
  };
  constexpr int kStarts = 4;
  for (double sigma : {1.0, -1.0}) {
    CongruentMassFamily family(model, S, sigma);
    widen_at(SearchMaximum(family, bounds.q_lo, bounds.q_hi, bounds.dependent, kStarts).q);
  }
}

GainCertification CertifyGains(const RobotModel& model, const WorkspaceBounds& bounds,
                               const Eigen::VectorXd& omega, const GainSdpResult& sdp,
                               const DesignOptions& options) {
  const Clock::time_point start = Clock::now();
  GainCertification cert;
  const int n = model.dof();
  const double zeta = bounds.zeta.upper;
  const Eigen::MatrixXd& M_star = bounds.M_star;
  const double y_scale = omega.maxCoeff() * LambdaMax(M_star);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // Back-off for the cap, proven on the final numbers; none when the last cut search proved the
  // SDP's Y below the cap (its upper bound is certified whatever it stopped on).
  double t = sdp.cap_violation_upper < 0.0 ? 0.0
                                           : sdp.cap_violation_upper + kBackoffMargin * y_scale;
  bool cap_proven = false;
  if (sdp.cap_violation_upper < 0.0) {
    cap_proven = true;
    cert.Y = sdp.Y;
    cert.cap_margin = -sdp.cap_violation_upper;
  }
  for (int attempt = 0; attempt < kBackoffAttempts && !cap_proven; ++attempt) {
    cert.Y = Sym(sdp.Y - t * I);
    const BranchAndBoundResult cap = SearchCapViolation(
        model, bounds, omega, cert.Y,
        ViolationSearchOptions("cap", y_scale, ShareOf(options, start, kBackoffAttempts - attempt), kCapProofTol,
                               ViolationSearch::kProof));
    if (cap.stop == BoundStop::kProved) {
      cap_proven = true;
      cert.cap_margin = -cap.upper;
      break;
    }
    t = 10.0 * std::max(t, cap.upper) + kBackoffMargin * y_scale;
  }
  cert.backoff = t;
  if (!cap_proven) {
    cert.message = "the bandwidth cap W M(q) W - Y >= 0 could not be proven on the q-box after back-off";
    cert.seconds = SecondsSince(start);
    return cert;
  }
  cert.X = cert.Y.inverse();
  if (options.form == DesignForm::kDirect) {
    CertifyDirectRate(model, bounds, sdp, RemainingOf(options, start), &cert);
    if (cert.certified) {
      FinishCertification(model, bounds, &cert);
      // The stated range of eig(L) is a claim verify proves to kLRangeTolerance (1e-6), and the
      // local search's extremes are attained values: over a 4-D q-box verify does not resolve them
      // that closely in minutes (the PUMA 560: lambda_max(L) bracketed to 2% after 85 s). So the
      // direct form states the range widened by kDirectLRangeMarginBelow and ..Above, inside the
      // proven cap when the caps are uniform (eig(L) <= omega_max there).
      cert.L_eigenvalue_min *= 1.0 - kDirectLRangeMarginBelow;
      cert.L_eigenvalue_max *= 1.0 + kDirectLRangeMarginAbove;
      if (omega.maxCoeff() == omega.minCoeff()) cert.L_eigenvalue_max = std::min(cert.L_eigenvalue_max, omega(0));
    }
    cert.seconds = SecondsSince(start);
    return cert;
  }
  const double pencil = PencilMin(2.0 * cert.Y - zeta * I, M_star);
  if (!(pencil > 0.0)) {
    cert.message = "no alpha > 0: 2Y - zeta I - 2 alpha M_* >= 0 fails for every alpha > 0 (lambda_min of (2Y - zeta I, M_*) = " +
                   std::to_string(pencil) + ")";
    cert.seconds = SecondsSince(start);
    return cert;
  }
  const bool paper = options.objective == DesignObjective::kPaper;
  double eps = kAlphaBackoff;
  bool done = false;
  for (int attempt = 0; attempt < kAlphaAttempts && !done; ++attempt, eps *= 10.0) {
    if (eps >= 1.0) break;
    double alpha = (1.0 - eps) * pencil / 2.0;
    if (paper) {
      cert.Gamma_inv = Sym(sdp.Gamma_inv);
      cert.Gamma = Sym(cert.Gamma_inv.inverse());
      const double pencil_gamma = PencilMin(cert.Gamma, cert.X.transpose() * M_star * cert.X);
      alpha = std::min(alpha, (1.0 - eps) * pencil_gamma / 2.0);
      if (!(alpha > 0.0)) break;
      cert.lmi = CertifyCardLmi(cert.Y, cert.Gamma_inv, zeta);
      done = cert.lmi.certified && RateMarginLower(cert.Y, zeta, alpha, M_star) > 0.0 &&
             GammaMarginLower(cert.Gamma, cert.X, alpha, M_star) > 0.0;
    } else {
      cert.Gamma = Sym(2.0 * alpha * cert.X.transpose() * M_star * cert.X);
      cert.Gamma_inv = Sym(cert.Y * M_star.inverse() * cert.Y / (2.0 * alpha));
      cert.lmi = CertifyCardLmi(cert.Y, cert.Gamma_inv, zeta);
      done = cert.lmi.certified && RateMarginLower(cert.Y, zeta, alpha, M_star) > 0.0;
    }
    cert.alpha = alpha;
  }
  if (!done) {
    std::ostringstream m;
    m << "the card's LMI [[Y + Y^T - zeta I, Y^T], [Y, Gamma^-1]] >= 0 could not be certified "
         "(certified lambda_min >= "
      << cert.lmi.min_eigenvalue_lower << ", estimate " << cert.lmi.min_eigenvalue << ")";
    cert.message = m.str();
    cert.seconds = SecondsSince(start);
    return cert;
  }
  cert.certified = true;
  FinishCertification(model, bounds, &cert);
  cert.seconds = SecondsSince(start);
  return cert;
}

namespace {

std::string Joined(const Eigen::VectorXd& v, double factor) {
  std::ostringstream s;
  s.precision(4);
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? "," : "") << v(i) * factor;
  return s.str();
}

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The per-joint caps: one --omega-max for every joint, or one per joint.
Eigen::VectorXd CapsOf(const DesignOptions& options, int n) {
  return options.omega_max.size() == 1
             ? Eigen::VectorXd(Eigen::VectorXd::Constant(n, options.omega_max[0]))
             : Eigen::Map<const Eigen::VectorXd>(options.omega_max.data(), n).eval();
}

// inf_q lambda_min(W M(q) W): a certified lower bound, and a value attained at a state.
struct CapMassMinimum {
  double lower = 0.0, attained = 0.0;
  bool converged = false;
};

CapMassMinimum CertifyCapMassMinimum(const RobotModel& model, const Eigen::VectorXd& omega,
                                     bool uniform, const WorkspaceBounds& b,
                                     const WorkspaceBoundsOptions& bound_options) {
  CapMassMinimum cap;
  if (uniform) {
    cap.lower = (Interval(omega(0)) * Interval(b.m_min)).lower();
    cap.attained = omega(0) * b.lambda_min_M.upper;
    cap.converged = b.lambda_min_M.converged;
  } else {
    const CertifiedBound c = CertifyWeightedMassMinimum(model, omega, b, bound_options);
    cap.lower = c.lower;
    cap.attained = c.upper;
    cap.converged = c.converged;
  }
  return cap;
}

// The smallest caps that would work, from the certified bounds: the threshold of the cap against
// the card's Y > zeta/2 I, which decides feasibility when that is what blocks (InfeasibleMessage).
// Where the SDP or the certification failed instead (`after_failure`) it is only necessary, and
// when the given caps are above it, it is not what failed (the card form on the PUMA 560 at 20
// rad/s: it needs above 9.82, and its cap back-off left no alpha > 0).
std::string NeededText(const DesignResult& result, bool uniform, bool after_failure = false) {
  const WorkspaceBounds& b = result.bounds;
  std::ostringstream m;
  m.precision(6);
  const double s = result.omega_scale_needed;
  if (after_failure && s < 1.0) {
    if (uniform) {
      m << "the card's LMI needs omega_max above zeta / (2 inf lambda_min M), at most " << s * result.omega(0)
        << " rad/s (" << b.zeta.upper << " / (2 * " << b.m_min << ")), and " << result.omega(0)
        << " rad/s is above that: it is not what failed";
    } else {
      m << "the card's LMI needs the caps scaled by more than zeta / (2 inf lambda_min(W M W)), at most " << s
        << " (" << b.zeta.upper << " / (2 * " << result.cap_mass_min
        << ")), and the given ones are above that: it is not what failed";
    }
    return m.str();
  }
  if (uniform) {
    m << "smallest omega_max that would work: above " << s * result.omega(0)
      << " rad/s (= zeta / (2 m_min) = " << b.zeta.upper << " / (2 * " << b.m_min
      << ")); the exact threshold lies in [" << b.zeta.lower / (2.0 * b.lambda_min_M.upper)
      << ", " << s * result.omega(0) << "] rad/s";
  } else {
    m << "smallest caps that would work: the given ones scaled by more than " << s << ", i.e. "
      << "--omega-max " << Joined(result.omega, s * (1.0 + 1e-3))
      << " (zeta / (2 inf lambda_min(W M W)) = " << b.zeta.upper << " / (2 * "
      << result.cap_mass_min << "))";
  }
  return m.str();
}

// Why no gain exists when the bandwidth cap leaves no room for Y > zeta/2 I.
std::string InfeasibleMessage(const DesignResult& result, bool uniform, double cap_attained) {
  const WorkspaceBounds& b = result.bounds;
  std::ostringstream m;
  m.precision(6);
  m << "infeasible: no gain satisfies the design constraints of docs/design.md.\n"
    << "  blocking constraint: the bandwidth cap " << (uniform ? "omega_max M(q) - Y >= 0" : "W M(q) W - Y >= 0")
    << " (omega_max = " << Joined(result.omega, 1.0) << " rad/s) against the card's LMI, "
    << "which needs Y + Y^T - zeta I > 0, i.e. Y > zeta/2 I.\n"
    << "  zeta = " << b.zeta.upper << " kg*m^2/s (certified sup |dM/dt|_2 over the workspace; "
    << "attained " << b.zeta.lower << "), so Y needs lambda_min(Y) > " << b.zeta.upper / 2.0
    << ", but the cap allows at most lambda_min(Y) <= inf_q lambda_min("
    << (uniform ? "omega_max M(q)" : "W M(q) W") << ") in [" << result.cap_mass_min << ", "
    << cap_attained << "].\n"
    << "  " << NeededText(result, uniform) << "; or reduce the workspace (velocity limits) to lower zeta";
  if (result.form == DesignForm::kCard) {
    m << "; or --form direct, whose decay condition Y + Y^T - dM/dt(q, v) - 2 alpha M(q) >= 0 has no zeta I "
         "(docs/design.md, \"Two forms\")";
  }
  m << ".";
  return m.str();
}

// One bound's search as a line: what it proved, what a state attains, how far apart, and why it
// stopped. `upper_certified`: zeta and rho are certified upper bounds, m_min a certified lower one.
std::string BoundLine(const char* name, const CertifiedBound& bound, bool upper_certified, double tol) {
  const double certified = upper_certified ? bound.upper : bound.lower;
  const double attained = upper_certified ? bound.lower : bound.upper;
  const double gap = std::fabs(certified - attained);
  std::ostringstream m;
  m.precision(6);
  m << name << ": certified " << (upper_certified ? "upper" : "lower") << " bound " << certified
    << ", attained " << attained << ", gap " << gap;
  if (attained != 0.0) m << " = " << gap / std::fabs(attained) << " times the attained value (a search stops at " << tol << ")";
  m << "; " << bound.stop << " after " << bound.boxes << " boxes in " << bound.seconds << " s";
  return m.str();
}

// Why nothing can be decided when the workspace searches did not close within the time budget:
// every search that did not converge, by how much it missed, and what would close it.
std::string UnclosedBoundsMessage(const DesignResult& result, const DesignOptions& options,
                                  bool uniform, double cap_attained) {
  const WorkspaceBounds& b = result.bounds;
  std::ostringstream m;
  m.precision(6);
  m << "not certifiable within the time budget of " << options.time_budget_seconds
    << " s: the certified workspace bounds did not close (docs/design.md, stage 1)";
  if (!(b.m_min > 0.0)) {
    m << "; no positive lower bound of lambda_min(M(q)) was proven (m_min " << b.m_min
      << " <= 0, while a state attains " << b.lambda_min_M.upper
      << "), and without one no bandwidth cap can be certified";
  } else if (!(result.cap_mass_min > 0.0)) {
    m << "; no positive lower bound of inf lambda_min(W M(q) W) for these caps was proven ("
      << result.cap_mass_min << " <= 0, while a state attains " << cap_attained << ")";
  } else {
    m << "; with the bounds reached the cap leaves no room for Y > zeta/2 I (lambda_min(Y) would "
         "need to exceed " << b.zeta.upper / 2.0 << " but the cap allows at most "
      << result.cap_mass_min << "), which sharper bounds may change";
  }
  m << ".\n  searches that did not close:";
  if (!b.zeta.converged) m << "\n    " << BoundLine("zeta >= sup |dM/dt|_2", b.zeta, true, options.tol);
  if (!b.rho.converged) m << "\n    " << BoundLine("rho >= sup lambda_max(M(q) - M_c) (M_* = M_c + rho I)", b.rho, true, options.tol);
  if (!b.lambda_min_M.converged) m << "\n    " << BoundLine("m_min <= inf lambda_min(M(q))", b.lambda_min_M, false, options.tol);
  if (!uniform && !result.cap_mass_converged) {
    m << "\n    inf lambda_min(W M(q) W): certified lower bound " << result.cap_mass_min << ", attained "
      << cap_attained;
  }
  m << "\n  bounds took " << b.seconds << " s of the " << options.time_budget_seconds
    << " s budget; a larger --time-budget, or a smaller workspace (position limits), lets the searches close";
  // The threshold zeta / (2 m_min) is the card's (Y > zeta/2 I); the direct form has none.
  if (result.cap_mass_min > 0.0 && result.form == DesignForm::kCard) m << "; " << NeededText(result, uniform);
  return m.str();
}

// The certificate of certified gains (result's bounds, SDP and certification).
Certificate CertificateOf(const RobotModel& model, const DesignOptions& options,
                          const DesignResult& result) {
  const WorkspaceBounds& b = result.bounds;
  const GainCertification& g = result.certification;
  Certificate c;
  c.model_name = model.name;
  c.model_sha256 = ModelSha256(model);
  for (const JointSpec& joint : model.joints) {
    c.q_min.push_back(joint.q_min);
    c.q_max.push_back(joint.q_max);
    c.dq_max.push_back(joint.dq_max);
  }
  c.rate_hz = model.rate_hz;
  c.zeta_upper = b.zeta.upper;
  c.zeta_lower = b.zeta.lower;
  c.M_star = b.M_star;
  c.m_min = b.m_min;
  c.objective = ToString(options.objective);
  c.form = ToString(options.form);
  c.omega_max = ToStd(result.omega);
  c.alpha = g.alpha;
  c.Y = g.Y;
  c.X = g.X;
  c.Gamma = g.Gamma;
  c.Gamma_inv = g.Gamma_inv;
  c.lmi_min_eigenvalue = g.lmi.min_eigenvalue_lower;
  c.L_eigenvalue_min = g.L_eigenvalue_min;
  c.L_eigenvalue_max = g.L_eigenvalue_max;
  c.ultimate_bound_per_kappa = g.ultimate_bound_per_kappa;
  c.solver.name = IpoptVersionString();
  c.solver.status = result.sdp.status;
  c.solver.iterations = result.sdp.iterations;
  c.solver.seconds = result.seconds_total;
  return c;
}

}  // namespace

DesignResult DesignGains(const RobotModel& model, const DesignOptions& options) {
  const Clock::time_point start = Clock::now();
  const int n = model.dof();
  std::string why;
  if (!options.IsValid(n, &why)) throw std::invalid_argument(why);
  DesignResult result;
  result.omega = CapsOf(options, n);
  result.form = options.form;
  for (const JointSpec& joint : model.joints) result.joint_names.push_back(joint.name);
  const bool uniform = (result.omega.array() == result.omega(0)).all();

  // Stage 1: bounds, within kBoundsBudgetShare of the budget (they stop early when they converge,
  // as they do on WG2 in milliseconds), the per-joint cap's search within half of what is left:
  // the SDP's and the certification's searches always get some of it.
  WorkspaceBoundsOptions bound_options;
  bound_options.tol = options.tol;
  bound_options.time_budget_seconds = kBoundsBudgetShare * options.time_budget_seconds;
  bound_options.progress = options.progress;
  bound_options.threads = options.threads;
  result.bounds = CertifyWorkspaceBounds(model, bound_options);
  const WorkspaceBounds& b = result.bounds;
  bound_options.time_budget_seconds = 0.5 * RemainingOf(options, start).time_budget_seconds;
  const CapMassMinimum cap = CertifyCapMassMinimum(model, result.omega, uniform, b, bound_options);
  result.cap_mass_min = cap.lower;
  result.cap_mass_converged = cap.converged;
  result.omega_scale_needed = b.zeta.upper / (2.0 * result.cap_mass_min);
  result.seconds_bounds = SecondsSince(start);

  if (!(result.cap_mass_min > 0.0)) {
    // No positive lower bound of M (or of W M W): every cap's threshold zeta / (2 m_min) would be
    // meaningless (a negative "smallest omega_max"), so say which search did not close instead.
    result.status = DesignStatus::kNotCertifiable;
    result.message = UnclosedBoundsMessage(result, options, uniform, cap.attained);
    result.seconds_total = SecondsSince(start);
    return result;
  }
  // The card's feasibility test (Y > zeta/2 I under the cap); the direct form has no zeta I, and its
  // SDP says whether an alpha > 0 exists.
  if (options.form == DesignForm::kCard && !(b.zeta.upper < 2.0 * result.cap_mass_min)) {
    // Infeasible for these bounds; proven infeasible only when the bounds are the sharp ones.
    const bool closed = b.zeta.converged && b.lambda_min_M.converged && result.cap_mass_converged;
    result.status = closed ? DesignStatus::kInfeasible : DesignStatus::kNotCertifiable;
    result.message = closed ? InfeasibleMessage(result, uniform, cap.attained)
                            : UnclosedBoundsMessage(result, options, uniform, cap.attained);
    result.seconds_total = SecondsSince(start);
    return result;
  }

  // Stage 2: SDP with cutting planes.
  const Clock::time_point sdp_start = Clock::now();
  result.sdp = SolveGainSdp(model, b, result.omega, RemainingOf(options, start));
  result.seconds_sdp = SecondsSince(sdp_start);
  if (!result.sdp.ok) {
    result.status = DesignStatus::kNotCertifiable;
    result.message = "not certifiable: " + result.sdp.message +
                     (options.form == DesignForm::kCard ? "; " + NeededText(result, uniform, true) : std::string());
    result.seconds_total = SecondsSince(start);
    return result;
  }

  // Stage 3: certification.
  const Clock::time_point cert_start = Clock::now();
  result.certification = CertifyGains(model, b, result.omega, result.sdp, RemainingOf(options, start));
  result.seconds_certification = SecondsSince(cert_start);
  result.seconds_total = SecondsSince(start);
  const GainCertification& g = result.certification;
  if (!g.certified) {
    result.status = DesignStatus::kNotCertifiable;
    result.message = "not certifiable: " + g.message +
                     (options.form == DesignForm::kCard ? "; " + NeededText(result, uniform, true) : std::string());
    if (options.form == DesignForm::kCard) {
      result.message += "; or --form direct, which needs neither zeta I nor M_* (docs/design.md, section 3b)";
    }
    return result;
  }

  result.certificate = CertificateOf(model, options, result);
  result.status = DesignStatus::kCertified;
  return result;
}

std::string DesignSummary(const DesignResult& r) {
  std::ostringstream s;
  s.precision(6);
  const WorkspaceBounds& b = r.bounds;
  s << "wg2-design-gains: " << ToString(r.status) << "\n";
  s << "  zeta (|dM/dt|_2 bound): upper " << b.zeta.upper << ", lower " << b.zeta.lower
    << ", ratio " << std::setprecision(8) << (b.zeta.lower > 0 ? b.zeta.upper / b.zeta.lower : 1.0)
    << std::setprecision(6) << " [kg*m^2/s] (" << b.zeta.boxes << " boxes, " << b.zeta.stop
    << "; lower attained at q = [" << b.zeta.q.transpose() << "], dq = [" << b.zeta.dq.transpose()
    << "])\n";
  if (b.m_min > 0.0) {
    s << "  m range: lambda(M(q)) in [" << b.m_min << " (certified m_min), "
      << LambdaMax(b.M_star) << " (lambda_max(M_*))] [kg*m^2]; inf lambda_min attained "
      << b.lambda_min_M.upper << "; M_* = M_c + " << b.rho.upper << " I\n";
  } else {
    // A non-positive lower bound proves nothing about M (which is positive definite): it is the
    // search's state when it stopped, not an m_min.
    s << "  m range: no m_min certified (the search of inf lambda_min(M(q)) stopped at "
      << b.lambda_min_M.stop << " with lower bound " << b.m_min << " <= 0; attained "
      << b.lambda_min_M.upper << "); lambda_max(M_*) " << LambdaMax(b.M_star) << " [kg*m^2]; M_* = M_c + "
      << b.rho.upper << " I (" << b.rho.stop << ")\n";
  }
  s << "  omega_max (the bandwidth cap of each joint):";
  for (Eigen::Index i = 0; i < r.omega.size(); ++i) {
    const bool named = i < static_cast<Eigen::Index>(r.joint_names.size());
    s << (i ? "," : "") << " " << (named ? r.joint_names[i] : "joint " + std::to_string(i + 1)) << " "
      << r.omega(i);
  }
  s << " rad/s\n";
  if (r.status != DesignStatus::kCertified) {
    // The reason (r.message) is the command's error message, on stderr.
    s << "  times: bounds " << r.seconds_bounds << " s, total " << r.seconds_total << " s\n";
    return s.str();
  }
  const Certificate& c = r.certificate;
  const GainCertification& g = r.certification;
  s << "  objective: " << c.objective << ", form " << c.form << "\n";
  s << "  alpha: " << c.alpha << " 1/s (time constant " << 1e3 / c.alpha << " ms)";
  if (r.figures_from_verify && c.form == "direct") {
    s << ", proven by verify (Y + Y^T - dM/dt - 2 alpha M(q) >= 0 on the workspace); the design's "
      << g.alpha << " 1/s";
  } else if (r.figures_from_verify) {
    s << ", proven by verify from eq 8 (Y + Y^T - dM/dt - 2 alpha M(q) >= 0 on the workspace); the "
         "design's relaxation with zeta I and M_* gives "
      << g.alpha << " 1/s";
  }
  if (c.objective == "rate") {
    s << "; stage-1 optimum " << r.sdp.rate.alpha_star << " 1/s on " << r.sdp.samples.size()
      << " samples";
  }
  s << "\n";
  if (c.form == "card" && c.alpha > kLooseCardFactor * g.alpha) {
    s << "  note: the card's relaxation (zeta I for dM/dt, M_* for M(q)) is loose for this arm: it gives "
      << g.alpha << " 1/s where verify proves " << c.alpha
      << " for the same gains; --form direct designs Y for the decay condition itself (docs/design.md, "
         "section 3b)\n";
  }
  s << "  eig(L(q)) = eig(Y M(q)^-1) over the workspace: ";
  if (c.form == "direct") {
    s << "within [" << c.L_eigenvalue_min << ", " << c.L_eigenvalue_max << "] rad/s (the range stated, with room for "
      << "verify's proof), attained [" << g.L_attained_min << ", " << g.L_attained_max << "]\n";
  } else {
    s << "[" << c.L_eigenvalue_min << ", " << c.L_eigenvalue_max << "] rad/s\n";
  }
  s << "  ultimate bound per unit kappa: " << c.ultimate_bound_per_kappa
    << " s (|e| <= this * kappa, kappa a bound of |d tau_d/dt|; sqrt(P_max / P_min) / alpha with P the "
       "eigenvalues of X^T M(q) X over the workspace";
  if (r.figures_from_verify) {
    s << ", proven by verify; the design's enclosure of P through cond(X) gives "
      << g.ultimate_bound_per_kappa << " s";
  }
  s << ")\n";
  const Eigen::MatrixXd Y_sum = c.Y + c.Y.transpose();
  if (c.form == "direct") {
    s << "  direct form: Y + Y^T - dM/dt - 2 alpha M(q) >= " << g.decay_margin
      << " kg*m^2/s on the workspace (certified), Gamma = 2 alpha X^T M_lo X with M_lo = "
      << (1.0 - kDirectGammaMargin) * b.m_min << " I; the card's LMI is not claimed; cap margin "
      << g.cap_margin << " after back-off " << g.backoff << "\n";
  } else {
    s << "  lmi_min_eigenvalue (certified): " << c.lmi_min_eigenvalue << " kg*m^2/s (estimate "
    << g.lmi.min_eigenvalue << "), " << c.lmi_min_eigenvalue / LambdaMax(Y_sum)
    << " of lambda_max(Y + Y^T); cap margin " << g.cap_margin << " after back-off " << g.backoff
    << "\n";
  }
  s << "  solver: " << c.solver.name << ", " << c.solver.status << ", " << c.solver.iterations
    << " iterations, " << r.sdp.cut_rounds << " cutting-plane rounds\n";
  s << "  times: bounds " << r.seconds_bounds << " s, SDP " << r.seconds_sdp << " s, certification "
    << r.seconds_certification << " s, total " << r.seconds_total << " s\n";
  return s.str();
}

}  // namespace wg2
