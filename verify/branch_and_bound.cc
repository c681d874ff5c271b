#include "verify/branch_and_bound.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/LU>

#include "observer/math/constants.h"
#include "observer/parallel_for.h"

namespace wg2::verify {
namespace {

IntervalMatrix Transposed(const IntervalMatrix& a) { return a.transpose(); }

// The double values a point enclosure stands for (its midpoints: the values up to a few ulps).
MassValues MidpointValues(const MassEnclosure& mass) {
  MassValues values;
  values.M = Midpoint(mass.M);
  values.dM.resize(mass.dM.size());
  for (size_t k = 0; k < mass.dM.size(); ++k) values.dM[k] = Midpoint(mass.dM[k]);
  return values;
}

// Appends values to an objective's key, to the bit (-0.0 and 0.0 differ: the keys are then only
// unequal, never wrongly equal).
void AppendKey(std::string* key, double x) { key->append(reinterpret_cast<const char*>(&x), sizeof x); }
void AppendKey(std::string* key, Eigen::Index x) { key->append(reinterpret_cast<const char*>(&x), sizeof x); }
void AppendKey(std::string* key, const Interval& x) {
  AppendKey(key, x.lower());
  AppendKey(key, x.upper());
}
template <typename Scalar>
void AppendKey(std::string* key, const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& a) {
  AppendKey(key, a.rows());
  AppendKey(key, a.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) AppendKey(key, a(i, j));
  }
}
void AppendKey(std::string* key, const AffineMatrixFunction& f) {
  AppendKey(key, f.constant);
  AppendKey(key, f.mass_coefficient);
  AppendKey(key, IntervalMatrix(f.weights));
  AppendKey(key, f.mdot_coefficient);
}

}  // namespace

double Objective::Scale(const MassValues& mass, const Eigen::VectorXd& v) const {
  const EigenEstimate e = Estimate(mass, v);
  return e.ok ? std::fabs(e.value) : 0.0;
}

// ---- AffineObjective ----

AffineObjective::AffineObjective(AffineMatrixFunction a, bool b_is_identity, AffineMatrixFunction b)
    : a_(std::move(a)), b_(std::move(b)), b_is_identity_(b_is_identity) {}

double AffineObjective::LowerBound(const CellEnclosure& cell, const Eigen::VectorXd& v, double enough) const {
  const CentredEnclosure a = a_.EncloseCentred(cell, v);
  if (b_is_identity_) return LambdaMinLowerBound(a, enough);
  return GeneralizedLambdaMinLowerBound(a, b_.EncloseCentred(cell, v), enough);
}

EigenEstimate AffineObjective::Estimate(const MassValues& mass, const Eigen::VectorXd& v) const {
  const Eigen::MatrixXd a = a_.At(mass, v);
  return GeneralizedLambdaMinEstimate(a, b_is_identity_ ? Eigen::MatrixXd() : b_.At(mass, v));
}

StateBound AffineObjective::UpperBoundAt(const MassEnclosure& mass, const Eigen::VectorXd& v) const {
  StateBound bound;
  bound.dq = v;
  const IntervalMatrix a = a_.At(mass, v);
  const IntervalMatrix b =
      b_is_identity_ ? IntervalIdentity(static_cast<int>(mass.M.rows())) : b_.At(mass, v);
  const EigenEstimate e = GeneralizedLambdaMinEstimate(
      Midpoint(a), b_is_identity_ ? Eigen::MatrixXd() : Eigen::MatrixXd(Midpoint(b)));
  if (e.ok) bound.upper = RayleighQuotientUpperBound(a, b, e.vector);
  return bound;
}

double AffineObjective::Scale(const MassValues& mass, const Eigen::VectorXd& v) const {
  const Eigen::MatrixXd a = a_.At(mass, v);
  if (b_is_identity_) return a.cwiseAbs().rowwise().sum().maxCoeff();
  const EigenEstimate lo = GeneralizedLambdaMinEstimate(a, b_.At(mass, v));
  const EigenEstimate hi = GeneralizedLambdaMinEstimate(-a, b_.At(mass, v));
  if (!lo.ok || !hi.ok) return 0.0;
  return std::max(std::fabs(lo.value), std::fabs(hi.value));
}

std::string AffineObjective::Key() const {
  std::string key = "affine";
  AppendKey(&key, a_);
  AppendKey(&key, static_cast<Eigen::Index>(b_is_identity_));
  if (!b_is_identity_) AppendKey(&key, b_);
  return key;
}

// ---- DiscreteObjective ----

DiscreteObjective::DiscreteObjective(const Eigen::MatrixXd& Y, const Interval& h,
                                     const Eigen::VectorXd& dq_max, const CellEnclosure& root,
                                     const std::vector<int>& branch_joints)
    : Y_(Y),
      Yi_(ToInterval(Y)),
      Ysum_(ToInterval(Y) + Transposed(ToInterval(Y))),
      h_(h),
      half_h_(Interval(0.5) * h),
      half_h2_(Interval(0.5) * h * h),
      dq_max_(dq_max),
      root_slopes_(root.dM_slope),
      branch_(branch_joints) {}

IntervalMatrix DiscreteObjective::Remainder(const IntervalMatrix& M, const IntervalMatrix& D) const {
  const IntervalMatrix Minv = InverseEnclosure(M);
  const IntervalMatrix YtMinv = Transposed(Yi_) * Minv;
  const IntervalMatrix MinvY = Minv * Yi_;
  return half_h_ * (YtMinv * Yi_ - YtMinv * D - D * MinvY) - half_h2_ * (YtMinv * D * MinvY);
}

double DiscreteObjective::LowerBound(const CellEnclosure& cell, const Eigen::VectorXd& v, double enough) const {
  const int n = static_cast<int>(cell.at_centre.M.rows());
  AffineMatrixFunction mass;
  mass.mass_coefficient = 1.0;
  AffineMatrixFunction mdot;
  mdot.mdot_coefficient = 1.0;
  // dM/dt at positions up to one step away: D(q') = D(q) + sum_b (d dM/dt / dq_b)(xi) (q'_b - q_b),
  // xi in the q-box, |q'_b - q_b| <= h dq_max_b.
  IntervalMatrix spread = IntervalMatrix::Zero(n, n);
  // Interval arithmetic only until the bound below, which rounds its double eigen-solvers to nearest.
  std::optional<UpwardRoundingScope> upward(std::in_place);
  for (size_t b = 0; b < branch_.size(); ++b) {
    IntervalMatrix slope = IntervalMatrix::Zero(n, n);
    for (int k = 0; k < n; ++k) {
      if (v(k) != 0.0) slope += Interval(v(k)) * root_slopes_[b][k];
    }
    const double step = (h_ * Interval(dq_max_(branch_[b]))).upper();
    spread += Interval(-step, step) * slope;
  }
  // A = [(Y + Y^T)/2 - D(q)/2] - spread/2 + remainder: the bracket is affine in dM/dt (centred
  // form), the rest is added flat to the centre, which keeps the enclosure valid.
  const CentredEnclosure m = mass.EncloseCentred(cell, v);
  AffineMatrixFunction first;
  first.constant = Interval(0.5) * Ysum_;
  first.mdot_coefficient = -0.5;
  CentredEnclosure a = first.EncloseCentred(cell, v);
  const IntervalMatrix D = mdot.Enclose(cell, v) + spread;
  const IntervalMatrix flat = Remainder(m.Flat(), D) - Interval(0.5) * spread;
  a.centre += flat;
  if (a.naive.size()) a.naive += flat;
  upward.reset();
  return GeneralizedLambdaMinLowerBound(a, m, enough);
}

EigenEstimate DiscreteObjective::Estimate(const MassValues& mass, const Eigen::VectorXd& v) const {
  const Eigen::MatrixXd& M = mass.M;
  const Eigen::Index n = M.rows();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) D += v(k) * mass.dM[k];
  const double h = h_.mid();
  const Eigen::MatrixXd Minv = M.inverse();
  const Eigen::MatrixXd YtMinv = Y_.transpose() * Minv;
  const Eigen::MatrixXd MinvY = Minv * Y_;
  const Eigen::MatrixXd a = 0.5 * (Y_ + Y_.transpose() - D) +
                            0.5 * h * (YtMinv * Y_ - YtMinv * D - D * MinvY) -
                            0.5 * h * h * (YtMinv * D * MinvY);
  return GeneralizedLambdaMinEstimate(a, M);
}

StateBound DiscreteObjective::UpperBoundAt(const MassEnclosure& mass, const Eigen::VectorXd& v) const {
  // At rest: q_k = q_{k-1}, D = 0 exactly.
  StateBound bound;
  bound.dq = Eigen::VectorXd::Zero(v.size());
  const IntervalMatrix& M = mass.M;
  const IntervalMatrix D = IntervalMatrix::Zero(M.rows(), M.cols());
  const IntervalMatrix a = Interval(0.5) * Ysum_ + Remainder(M, D);
  const EigenEstimate e = GeneralizedLambdaMinEstimate(Midpoint(a), Midpoint(M));
  if (e.ok) bound.upper = RayleighQuotientUpperBound(a, M, e.vector);
  return bound;
}

std::string DiscreteObjective::Key() const {
  std::string key = "discrete";
  AppendKey(&key, Y_);
  AppendKey(&key, h_);
  AppendKey(&key, Eigen::MatrixXd(dq_max_));
  for (const std::vector<IntervalMatrix>& slopes : root_slopes_) {
    for (const IntervalMatrix& slope : slopes) AppendKey(&key, slope);
  }
  for (int b : branch_) AppendKey(&key, static_cast<Eigen::Index>(b));
  return key;
}

// ---- Search ----

std::vector<Eigen::VectorXd> VelocityVertices(const Eigen::VectorXd& dq_max, bool uses_velocity,
                                              const std::vector<int>& moving) {
  const int n = static_cast<int>(dq_max.size());
  if (!uses_velocity) return {Eigen::VectorXd::Zero(n)};
  const int m = static_cast<int>(moving.size());
  std::vector<Eigen::VectorXd> vertices;
  for (int mask = 0; mask < (1 << m); ++mask) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    for (int s = 0; s < m; ++s) v(moving[s]) = (mask >> s & 1) ? dq_max(moving[s]) : -dq_max(moving[s]);
    vertices.push_back(v);
  }
  return vertices;
}

SearchResult Minimize(WorkspaceTree* tree, const Objective& objective,
                      const Eigen::VectorXd& dq_max, const SearchOptions& options) {
  SearchResult result;
  const std::vector<Eigen::VectorXd> vertices =
      VelocityVertices(dq_max, objective.uses_velocity(), tree->branch_joints());
  int best_vertex = -1;
  auto consider = [&](const Eigen::VectorXd& q, const MassValues& mass) {
    for (size_t v = 0; v < vertices.size(); ++v) {
      const EigenEstimate e = objective.Estimate(mass, vertices[v]);
      if (e.ok && std::isfinite(e.value) && e.value < result.estimate) {
        result.estimate = e.value;
        result.argmin_q = q;
        best_vertex = static_cast<int>(v);
      }
    }
  };
  for (const WorkspaceTree::Sample& s : tree->samples()) consider(s.q, s.mass);

  // A cell's bound and its centre's estimate, computed or (the same objective, searched before on
  // this tree) reused: both are functions of the objective and the cell.
  std::string key = objective.Key();
  for (const Eigen::VectorXd& v : vertices) AppendKey(&key, Eigen::MatrixXd(v));
  std::vector<WorkspaceTree::CellBound>& known = tree->BoundsFor(key);
  // The cell's own bound: thread-safe (the objective and the cell are read only).
  auto cell_bound = [&](int node) {
    const CellEnclosure& cell = tree->cell(node);
    WorkspaceTree::CellBound bound;
    bound.known = true;
    bound.estimate = kInf;
    // The vertices, lowest estimate at the centre first, each bound refined only while it is below
    // the lowest so far (Objective::LowerBound's `enough`): the same cell bound as refining every
    // one, where most vertices lie well above the lowest (PUMA 560: most of a cell's time).
    const MassValues centre = MidpointValues(cell.at_centre);
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      const EigenEstimate e = objective.Estimate(centre, vertices[v]);
      const bool finite = e.ok && std::isfinite(e.value);
      order.push_back({finite ? e.value : -kInf, v});
      if (finite && e.value < bound.estimate) {
        bound.estimate = e.value;
        bound.vertex = static_cast<int>(v);
      }
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    bound.lower = kInf;
    for (const auto& [estimate, v] : order) {
      const double lower = objective.LowerBound(cell, vertices[v], bound.lower);
      bound.lower = std::min(bound.lower, std::isnan(lower) ? -kInf : lower);  // NaN proves nothing
    }
    return bound;
  };
  // The bookkeeping of a bounded cell, in order; a cell inherits its parent's bound (a subset).
  auto settle = [&](int node, const WorkspaceTree::CellBound& bound, double parent_lower) {
    if (bound.vertex >= 0 && bound.estimate < result.estimate) {
      result.estimate = bound.estimate;
      result.argmin_q = tree->cell(node).centre;
      best_vertex = bound.vertex;
    }
    ++result.cells;
    return std::max(bound.lower, parent_lower);
  };
  // The bounds of `nodes` not known yet, on up to `threads` threads (each writes its own entries).
  std::vector<int> unknown;
  auto bound_all = [&](const std::vector<int>& nodes, int threads) {
    known.resize(tree->node_count());
    unknown.clear();
    for (int node : nodes) {
      if (!known[node].known) unknown.push_back(node);
    }
    ParallelFor(static_cast<int>(unknown.size()), threads,
                [&](int, int k) { known[unknown[k]] = cell_bound(unknown[k]); });
    tree->CountComputedBounds(static_cast<int>(unknown.size()));
  };

  double scale = 0.0;
  const MassValues root_centre = MidpointValues(tree->cell(WorkspaceTree::kRoot).at_centre);
  for (const Eigen::VectorXd& v : vertices) scale = std::max(scale, objective.Scale(root_centre, v));
  const double floor_gap = std::max(options.abs_gap, options.scale_gap * scale);

  int splits_since_check = 0;
  double gap_at_check = kInf;

  // (lower bound, the cell's order in the tree, node), smallest first: ties go by the order the cells
  // were reached in, a fresh tree's node index, so that a tree shared by verifications
  // (VerifySession) splits the same cells.
  using Entry = std::tuple<double, int, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto entry = [&](double lower, int node) { return Entry{lower, tree->order(node), node}; };
  bound_all({WorkspaceTree::kRoot}, 1);
  open.push(entry(settle(WorkspaceTree::kRoot, known[WorkspaceTree::kRoot], -kInf), WorkspaceTree::kRoot));
  std::vector<Entry> parents;
  std::vector<int> parent_nodes, children;
  double last_round_seconds = 0.0;
  while (true) {
    const auto [lower, order, node] = open.top();
    result.lower = lower;
    bool decided = true, all_refuted = !options.thresholds.empty();
    for (double t : options.thresholds) {
      if (!(lower > t || result.estimate < t)) decided = false;
      if (!(result.estimate < t)) all_refuted = false;
    }
    if (all_refuted && !options.refine_refuted) break;
    const double gap = result.estimate - lower;
    const bool converged =
        gap <= std::max(floor_gap, options.rel_gap * std::fabs(result.estimate));
    if (decided && converged) break;
    if (decided) {
      if (splits_since_check == 0) gap_at_check = std::min(gap_at_check, gap);
      splits_since_check += kBatchCells;
      if (splits_since_check >= kStagnationWindow) {
        if (!(gap < kStagnationFactor * gap_at_check)) {
          result.stagnated = true;
          break;
        }
        gap_at_check = gap;
        splits_since_check = kBatchCells;
      }
    }
    if (std::chrono::steady_clock::now() > options.deadline) {
      result.budget_exhausted = true;
      break;
    }
    if (!tree->Splittable(node)) {
      result.at_floor = true;
      break;
    }
    // The round: the lowest open cells that can be split, up to kBatchCells (`node` first).
    parents.clear();
    parent_nodes.clear();
    while (static_cast<int>(parents.size()) < kBatchCells && !open.empty() &&
           tree->Splittable(std::get<2>(open.top()))) {
      parents.push_back(open.top());
      parent_nodes.push_back(std::get<2>(open.top()));
      open.pop();
    }
    if (!tree->Fits(parent_nodes)) {
      result.tree_full = true;
      result.tree_cells = tree->node_count();
      break;
    }
    // One thread while rounds are short (observer/parallel_for.h); results do not depend on it.
    const auto round_start = std::chrono::steady_clock::now();
    const int threads = last_round_seconds < kMinParallelRoundSeconds ? 1 : options.threads;
    tree->Expand(parent_nodes, threads);
    children.clear();
    for (int p : parent_nodes) {
      const auto [a, b] = tree->Children(p);
      children.push_back(a);
      children.push_back(b);
    }
    bound_all(children, threads);
    last_round_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - round_start).count();
    for (std::size_t k = 0; k < children.size(); ++k) {
      open.push(entry(settle(children[k], known[children[k]], std::get<0>(parents[k / 2])), children[k]));
    }
  }
  if (best_vertex >= 0) {
    const MassEnclosure at_argmin = tree->EnclosePoint(result.argmin_q);
    const StateBound argmin_bound = objective.UpperBoundAt(at_argmin, vertices[best_vertex]);
    result.upper = argmin_bound.upper;
    result.argmin_dq = argmin_bound.dq;
    // q_1 does not matter (workspace_tree.h); report the point the bound was computed at.
    result.argmin_q(0) = tree->cell(WorkspaceTree::kRoot).lo(0);
  }
  return result;
}

}  // namespace wg2::verify
