// Interval branch and bound over the q-box (verify/workspace_tree.h) for the smallest value of a
// matrix eigenvalue function f(q, v) over the workspace: q in the q-box, v a vertex of the velocity
// box (dM/dt is linear in the velocity: see workspace_tree.h). Every hypothesis of verify/ is
// "f >= threshold everywhere" for one such f; the search returns
//   lower:     a rigorous lower bound of min f (from enclosures over every leaf cell), and
//   upper:     a rigorous upper bound of f at one concrete state (argmin_q, argmin_dq), the best one
//              found by sampling, so that min f is in [lower, upper] and upper < threshold refutes
//              the hypothesis with that state as the counterexample.
// Best first: the leaves with the smallest lower bounds are split (kBatchCells per round, their
// children evaluated and bounded on SearchOptions::threads threads and merged in order), so `lower`
// rises as fast as it can;
// the search stops when every threshold is decided (lower > t or the sampled value < t) and the gap
// is within the requested tolerance, or when the time budget or the resolution floor is reached.
#ifndef WG2_VERIFY_BRANCH_AND_BOUND_H_
#define WG2_VERIFY_BRANCH_AND_BOUND_H_

#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "verify/interval_linalg.h"
#include "verify/workspace_tree.h"

namespace wg2::verify {

// A rigorous upper bound of f at one concrete state: the point q of the enclosures it was computed
// from, at the velocity dq.
struct StateBound {
  double upper = std::numeric_limits<double>::infinity();
  Eigen::VectorXd dq;
};

// f(q, v) and the ways the search needs to evaluate it.
class Objective {
 public:
  virtual ~Objective() = default;
  virtual bool uses_velocity() const = 0;
  // Rigorous lower bound of f over the cell at velocity vertex v; -inf when none is proven.
  // `enough`: a bound at or above it is all the caller needs (the lowest of a cell's vertices so
  // far): its refinement may stop there, so a result below `enough` is the one without it.
  virtual double LowerBound(const CellEnclosure& cell, const Eigen::VectorXd& v, double enough) const = 0;
  // Double estimate at a point from the double M and dM/dq_k there.
  virtual EigenEstimate Estimate(const MassValues& mass, const Eigen::VectorXd& v) const = 0;
  // Rigorous upper bound of f at a concrete state, from point enclosures of M and dM/dq_k at q and
  // the sample's velocity v; the bound's dq is the velocity of the state it is about (v itself,
  // except for objectives whose samples are not states: see DiscreteObjective).
  virtual StateBound UpperBoundAt(const MassEnclosure& mass, const Eigen::VectorXd& v) const = 0;
  // The size of f's values near a point, for gaps: |f| there (the estimate's magnitude), unless an
  // objective knows a better one.
  virtual double Scale(const MassValues& mass, const Eigen::VectorXd& v) const;
  // The objective's data to the bit, as bytes: objectives with equal keys are the same function, so
  // a search may reuse the cell bounds another computed on the same tree (WorkspaceTree::BoundsFor).
  virtual std::string Key() const = 0;
};

// f = lambda_min(A(q, v), B(q)) with A, B affine in M and dM/dt (B = I when `b` is unset).
class AffineObjective final : public Objective {
 public:
  AffineObjective(AffineMatrixFunction a, bool b_is_identity, AffineMatrixFunction b = {});
  bool uses_velocity() const override { return a_.uses_velocity() || b_.uses_velocity(); }
  double LowerBound(const CellEnclosure& cell, const Eigen::VectorXd& v, double enough) const override;
  EigenEstimate Estimate(const MassValues& mass, const Eigen::VectorXd& v) const override;
  StateBound UpperBoundAt(const MassEnclosure& mass, const Eigen::VectorXd& v) const override;
  // The largest |eigenvalue| of the pencil (A, B): f itself can be far smaller than A and B.
  double Scale(const MassValues& mass, const Eigen::VectorXd& v) const override;
  std::string Key() const override;

 private:
  AffineMatrixFunction a_, b_;
  bool b_is_identity_;
};

// The discrete observer's one-step contraction (verify_certificate.h, hypothesis "discrete"), as
// a rate: V_k <= V_{k-1} / (1 + 2 h f) with
//   f = lambda_min(A(q, D), M(q)),  A = (T - M) / (2h),
//   T = M + h (Y + Y^T - D) + h^2 (Y^T M^-1 Y - Y^T M^-1 D - D M^-1 Y) - h^3 Y^T M^-1 D M^-1 Y,
// where V_{k-1} = u^T T u for u = X e_k, and D = (M(q_k) - M(q_{k-1})) / h is a mean of dM/dt over
// the step, so it lies in the convex hull of dM/dt(q', v) over the vertices v and the positions q'
// within h dq_max of q (A is affine in D, so enclosing that hull suffices). As h -> 0, f tends to
// the continuous rate lambda_min(Y + Y^T - dM/dt, 2M) of hypothesis alpha.
// Lower bounds enclose D over the cell widened by one step, through the slopes of dM/dt over the
// whole q-box (`root`). Estimates use D = dM/dt(q, v); the rigorous upper bound is for the state at
// rest (D = 0 exactly: q_k = q_{k-1}), which is a real state of the recursion.
class DiscreteObjective final : public Objective {
 public:
  DiscreteObjective(const Eigen::MatrixXd& Y, const Interval& h, const Eigen::VectorXd& dq_max,
                    const CellEnclosure& root, const std::vector<int>& branch_joints);
  bool uses_velocity() const override { return true; }
  double LowerBound(const CellEnclosure& cell, const Eigen::VectorXd& v, double enough) const override;
  EigenEstimate Estimate(const MassValues& mass, const Eigen::VectorXd& v) const override;
  StateBound UpperBoundAt(const MassEnclosure& mass, const Eigen::VectorXd& v) const override;
  std::string Key() const override;

 private:
  // The terms of A beyond the zeroth order in h: h/2 (Y^T M^-1 Y - Y^T M^-1 D - D M^-1 Y) -
  // h^2/2 Y^T M^-1 D M^-1 Y.
  IntervalMatrix Remainder(const IntervalMatrix& M, const IntervalMatrix& D) const;
  Eigen::MatrixXd Y_;
  IntervalMatrix Yi_, Ysum_;
  Interval h_, half_h_, half_h2_;
  Eigen::VectorXd dq_max_;
  std::vector<std::vector<IntervalMatrix>> root_slopes_;  // [b][k] over the whole q-box
  std::vector<int> branch_;
};

struct SearchOptions {
  std::vector<double> thresholds;  // values of f that must be decided (see the file comment)
  // Stop when every threshold is decided and the gap between the sampled minimum and the lower
  // bound is within max(abs_gap, rel_gap |sampled|, scale_gap scale), scale = Objective::Scale at
  // the centre of the q-box (so that a small minimum of a large matrix is not chased to digits
  // that mean nothing), or as soon as the sampled minimum is below every threshold when
  // refine_refuted is false (the hypothesis is then refuted whatever the lower bound).
  double rel_gap = 1e-3;
  double abs_gap = 0.0;
  double scale_gap = 1e-7;
  bool refine_refuted = false;
  // Once every threshold is decided, refinement for the gap alone stops when the gap has not
  // shrunk by kStagnationFactor over the last kStagnationWindow splits (the enclosures' own width
  // then limits it, e.g. a term that does not shrink with the cell).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  int threads = 1;  // threads evaluating cells and their bounds; results do not depend on it
};

// Cells split per round of the search: the kBatchCells lowest open ones (fixed, so that the search
// is the same for any thread count).
inline constexpr int kBatchCells = 8;

inline constexpr int kStagnationWindow = 64;
inline constexpr double kStagnationFactor = 0.9;

struct SearchResult {
  double lower = -std::numeric_limits<double>::infinity();  // min f >= lower (rigorous)
  double estimate = std::numeric_limits<double>::infinity();  // f at the argmin (double)
  double upper = std::numeric_limits<double>::infinity();   // f(argmin state) <= upper (rigorous)
  Eigen::VectorXd argmin_q, argmin_dq;                      // the state `upper` is about
  int cells = 0;                // cells settled (their bound computed, or reused from the tree)
  bool budget_exhausted = false;
  bool tree_full = false;       // the cells to split would pass WorkspaceTree::max_cells
  int tree_cells = 0;           // the tree's cells then
  bool at_floor = false;        // the lowest cell could not be split further
  bool stagnated = false;       // stopped refining the gap (see SearchOptions)
};

// The velocity-box vertices over the joints `moving` (all their sign patterns of dq_max; the other
// joints' velocities 0: M does not depend on their positions, so their velocities enter no dM/dt), or
// one zero vector.
std::vector<Eigen::VectorXd> VelocityVertices(const Eigen::VectorXd& dq_max, bool uses_velocity,
                                              const std::vector<int>& moving);

SearchResult Minimize(WorkspaceTree* tree, const Objective& objective,
                      const Eigen::VectorXd& dq_max, const SearchOptions& options);

}  // namespace wg2::verify

#endif  // WG2_VERIFY_BRANCH_AND_BOUND_H_
