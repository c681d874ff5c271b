// Certified maximization of F(q) = max_l lambda_max(A_l(q)) over a box of joint positions, for a
// MatrixFamily (matrix_family.h): an interval branch-and-bound that returns an upper bound proven
// with outward-rounded interval arithmetic, and a lower bound attained at a state (real
// evaluations: a grid, Ceres' gradient solver from the best grid points, and every box centre).
//
// Bound of one box Q with centre c, half-widths h_k (k over the split coordinates). By the mean
// value theorem, entrywise, A(q) = A(c) + sum_k (q_k - c_k) D_k(xi) with xi in Q, D_k(xi) in the
// enclosure D_k(Q) of dA/dq_k over Q. Write D_k(Q) = Dc_k +- Dr_k (midpoint, radius). Then
//   A(q) = S(delta) + E,  S(delta) = A(c) + sum_k delta_k Dc_k,  |E| <= sum_k h_k Dr_k entrywise,
// and lambda_max(A(q)) <= lambda_max(S(delta)) + |sum_k h_k Dr_k|_inf (Weyl, see interval_linalg.h).
// lambda_max is convex and S is affine in delta, so its maximum over the box of delta is at a
// vertex: the bound is max over the 2^d vertices of LambdaMaxUpper(S(vertex)) (S evaluated in
// interval arithmetic) plus the radius term. Near an interior or boundary maximizer the slope
// enclosures are O(h), so the overestimation is O(h^2): second order, which is what lets the
// search reach 1e-4 in a few hundred boxes. For d > kMaxVertexDims the first-order enclosure
// A(c) + sum_k [-h_k, h_k] D_k(Q) is used alone; otherwise the smaller of the two.
//
// Search: best-first on the upper bound; a box is bisected along the coordinate with the largest
// h_k |Dc_k| (the one that moves A most); coordinates not in `split` stay at their single value.
// Each round takes the kBatchBoxes best open boxes, bisects them, bounds the children (on
// `threads` threads, each with its own copy of the family) and merges them in order: a child's
// bound depends on the child alone, so the search, and every number it returns, is the same for
// any thread count.
// Stops when upper - lower <= rel_tol * max(|lower|, scale), when the upper bound falls below
// `prove_below`, when the lower bound exceeds `refute_above`, or at the time or box budget; the
// bounds reported are valid in every case (the upper is the largest bound of any box not yet
// discarded or refined).
#ifndef WG2_DESIGN_BRANCH_AND_BOUND_H_
#define WG2_DESIGN_BRANCH_AND_BOUND_H_

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "design/matrix_family.h"
#include "observer/parallel_for.h"  // kMaxThreads

namespace wg2 {

inline constexpr int kMaxVertexDims = 8;
// Open boxes bisected per round of the search (fixed: the result must not depend on `threads`).
inline constexpr int kBatchBoxes = 8;

struct BranchAndBoundOptions {
  double rel_tol = 1e-4;  // stop when upper - lower <= rel_tol * max(|lower|, scale)
  double scale = 0.0;     // floor of that denominator, in the units of F (for values near 0)
  double time_budget_seconds = 60.0;
  long max_boxes = 5'000'000;
  double prove_below = -std::numeric_limits<double>::infinity();  // stop once upper < this
  double refute_above = std::numeric_limits<double>::infinity();  // stop once lower > this
  // F <= known_upper on the whole box, proven by the caller (e.g. -min armature for F = -lambda_min M,
  // observer/robot_model.h ArmatureLowerBound): every box's bound is capped at it.
  double known_upper = std::numeric_limits<double>::infinity();
  int local_starts = 3;    // Ceres refinements from the best grid points
  bool progress = false;   // lines on stderr
  int threads = 1;         // threads bounding boxes (1..kMaxThreads); results do not depend on it
  std::string label = "bound";
  // The search maximises F = -Q to find inf Q (e.g. m_min = inf lambda_min M = -sup lambda_max(-M)):
  // progress lines print Q's own bounds, lower = -upper(F) and attained = -lower(F).
  bool report_negated = false;
};

// kKnownBound: every open box was at the caller's known_upper, which lies within kKnownBoundGap of
// the value attained: the bound is that of the structure (e.g. the armature floor), and no box
// bound would beat it soon.
enum class BoundStop { kConverged, kProved, kRefuted, kBudget, kResolution, kKnownBound };
inline constexpr double kKnownBoundGap = 1e-2;
const char* ToString(BoundStop stop);

struct BranchAndBoundResult {
  double upper = 0.0;   // certified: F(q) <= upper on the whole box
  double lower = 0.0;   // F(argmax) (real evaluation)
  Eigen::VectorXd argmax;
  int argmax_member = 0;  // the family member l attaining `lower`
  long boxes = 0;
  double seconds = 0.0;
  BoundStop stop = BoundStop::kBudget;
  bool converged() const { return stop == BoundStop::kConverged || stop == BoundStop::kKnownBound; }
};

// `lo`, `hi`: the box over all coordinates; only those in `split` are bisected, the others must
// have lo == hi or are held at their midpoint (the family must not depend on them).
BranchAndBoundResult MaximizeLambdaMax(MatrixFamily& family, const Eigen::VectorXd& lo,
                                       const Eigen::VectorXd& hi, const std::vector<int>& split,
                                       const BranchAndBoundOptions& options);

// Lower bound only: F on a grid over the split coordinates, then Ceres' GradientProblemSolver
// (L-BFGS on q = c + h sin(t), gradients by Hellmann-Feynman u^T dA/dq u from the family's
// derivatives, Jets through the dynamics for dM/dt) from the `starts` best grid points.
struct LocalSearchResult {
  double value = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd q;
  int member = 0;
};
LocalSearchResult SearchMaximum(MatrixFamily& family, const Eigen::VectorXd& lo,
                                const Eigen::VectorXd& hi, const std::vector<int>& split,
                                int starts);

// F at one point (real evaluation) and the member attaining it.
double EvaluateMaximum(MatrixFamily& family, const Eigen::VectorXd& q,
                       const std::vector<int>& split, int* member);

}  // namespace wg2

#endif  // WG2_DESIGN_BRANCH_AND_BOUND_H_
