#include "verify/workspace_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "observer/math/interval.h"
#include "observer/math/mass_matrix_eval.h"
#include "observer/parallel_for.h"

namespace wg2::verify {
namespace {

// A side narrower than this fraction of its range is not split further: interval enclosures of a
// point are a few hundred ulps wide, so narrower cells gain nothing.
constexpr double kMinRelativeWidth = 1e-10;
// Double samples per branched joint (the grid is capped near kMaxSamples points in all).
constexpr int kSamplesPerJoint = 65;
constexpr int kMaxSamples = 1200;

}  // namespace

// The templated dynamics on intervals and on Jets over intervals, for a fixed joint count N (2 for
// WG2: no allocation in the dynamics) or Eigen::Dynamic.
class DynamicsEvaluator {
 public:
  virtual ~DynamicsEvaluator() = default;
  virtual MassEnclosure Point(const Eigen::VectorXd& q) = 0;
  // Over the box [lo, hi] with the derivative along joint `seed`: value parts (naive enclosures)
  // and derivative parts (slopes).
  virtual void Cell(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int seed, MassEnclosure* naive,
                    IntervalMatrix* M_slope, std::vector<IntervalMatrix>* dM_slope) = 0;
  virtual MassValues PointDouble(const Eigen::VectorXd& q) = 0;
  // An independent copy (own scratch), for another thread.
  virtual std::unique_ptr<DynamicsEvaluator> Clone() const = 0;
};

namespace {

// M and dM/dq_k of the dynamics' data (joint count N, fixed or dynamic) as dynamic-size matrices.
template <typename Scalar, int N>
MassAndPartials<MatrixN<Scalar, Eigen::Dynamic>> MassOf(const DynamicsData<Scalar, N>& data, int n) {
  MassAndPartials<MatrixN<Scalar, Eigen::Dynamic>> mass;
  mass.M = data.M;
  mass.dM.resize(n);
  for (int k = 0; k < n; ++k) mass.dM[k] = data.dM_dq[k];
  return mass;
}

template <int N>
class DynamicsEvaluatorN final : public DynamicsEvaluator {
 public:
  explicit DynamicsEvaluatorN(const RobotModel& model)
      : n_(model.dof()), interval_(model), jet_(model), double_(model) {}
  std::unique_ptr<DynamicsEvaluator> Clone() const override {
    return std::make_unique<DynamicsEvaluatorN<N>>(*this);
  }

  MassEnclosure Point(const Eigen::VectorXd& q) override {
    VectorN<Interval, N> qi(n_);
    for (int i = 0; i < n_; ++i) qi(i) = Interval(q(i));
    return MassOf(interval_.Evaluate(qi), n_);
  }

  void Cell(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int seed, MassEnclosure* naive,
            IntervalMatrix* M_slope, std::vector<IntervalMatrix>* dM_slope) override {
    VectorN<IntervalJet, N> qj(n_);
    for (int i = 0; i < n_; ++i) {
      qj(i) = (i == seed) ? IntervalJet(Interval(lo(i), hi(i)), 0) : IntervalJet(Interval(lo(i), hi(i)));
    }
    const DynamicsData<IntervalJet, N>& data_j = jet_.Evaluate(qj);
    naive->M.resize(n_, n_);
    M_slope->resize(n_, n_);
    naive->dM.assign(n_, IntervalMatrix(n_, n_));
    dM_slope->assign(n_, IntervalMatrix(n_, n_));
    for (int a = 0; a < n_; ++a) {
      for (int b = 0; b < n_; ++b) {
        naive->M(a, b) = data_j.M(a, b).a;
        (*M_slope)(a, b) = data_j.M(a, b).v(0);
        for (int k = 0; k < n_; ++k) {
          naive->dM[k](a, b) = data_j.dM_dq[k](a, b).a;
          (*dM_slope)[k](a, b) = data_j.dM_dq[k](a, b).v(0);
        }
      }
    }
  }

  MassValues PointDouble(const Eigen::VectorXd& q) override {
    const VectorN<double, N> qd = q;
    return MassOf(double_.Evaluate(qd), n_);
  }

 private:
  int n_;
  MassMatrixEvaluator<Interval, N> interval_;
  MassMatrixEvaluator<IntervalJet, N> jet_;
  MassMatrixEvaluator<double, N> double_;
};

IntervalMatrix WeightedMass(const IntervalMatrix& M, const IntervalVector& w) {
  if (w.size() == 0) return M;
  IntervalMatrix out(M.rows(), M.cols());
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) out(i, j) = w(i) * M(i, j) * w(j);
  }
  return out;
}

}  // namespace

IntervalMatrix AffineMatrixFunction::At(const MassEnclosure& mass, const Eigen::VectorXd& v) const {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  const Eigen::Index n = mass.M.rows();
  IntervalMatrix f = constant.size() ? constant : IntervalMatrix(IntervalMatrix::Zero(n, n));
  if (mass_coefficient != 0.0) f += Interval(mass_coefficient) * WeightedMass(mass.M, weights);
  if (mdot_coefficient != 0.0) {
    IntervalMatrix mdot = IntervalMatrix::Zero(n, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      if (v(k) != 0.0) mdot += Interval(v(k)) * mass.dM[k];
    }
    f += Interval(mdot_coefficient) * mdot;
  }
  return f;
}

Eigen::MatrixXd AffineMatrixFunction::At(const MassValues& mass, const Eigen::VectorXd& v) const {
  const Eigen::Index n = mass.M.rows();
  Eigen::MatrixXd f = constant.size() ? Midpoint(constant) : Eigen::MatrixXd::Zero(n, n);
  if (mass_coefficient != 0.0) {
    Eigen::MatrixXd wmw = mass.M;
    if (weights.size()) {
      const Eigen::VectorXd w = Midpoint(weights);
      wmw = w.asDiagonal() * mass.M * w.asDiagonal();
    }
    f += mass_coefficient * wmw;
  }
  if (mdot_coefficient != 0.0) {
    Eigen::MatrixXd mdot = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index k = 0; k < n; ++k) mdot += v(k) * mass.dM[k];
    f += mdot_coefficient * mdot;
  }
  return f;
}

CentredEnclosure AffineMatrixFunction::EncloseCentred(const CellEnclosure& cell,
                                                     const Eigen::VectorXd& v) const {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  const Eigen::Index n = cell.at_centre.M.rows();
  CentredEnclosure out;
  out.naive = At(cell.naive, v);
  out.centre = At(cell.at_centre, v);
  out.offsets = cell.offset;
  for (size_t b = 0; b < cell.offset.size(); ++b) {
    // The slope of F along branch b: F without its constant, applied to the slopes.
    IntervalMatrix slope = IntervalMatrix::Zero(n, n);
    if (mass_coefficient != 0.0) {
      slope += Interval(mass_coefficient) * WeightedMass(cell.M_slope[b], weights);
    }
    if (mdot_coefficient != 0.0) {
      IntervalMatrix mdot = IntervalMatrix::Zero(n, n);
      for (Eigen::Index k = 0; k < n; ++k) {
        if (v(k) != 0.0) mdot += Interval(v(k)) * cell.dM_slope[b][k];
      }
      slope += Interval(mdot_coefficient) * mdot;
    }
    out.slopes.push_back(slope);
  }
  return out;
}

WorkspaceTree::WorkspaceTree(const RobotModel& model, const Eigen::VectorXd& q_min,
                             const Eigen::VectorXd& q_max)
    : n_(model.dof()), q_min_(q_min), q_max_(q_max) {
  if (n_ < 1 || q_min.size() != n_ || q_max.size() != n_) {
    throw std::invalid_argument("WorkspaceTree: the q-box has " + std::to_string(q_min.size()) +
                                " entries; the model has " + std::to_string(n_) + " joints");
  }
  for (int i = 0; i < n_; ++i) {
    if (!(q_min(i) <= q_max(i)) || !std::isfinite(q_min(i)) || !std::isfinite(q_max(i))) {
      throw std::invalid_argument("WorkspaceTree: joint " + std::to_string(i + 1) +
                                  ": the q-box is not a finite interval");
    }
  }
  if (n_ == 2) {
    evaluator_ = std::make_unique<DynamicsEvaluatorN<2>>(model);
  } else {
    evaluator_ = std::make_unique<DynamicsEvaluatorN<Eigen::Dynamic>>(model);
  }
  const bool last_independent = MassIndependentOfLastJoint(model);
  for (int i = 1; i < n_; ++i) {
    if (!(i == n_ - 1 && last_independent)) branch_.push_back(i);
  }
  min_width_ = kMinRelativeWidth * (q_max - q_min);
  const double b = static_cast<double>(branch_.size());
  const double cell_bytes = (2.0 * n_ + 2.0 + b + b * n_) * n_ * n_ * sizeof(Interval);
  max_cells_ = static_cast<int>(std::min(kMaxCellBytes / cell_bytes, 1e9));
  // The joints not branched on at the middle of their range, as points (file comment).
  Eigen::VectorXd lo = q_min, hi = q_max;
  for (int i = 0; i < n_; ++i) {
    if (std::find(branch_.begin(), branch_.end(), i) == branch_.end()) {
      still_.push_back(i);
      lo(i) = hi(i) = 0.5 * (q_min(i) + q_max(i));
    }
  }
  dq_max_.resize(n_);
  for (int i = 0; i < n_; ++i) dq_max_(i) = model.joints[i].dq_max;
  AddNode(lo, hi, 0);
  ResetReached();
  const MassEnclosure& root = nodes_[kRoot].cell.at_centre;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      mass_scale_ = std::max(mass_scale_, Magnitude(root.M(i, j)));
      double mdot = 0.0;
      for (int k : branch_) mdot += dq_max_(k) * Magnitude(root.dM[k](i, j));
      mdot_scale_ = std::max(mdot_scale_, mdot);
    }
  }

  // Grid of double samples over the branched joints.
  const int dims = static_cast<int>(branch_.size());
  int per = kSamplesPerJoint;
  while (dims > 0 && per > 2 && std::pow(per, dims) > kMaxSamples) per = (per + 1) / 2;
  const int total = dims == 0 ? 1 : static_cast<int>(std::lround(std::pow(per, dims)));
  for (int s = 0; s < total; ++s) {
    Eigen::VectorXd q = lo;
    int index = s;
    for (int d = 0; d < dims; ++d) {
      const int j = branch_[d];
      const int k = index % per;
      index /= per;
      q(j) = (k == per - 1) ? q_max(j) : q_min(j) + (q_max(j) - q_min(j)) * k / (per - 1);
    }
    Sample sample;
    sample.q = q;
    sample.mass = evaluator_->PointDouble(q);
    samples_.push_back(std::move(sample));
  }
}

WorkspaceTree::~WorkspaceTree() = default;

int WorkspaceTree::AddNode(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int depth) {
  Node node;
  node.depth = depth;
  node.cell = EncloseCell(evaluator_.get(), lo, hi);
  nodes_.push_back(std::move(node));
  return static_cast<int>(nodes_.size()) - 1;
}

CellEnclosure WorkspaceTree::EncloseCell(DynamicsEvaluator* evaluator, const Eigen::VectorXd& lo,
                                         const Eigen::VectorXd& hi) const {
  CellEnclosure c;
  c.lo = lo;
  c.hi = hi;
  c.centre = 0.5 * (lo + hi);
  for (int j : branch_) c.centre(j) = std::clamp(c.centre(j), lo(j), hi(j));
  c.at_centre = evaluator->Point(c.centre);
  const int dims = static_cast<int>(branch_.size());
  c.M_slope.resize(dims);
  c.dM_slope.resize(dims);
  c.offset.resize(dims);
  if (dims == 0) {
    // A single point: the enclosures at the centre are the enclosures over the cell.
    c.naive = c.at_centre;
  }
  for (int d = 0; d < dims; ++d) {
    const int j = branch_[d];
    MassEnclosure naive;
    evaluator->Cell(lo, hi, j, &naive, &c.M_slope[d], &c.dM_slope[d]);
    if (d == 0) c.naive = std::move(naive);
    // The exact set {q_j - c_j : q in the cell} is [lo - c, hi - c], enclosed outward.
    c.offset[d] = Interval((Interval(lo(j)) - Interval(c.centre(j))).lower(),
                           (Interval(hi(j)) - Interval(c.centre(j))).upper());
  }
  // dM/dq_j = 0 exactly for a joint not branched on (file comment).
  for (int j : still_) {
    c.at_centre.dM[j].setZero();
    c.naive.dM[j].setZero();
    for (std::vector<IntervalMatrix>& slope : c.dM_slope) slope[j].setZero();
  }
  return c;
}

bool WorkspaceTree::Splittable(int node) const {
  const CellEnclosure& c = nodes_[node].cell;
  for (int j : branch_) {
    if (c.hi(j) - c.lo(j) > min_width_(j)) return true;
  }
  return false;
}

std::pair<int, int> WorkspaceTree::Children(int node) {
  Expand({node}, 1);
  return {nodes_[node].child[0], nodes_[node].child[1]};
}

double WorkspaceTree::Influence(const CellEnclosure& c, int b) const {
  const int j = branch_[b];
  if (!(c.hi(j) - c.lo(j) > min_width_(j))) return 0.0;
  double mass = 0.0, mdot = 0.0;
  for (int r = 0; r < n_; ++r) {
    for (int s = 0; s < n_; ++s) {
      mass = std::max(mass, Magnitude(c.M_slope[b](r, s)));
      double d = 0.0;
      for (int k : branch_) d += dq_max_(k) * Magnitude(c.dM_slope[b][k](r, s));
      mdot = std::max(mdot, d);
    }
  }
  const double half = 0.5 * (c.hi(j) - c.lo(j));
  return half * std::max(mass_scale_ > 0.0 ? mass / mass_scale_ : 0.0, mdot_scale_ > 0.0 ? mdot / mdot_scale_ : 0.0);
}

std::pair<WorkspaceTree::Box, WorkspaceTree::Box> WorkspaceTree::Halves(int node) const {
  const CellEnclosure& c = nodes_[node].cell;
  int split = -1;
  double most = -1.0, widest = -1.0;
  for (std::size_t b = 0; b < branch_.size(); ++b) {
    const int j = branch_[b];
    if (!(c.hi(j) - c.lo(j) > min_width_(j))) continue;
    const double range = q_max_(j) - q_min_(j);
    const double rel = range > 0.0 ? (c.hi(j) - c.lo(j)) / range : 0.0;
    const double influence = Influence(c, static_cast<int>(b));
    // A non-finite influence (an enclosure without bounds) counts as the largest.
    const double key = std::isfinite(influence) ? influence : std::numeric_limits<double>::max();
    if (key > most || (key == most && rel > widest)) {
      most = key;
      widest = rel;
      split = j;
    }
  }
  if (split < 0) throw std::logic_error("WorkspaceTree::Halves: every side of the cell is at the floor");
  const double mid = 0.5 * (c.lo(split) + c.hi(split));
  Box a{c.lo, c.hi}, b{c.lo, c.hi};
  a.hi(split) = mid;
  b.lo(split) = mid;
  return {std::move(a), std::move(b)};
}

void WorkspaceTree::ResetReached() {
  ++generation_;
  reached_count_ = 0;
  MarkReached(kRoot);
}

void WorkspaceTree::MarkReached(int node) {
  if (nodes_[node].reached == generation_) return;
  nodes_[node].reached = generation_;
  nodes_[node].order = reached_count_++;
}

void WorkspaceTree::Expand(const std::vector<int>& nodes, int threads) {
  std::vector<int> parents;
  std::vector<Box> boxes;
  for (int node : nodes) {
    if (nodes_[node].child[0] >= 0) continue;
    if (!Splittable(node)) throw std::logic_error("WorkspaceTree::Expand: cell at the floor");
    auto [a, b] = Halves(node);
    parents.push_back(node);
    boxes.push_back(std::move(a));
    boxes.push_back(std::move(b));
  }
  // The cells on up to `threads` threads, each evaluator its own; appended in order, so that the
  // node numbers, like the enclosures, do not depend on the thread count.
  const int count = static_cast<int>(boxes.size());
  const int workers = ParallelWorkers(count, threads);
  while (static_cast<int>(clones_.size()) < workers - 1) clones_.push_back(evaluator_->Clone());
  std::vector<CellEnclosure> cells(count);
  ParallelFor(count, threads, [&](int worker, int k) {
    DynamicsEvaluator* evaluator = worker == 0 ? evaluator_.get() : clones_[worker - 1].get();
    cells[k] = EncloseCell(evaluator, boxes[k].lo, boxes[k].hi);
  });
  for (std::size_t p = 0; p < parents.size(); ++p) {
    for (int side = 0; side < 2; ++side) {
      Node child;
      child.depth = nodes_[parents[p]].depth + 1;
      child.cell = std::move(cells[2 * p + side]);
      nodes_.push_back(std::move(child));
      nodes_[parents[p]].child[side] = static_cast<int>(nodes_.size()) - 1;
    }
  }
  // The children reached in `nodes` order, cached or new: a fresh tree would have created those not
  // reached yet in that order, so their places are its indices.
  for (int node : nodes) {
    MarkReached(nodes_[node].child[0]);
    MarkReached(nodes_[node].child[1]);
  }
}

bool WorkspaceTree::Fits(const std::vector<int>& nodes) const {
  long long cells = static_cast<long long>(nodes_.size());
  for (int node : nodes) {
    if (nodes_[node].child[0] < 0) cells += 2;
  }
  return cells <= max_cells_;
}

std::vector<WorkspaceTree::CellBound>& WorkspaceTree::BoundsFor(const std::string& key) {
  std::vector<CellBound>& bounds = bounds_[key];
  bounds.resize(nodes_.size());
  return bounds;
}

Eigen::VectorXd WorkspaceTree::WithStillJointsFixed(const Eigen::VectorXd& q) const {
  Eigen::VectorXd p = q;
  for (int j : still_) p(j) = nodes_[kRoot].cell.lo(j);
  return p;
}

MassEnclosure WorkspaceTree::EnclosePoint(const Eigen::VectorXd& q) const {
  return evaluator_->Point(WithStillJointsFixed(q));
}

MassValues WorkspaceTree::EvaluatePoint(const Eigen::VectorXd& q) const {
  return evaluator_->PointDouble(WithStillJointsFixed(q));
}

}  // namespace wg2::verify
