// Enclosures of the mass matrix M(q) and its partial derivatives dM/dq_k over cells of the certified
// q-box, evaluated with the project's one templated dynamics (observer/dynamics.h) on
// Scalar = wg2::Interval and Scalar = ceres::Jet<wg2::Interval, 1>, kept in a binary tree of cells
// that every proof of verify/ shares (a cell evaluated for one hypothesis is reused by the next).
//
// What is enclosed, and why it suffices. Every hypothesis verify/ proves is a matrix inequality in
// M(q) and dM/dt = sum_k dM/dq_k(q) dq_k. dM/dt is linear in dq, so a matrix function that is affine
// in dM/dt is positive semidefinite for every dq of the velocity box exactly when it is at the box's
// vertices (the image of the box is the convex hull of the vertex images, and the PSD cone is
// convex; only the joints branched on below count, the others have dM/dq_j = 0): velocities are
// never branched on, only the vertices are visited.
//
// Joint 1 is not branched on either: M(q) and dM/dq_k(q) do not depend on q_1. Joint 1 moves the
// whole chain rigidly (a rotation about, or a translation along, the fixed axis z_0), which leaves the
// kinetic energy 1/2 dq^T M dq of every motion unchanged, so M(q_1 + s, q_2..q_n) = M(q) for all s
// (dynamics.h: every Jacobian column turns with the chain and M is made of their inner products). The
// tree therefore fixes q_1 at the middle of its range, as a point, and branches over q_2 .. q_n only;
// tests/verify/workspace_tree_test.cc checks the invariance on the double dynamics. The same holds for
// the last joint when it turns a link symmetric about its axis (MassIndependentOfLastJoint,
// observer/robot_model.h: the PUMA 560's wrist). For a joint not branched on dM/dq_j = 0 exactly,
// and its enclosures are set so (interval arithmetic cannot see that its terms cancel).
//
// Per cell, two enclosures of each entry are intersected (both contain the true value, so their
// intersection does):
//   naive:   the interval dynamics evaluated over the cell (first-order overestimation);
//   centred: the mean-value form f(c) + sum_b f_b(cell) (q_b - c_b), with f(c) from a point-interval
//            evaluation at the centre c and the slopes f_b = df/dq_b enclosed over the cell by forward
//            differentiation of the same code (ceres::Jet over intervals, one direction per pass).
//            Its overestimation is second order in the cell width, which makes the branch and bound
//            converge on interior extrema (where a naive enclosure needs ~1/tolerance cells).
// For a function of M and dM/dq_k that is affine (AffineMatrixFunction) the centred form is applied
// to the function itself, after combining the slopes, which is tighter than combining enclosures.
#ifndef WG2_VERIFY_WORKSPACE_TREE_H_
#define WG2_VERIFY_WORKSPACE_TREE_H_

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "observer/robot_model.h"
#include "verify/interval_linalg.h"

namespace wg2::verify {

// M and its partial derivatives dM/dq_k, k = 0..n-1, which every function verify/ evaluates is
// built from, so they travel together: double values at a point (MassValues), or enclosures at a
// point or over a cell (MassEnclosure).
template <typename Matrix>
struct MassAndPartials {
  Matrix M;
  std::vector<Matrix> dM;  // dM/dq_k
};
using MassValues = MassAndPartials<Eigen::MatrixXd>;
using MassEnclosure = MassAndPartials<IntervalMatrix>;

// Enclosures over one cell [lo, hi] of the q-box (lo(j) == hi(j) for the joints not branched on,
// file comment).
struct CellEnclosure {
  Eigen::VectorXd lo, hi, centre;  // [rad or m], all n joints
  MassEnclosure at_centre;         // M and dM/dq_k at the centre (point-interval evaluation)
  MassEnclosure naive;             // M and dM/dq_k over the cell
  std::vector<IntervalMatrix> M_slope;                // [b] dM/dq_{branch b} over the cell
  std::vector<std::vector<IntervalMatrix>> dM_slope;  // [b][k] d(dM/dq_k)/dq_{branch b} over the cell
  std::vector<Interval> offset;                // [b] the cell minus its centre along branch b
};

// F(q, v) = C + a_M W M(q) W + a_D dM/dt(q, v), dM/dt(q, v) = sum_k dM/dq_k(q) v_k, with C a
// constant (interval) matrix, W = diag(weights) (identity when empty), a_M, a_D scalars.
struct AffineMatrixFunction {
  IntervalMatrix constant;                // n x n, or empty for 0
  double mass_coefficient = 0.0;   // a_M
  IntervalVector weights;                 // W's diagonal (enclosures, e.g. sqrt(omega_i)), or empty for I
  double mdot_coefficient = 0.0;   // a_D

  // The centred form with the naive enclosure (file comment), for q in the cell and velocity v.
  CentredEnclosure EncloseCentred(const CellEnclosure& cell, const Eigen::VectorXd& v) const;
  // The same as one interval matrix.
  IntervalMatrix Enclose(const CellEnclosure& cell, const Eigen::VectorXd& v) const {
    return EncloseCentred(cell, v).Flat();
  }
  // From enclosures of M and dM/dq_k (interval) or their values at a point (double).
  IntervalMatrix At(const MassEnclosure& mass, const Eigen::VectorXd& v) const;
  Eigen::MatrixXd At(const MassValues& mass, const Eigen::VectorXd& v) const;
  bool uses_velocity() const { return mdot_coefficient != 0.0; }
};

class DynamicsEvaluator;

class WorkspaceTree {
 public:
  // The q-box [q_min, q_max] of `model` (which must be valid). Evaluates the root cell and a grid of
  // double samples. Throws std::invalid_argument when sizes do not match the model.
  WorkspaceTree(const RobotModel& model, const Eigen::VectorXd& q_min, const Eigen::VectorXd& q_max);
  ~WorkspaceTree();
  WorkspaceTree(const WorkspaceTree&) = delete;
  WorkspaceTree& operator=(const WorkspaceTree&) = delete;

  int dof() const { return n_; }
  // Joints branched on: all but joint 1 (and the last, when M does not depend on it). The others
  // have dM/dq_j = 0, so their velocities enter nothing.
  const std::vector<int>& branch_joints() const { return branch_; }

  static constexpr int kRoot = 0;
  const CellEnclosure& cell(int node) const { return nodes_[node].cell; }
  int depth(int node) const { return nodes_[node].depth; }
  // False when every branched side of the cell is at the resolution floor.
  bool Splittable(int node) const;
  // The two halves of `node` (split across its widest side relative to the range), evaluated on
  // the first call and cached. References returned by cell() stay valid.
  std::pair<int, int> Children(int node);
  // Children() of every node in `nodes` not yet expanded, the cells evaluated on up to `threads`
  // threads; the tree is the same for any thread count.
  void Expand(const std::vector<int>& nodes, int threads);
  // The tree keeps every cell for its life (the searches of a verification, and of a session, reuse
  // them): (2n + 2 + b + b n) n x n interval matrices each, b the joints branched on (PUMA 560:
  // 24 KB). Its cells are bounded so that they take at most about kMaxCellBytes (170,000 cells of
  // the PUMA 560, ten times what its certificate's proof takes): a search that would need more
  // stops, undecided, as at its time budget (SearchResult::tree_full). The bound counts every cell
  // of the tree, so in a VerifySession a verification can stop where it would not on a fresh tree
  // (never unsoundly: only ever undecided).
  static constexpr double kMaxCellBytes = 4.0 * 1024 * 1024 * 1024;
  int max_cells() const { return max_cells_; }
  void set_max_cells(int cells) { max_cells_ = cells; }  // a smaller bound (tests)
  // Whether Expand(nodes) stays within max_cells().
  bool Fits(const std::vector<int>& nodes) const;
  // The cells reached since the last ResetReached (the root, and the children of every node
  // expanded, whether evaluated then or before): what a verification on a fresh tree would have
  // evaluated, for a tree that verifications share (VerifySession).
  void ResetReached();
  int reached_cells() const { return reached_count_; }
  // The cell's place in the order the cells were reached since ResetReached: its index in a fresh
  // tree, for searches to break ties by (so that a shared tree gives a fresh tree's results).
  int order(int node) const { return nodes_[node].order; }

  // What a search (branch_and_bound.h) computed for one cell and one objective: its lower bound
  // over the velocity vertices, and the lowest double estimate at the cell's centre with its vertex
  // (-1: none finite). Both are functions of the objective and the cell alone, so the tree keeps
  // them per objective (`key`: the objective's exact data and its vertices) for any later search of
  // the same objective on it: in the gated design the second verification, of the certificate
  // restated with the first's figures, searches the same objectives (claims are thresholds, not
  // part of an objective), and recomputed 17 s of the PUMA 560's 31.
  struct CellBound {
    double lower = 0.0;
    double estimate = 0.0;
    int vertex = -1;
    bool known = false;
  };
  // The bounds kept for `key`, indexed by node (known == false: not computed yet), sized to the
  // nodes there are now; the vector is the tree's, at the same address for the tree's life (a search
  // resizes it to node_count() after each expansion).
  std::vector<CellBound>& BoundsFor(const std::string& key);
  int node_count() const { return static_cast<int>(nodes_.size()); }
  // Cell bounds computed rather than reused, over the tree's life (for tests).
  long long cell_bounds_computed() const { return cell_bounds_computed_; }
  void CountComputedBounds(int count) { cell_bounds_computed_ += count; }

  // Double values on a grid of the q-box (for estimates, never for bounds).
  struct Sample {
    Eigen::VectorXd q;
    MassValues mass;
  };
  const std::vector<Sample>& samples() const { return samples_; }
  // Point-interval enclosures of M and dM/dq_k at q (q_1 is replaced by the fixed value: file comment).
  MassEnclosure EnclosePoint(const Eigen::VectorXd& q) const;
  // Double values at q.
  MassValues EvaluatePoint(const Eigen::VectorXd& q) const;

 private:
  struct Node {
    CellEnclosure cell;
    int depth = 0;
    int child[2] = {-1, -1};
    int reached = -1;  // the generation of ResetReached that last reached it
    int order = -1;    // its place among the cells reached in that generation
  };
  void MarkReached(int node);
  struct Box {
    Eigen::VectorXd lo, hi;
  };
  int AddNode(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int depth);
  CellEnclosure EncloseCell(DynamicsEvaluator* evaluator, const Eigen::VectorXd& lo,
                            const Eigen::VectorXd& hi) const;
  // The two halves of a splittable node: across the side along which M and dM/dt move most over
  // the cell (its half-width times the largest slope entry, relative to the root's M and dM/dt;
  // the wider side relative to its range breaks ties). On the PUMA 560 the wrist moves M and dM/dt
  // little, and halving every side in turn refined it as much as the shoulder: 40207 cells left
  // zeta's bracket 3% wide where design's influence split reaches 1% in 3745 boxes.
  std::pair<Box, Box> Halves(int node) const;
  // How far M, or dM/dt over the velocity box, moves along branch b over `cell`, relative to the
  // root's M and dM/dt (0 for a side at the floor).
  double Influence(const CellEnclosure& cell, int b) const;
  // q with the joints not branched on at the values the tree fixes them at (file comment).
  Eigen::VectorXd WithStillJointsFixed(const Eigen::VectorXd& q) const;

  int n_;
  std::vector<int> branch_;
  std::vector<int> still_;  // the joints not branched on (fixed at the middle of their range)
  Eigen::VectorXd q_min_, q_max_, min_width_;
  Eigen::VectorXd dq_max_;             // the model's velocity limits (Influence)
  double mass_scale_ = 0.0, mdot_scale_ = 0.0;  // the root's max |M_ij|, max sum_k dq_max_k |dM_ij/dq_k|
  std::unique_ptr<DynamicsEvaluator> evaluator_;
  int generation_ = 0, reached_count_ = 0;
  int max_cells_ = 0;
  std::vector<std::unique_ptr<DynamicsEvaluator>> clones_;  // Expand's threads 2..
  std::deque<Node> nodes_;  // deque: stable references on growth
  std::vector<Sample> samples_;
  std::map<std::string, std::vector<CellBound>> bounds_;  // BoundsFor
  long long cell_bounds_computed_ = 0;
};

}  // namespace wg2::verify

#endif  // WG2_VERIFY_WORKSPACE_TREE_H_
