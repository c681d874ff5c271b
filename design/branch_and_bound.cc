#include "design/branch_and_bound.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <string>

#include "observer/math/constants.h"
#include "observer/parallel_for.h"
#include "observer/stopwatch.h"

namespace wg2 {
namespace {

constexpr double kProgressPeriodSeconds = 0.5;
// A box side below this fraction of its coordinate's magnitude (or 1) is not split further.
constexpr double kMinRelativeWidth = 1e-13;

using Clock = std::chrono::steady_clock;

struct Node {
  Eigen::VectorXd lo, hi;
  double upper = kInf;
  int split_slot = 0;  // index into `split` of the coordinate to bisect next
};

struct NodeLess {
  bool operator()(const Node& a, const Node& b) const { return a.upper < b.upper; }
};

struct CentreValue {
  double value = -kInf;
  int member = 0;
  Eigen::VectorXd q;
};

// The box bound of the header comment. Fills node->upper and node->split_slot, and the real value
// at the centre (midpoint of the point-interval enclosure: the double value up to a few ulps).
void BoundNode(MatrixFamily& family, const std::vector<int>& split, Node* node, CentreValue* centre) {
  // Interval arithmetic only (observer/math/interval.h), but for the centre's double eigenvalue.
  const UpwardRoundingScope upward;
  const PositionBox box{node->lo, node->hi, 0.5 * (node->lo + node->hi)};
  const Eigen::VectorXd& c = box.centre;
  auto [at_centre, slopes] = family.Enclose(box, split);
  const int d = static_cast<int>(split.size());
  std::vector<Interval> delta_lo(d), delta_hi(d), delta(d);
  std::vector<double> half(d);
  for (int s = 0; s < d; ++s) {
    const int k = split[s];
    delta_lo[s] = Interval(node->lo(k)) - Interval(c(k));
    delta_hi[s] = Interval(node->hi(k)) - Interval(c(k));
    delta[s] = Hull(delta_lo[s], delta_hi[s]);
    half[s] = std::max(Magnitude(delta_lo[s]), Magnitude(delta_hi[s]));
  }
  // The exact matrices are symmetric, so (i, j) and (j, i) may be intersected; it also makes the
  // midpoint slopes, hence S(delta) and the remainder E, exactly symmetric (the vertex argument
  // is over symmetric matrices).
  const std::size_t members = at_centre.size();
  std::vector<IntervalMatrix> centred(members);
  std::vector<double> influence(d, 0.0);
  std::vector<double> value(members);
  centre->value = -kInf;
  for (std::size_t l = 0; l < members; ++l) {
    centred[l] = Symmetrized(at_centre[l], "a centred enclosure");
    for (int s = 0; s < d; ++s) slopes[l][s] = Symmetrized(slopes[l][s], "a slope enclosure");
    for (int s = 0; s < d; ++s) {
      double m = 0.0;
      for (Eigen::Index i = 0; i < slopes[l][s].rows(); ++i) {
        for (Eigen::Index j = 0; j < slopes[l][s].cols(); ++j) m = std::max(m, Magnitude(slopes[l][s](i, j)));
      }
      influence[s] = std::max(influence[s], half[s] * m);
    }
    {
      const NearestRoundingSection nearest;
      value[l] = LambdaMax(Mid(centred[l]));
    }
    if (value[l] > centre->value) {
      centre->value = value[l];
      centre->member = static_cast<int>(l);
    }
  }
  // The box's bound is the largest member's: members are bounded largest centre first, and each
  // bound is refined only while it is above the largest so far (LambdaMaxUpper's `enough`), which
  // gives the same box bound as refining all of them (a member that ends at or below the bound so
  // far cannot raise it; one above it is refined as without). Most members of a velocity-vertex
  // family lie well below the largest: on the PUMA 560's zeta they cost most of a box's time.
  std::vector<std::size_t> order(members);
  for (std::size_t l = 0; l < members; ++l) order[l] = l;
  auto key = [&](std::size_t l) { return std::isfinite(value[l]) ? value[l] : -kInf; };  // a NaN sorts last
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return key(x) > key(y); });
  double upper = -kInf;
  for (const std::size_t l : order) {
    const IntervalMatrix& a = centred[l];
    const Eigen::Index n = a.rows();
    // First-order enclosure.
    IntervalMatrix first = a;
    for (int s = 0; s < d; ++s) first += slopes[l][s] * delta[s];
    double bound = LambdaMaxUpper(first, upper);
    if (d <= kMaxVertexDims && bound > upper) {
      // Second-order (mean-value) bound: vertices of S(delta) plus the radius term.
      std::vector<IntervalMatrix> mid(d);
      IntervalMatrix radius_sum = IntervalMatrix::Zero(n, n);
      for (int s = 0; s < d; ++s) {
        mid[s] = ToInterval(Mid(slopes[l][s]));
        for (Eigen::Index i = 0; i < n; ++i) {
          for (Eigen::Index j = 0; j < n; ++j) {
            radius_sum(i, j) += Interval(half[s]) * Interval(slopes[l][s](i, j).rad());
          }
        }
      }
      // The remainder E as an entrywise interval [-E_ij, E_ij] (interval_linalg.h turns it into
      // Weyl's |E|_inf and then sharpens by direct LDL^T proofs).
      IntervalMatrix remainder(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = 0; j < n; ++j) {
          const double e = radius_sum(i, j).upper();
          remainder(i, j) = Interval(-e, e);
        }
      }
      // min(bound, max over the vertices): once a vertex reaches `bound`, the rest cannot lower it.
      double vertex_max = -kInf;
      for (long bits = 0; bits < (1L << d) && vertex_max < bound; ++bits) {
        IntervalMatrix vertex = a + remainder;
        for (int s = 0; s < d; ++s) vertex += mid[s] * (((bits >> s) & 1) ? delta_hi[s] : delta_lo[s]);
        vertex_max = std::max(vertex_max, LambdaMaxUpper(vertex, upper));
      }
      bound = std::min(bound, vertex_max);
    }
    upper = std::max(upper, std::isnan(bound) ? kInf : bound);  // NaN proves nothing
  }
  centre->q = c;
  node->upper = upper;
  int best = 0;
  for (int s = 1; s < d; ++s) {
    if (influence[s] > influence[best]) best = s;
  }
  if (d > 0 && !(influence[best] > 0.0)) {
    for (int s = 1; s < d; ++s) {
      if (half[s] > half[best]) best = s;
    }
  }
  node->split_slot = best;
}

bool Splittable(const Node& node, const std::vector<int>& split) {
  if (split.empty()) return false;
  for (int k : split) {
    const double scale = std::max({1.0, std::fabs(node.lo(k)), std::fabs(node.hi(k))});
    if (node.hi(k) - node.lo(k) > kMinRelativeWidth * scale) return true;
  }
  return false;
}

// ---- the search of MaximizeLambdaMax ------------------------------------------------------------

// The open boxes, best first on their upper bound, and what has been taken off the search.
struct Search {
  std::priority_queue<Node, std::vector<Node>, NodeLess> heap;
  double settled = -kInf;  // largest bound of the boxes taken off the search
  bool resolution_hit = false;
  bool known_settled = false;  // a box was settled at BranchAndBoundOptions::known_upper
  CentreValue centre;  // BoundNode's real value at the centre of the box just bounded

  // Every box is either open or settled, so this bounds F over the whole box.
  double GlobalUpper() const { return std::max(heap.empty() ? -kInf : heap.top().upper, settled); }
};

BranchAndBoundResult EmptyFamilyResult(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  BranchAndBoundResult result;
  result.upper = result.lower = -kInf;
  result.argmax = 0.5 * (lo + hi);
  result.stop = BoundStop::kConverged;
  return result;
}

// The whole box: the split coordinates over [lo, hi], the others held at their midpoint.
Node RootNode(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const std::vector<int>& split) {
  Node root;
  root.lo = 0.5 * (lo + hi);
  root.hi = root.lo;
  for (int k : split) {
    root.lo(k) = lo(k);
    root.hi(k) = hi(k);
  }
  return root;
}

// A box centre better than the best state so far becomes the lower bound.
void UpdateLower(const CentreValue& centre, BranchAndBoundResult* result) {
  if (centre.value > result->lower) {
    result->lower = centre.value;
    result->argmax = centre.q;
    result->argmax_member = centre.member;
  }
}

double Tolerance(const BranchAndBoundOptions& options, const BranchAndBoundResult& result) {
  return options.rel_tol * std::max(std::fabs(result.lower), options.scale);
}

// The gap of the first progress line and when it was printed: the ETA assumes the gap keeps
// shrinking geometrically at the rate seen since (a branch-and-bound's gap falls by a roughly constant
// factor per doubling of the boxes near the end; far from it the ETA is rough, and says so).
struct GapHistory {
  double first_gap = kNaN, first_seconds = 0.0;
};

std::string EtaText(double gap, double target, double seconds, double budget, GapHistory* history) {
  if (std::isnan(history->first_gap)) {
    history->first_gap = gap;
    history->first_seconds = seconds;
    return "ETA unknown";
  }
  const double left = std::max(0.0, budget - seconds);
  const double shrink = std::log(history->first_gap / gap);  // since the first line
  if (!(gap > target) || !(shrink > 0.0) || !(seconds > history->first_seconds)) {
    return std::string("ETA unknown, budget left ") + std::to_string(static_cast<long>(left)) + " s";
  }
  const double eta = std::log(gap / target) * (seconds - history->first_seconds) / shrink;
  char text[96];
  if (eta > left) {
    std::snprintf(text, sizeof text, "ETA beyond the budget (~%.3g s at this rate, %.0f s left)", eta, left);
  } else {
    std::snprintf(text, sizeof text, "ETA ~%.3g s", eta);
  }
  return text;
}

void PrintProgress(const char* what, const Search& search, const BranchAndBoundResult& result,
                   const BranchAndBoundOptions& options, Clock::time_point start,
                   GapHistory* history) {
  const double u = search.GlobalUpper();
  const double seconds = SecondsSince(start);
  const std::string eta =
      history == nullptr ? std::string()
                         : ", " + EtaText(u - result.lower, Tolerance(options, result), seconds,
                                          options.time_budget_seconds, history);
  if (options.report_negated) {
    std::fprintf(stderr, "[%s] %s: boxes %ld, lower %.9g, attained %.9g, gap %.3g, %.2f s%s\n",
                 options.label.c_str(), what, result.boxes, -u, -result.lower, u - result.lower,
                 seconds, eta.c_str());
    return;
  }
  std::fprintf(stderr, "[%s] %s: boxes %ld, upper %.9g, lower %.9g, gap %.3g, %.2f s%s\n",
               options.label.c_str(), what, result.boxes, u, result.lower, u - result.lower, seconds,
               eta.c_str());
}

// The stops that do not depend on the budget (header comment), in this order; nullopt: go on.
std::optional<BoundStop> StopReason(const Search& search, const BranchAndBoundResult& result,
                                    const BranchAndBoundOptions& options) {
  const double upper = search.GlobalUpper();
  if (upper < options.prove_below) return BoundStop::kProved;
  if (result.lower > options.refute_above) return BoundStop::kRefuted;
  if (upper - result.lower <= Tolerance(options, result)) return BoundStop::kConverged;
  if (search.heap.empty()) {
    if (search.resolution_hit) return BoundStop::kResolution;
    return search.known_settled ? BoundStop::kKnownBound : BoundStop::kConverged;
  }
  return std::nullopt;
}

// The slot of the coordinate to bisect: the node's choice, or the next one that is still wide enough.
int BisectionSlot(const Node& node, const std::vector<int>& split) {
  int slot = node.split_slot;
  for (std::size_t tries = 0; tries < split.size(); ++tries) {
    const int k = split[slot];
    const double scale = std::max({1.0, std::fabs(node.lo(k)), std::fabs(node.hi(k))});
    if (node.hi(k) - node.lo(k) > kMinRelativeWidth * scale) break;
    slot = (slot + 1) % static_cast<int>(split.size());
  }
  return slot;
}

// The children of `node` bisected along split[slot] (not yet bounded).
std::pair<Node, Node> Bisect(const Node& node, const std::vector<int>& split, int slot) {
  const int k = split[slot];
  const double m = 0.5 * (node.lo(k) + node.hi(k));
  Node left = node, right = node;
  left.hi(k) = m;
  right.lo(k) = m;
  return {std::move(left), std::move(right)};
}

// BoundNode on every box of `boxes`, on up to `threads` threads: worker 0 uses `family`, the others
// their own clones (created on first use and kept in *clones). Each box's result depends on the box
// alone.
void BoundAll(MatrixFamily& family, const std::vector<int>& split, int threads,
              std::vector<std::unique_ptr<MatrixFamily>>* clones, std::vector<Node>* boxes,
              std::vector<CentreValue>* centres) {
  const int count = static_cast<int>(boxes->size());
  centres->assign(count, CentreValue{});
  const int workers = ParallelWorkers(count, threads);
  while (static_cast<int>(clones->size()) < workers - 1) clones->push_back(family.Clone());
  ParallelFor(count, threads, [&](int worker, int k) {
    MatrixFamily& mine = worker == 0 ? family : *(*clones)[worker - 1];
    BoundNode(mine, split, &(*boxes)[k], &(*centres)[k]);
  });
}

// Merges bounded children in order: each centre may raise the lower bound; a child that cannot
// beat it by more than the tolerance, or is proved, is settled, the others stay open.
void Merge(std::vector<Node>* children, const std::vector<CentreValue>& centres,
           const BranchAndBoundOptions& options, Search* search, BranchAndBoundResult* result) {
  for (std::size_t k = 0; k < children->size(); ++k) {
    Node& child = (*children)[k];
    const bool capped = !(child.upper < options.known_upper);
    child.upper = std::min(child.upper, options.known_upper);
    ++result->boxes;
    UpdateLower(centres[k], result);
    // A box at the known bound, when that is within kKnownBoundGap of the value attained, is settled
    // there: its interval bound is far looser (why the cap was given), and splitting would not beat it.
    const bool at_known = capped && options.known_upper - result->lower <=
                                        kKnownBoundGap * std::max(std::fabs(result->lower), options.scale);
    search->known_settled = search->known_settled || at_known;
    if (at_known || child.upper <= result->lower + Tolerance(options, *result) ||
        child.upper < options.prove_below) {
      search->settled = std::max(search->settled, child.upper);
    } else {
      search->heap.push(std::move(child));
    }
  }
}

}  // namespace

const char* ToString(BoundStop stop) {
  switch (stop) {
    case BoundStop::kConverged: return "converged";
    case BoundStop::kProved: return "proved";
    case BoundStop::kRefuted: return "refuted";
    case BoundStop::kBudget: return "budget exhausted";
    case BoundStop::kResolution: return "resolution limit";
    case BoundStop::kKnownBound: return "at the known bound (within 1% of the attained value)";
  }
  return "?";
}

BranchAndBoundResult MaximizeLambdaMax(MatrixFamily& family, const Eigen::VectorXd& lo,
                                       const Eigen::VectorXd& hi, const std::vector<int>& split,
                                       const BranchAndBoundOptions& options) {
  const Clock::time_point start = Clock::now();
  if (family.count() == 0) return EmptyFamilyResult(lo, hi);  // the maximum over an empty family
  Node root = RootNode(lo, hi, split);
  BranchAndBoundResult result;
  const LocalSearchResult local = SearchMaximum(family, root.lo, root.hi, split, options.local_starts);
  result.lower = local.value;
  result.argmax = local.q;
  result.argmax_member = local.member;

  Search search;
  BoundNode(family, split, &root, &search.centre);
  root.upper = std::min(root.upper, options.known_upper);
  UpdateLower(search.centre, &result);
  result.boxes = 1;
  search.heap.push(root);
  double last_progress = 0.0;
  GapHistory history;
  double last_round_seconds = 0.0;  // the thread count of a round follows it (parallel_for.h)
  std::vector<Node> children;
  std::vector<CentreValue> centres;
  std::vector<std::unique_ptr<MatrixFamily>> clones;  // threads 2.. (BoundAll)
  while (true) {
    if (const std::optional<BoundStop> stop = StopReason(search, result, options)) {
      result.stop = *stop;
      break;
    }
    const double elapsed = SecondsSince(start);
    if (elapsed > options.time_budget_seconds || result.boxes >= options.max_boxes) {
      result.stop = BoundStop::kBudget;
      break;
    }
    if (options.progress && elapsed - last_progress > kProgressPeriodSeconds) {
      last_progress = elapsed;
      PrintProgress("running", search, result, options, start, &history);
    }
    // The round: the best kBatchBoxes open boxes, each bisected along its chosen coordinate (or
    // the next one that is still wide enough); boxes too small to split are settled.
    children.clear();
    while (static_cast<int>(children.size()) < 2 * kBatchBoxes && !search.heap.empty()) {
      Node node = search.heap.top();
      search.heap.pop();
      if (!Splittable(node, split)) {
        search.settled = std::max(search.settled, node.upper);
        search.resolution_hit = true;
        continue;
      }
      auto [left, right] = Bisect(node, split, BisectionSlot(node, split));
      children.push_back(std::move(left));
      children.push_back(std::move(right));
    }
    const Clock::time_point round_start = Clock::now();
    BoundAll(family, split, last_round_seconds < kMinParallelRoundSeconds ? 1 : options.threads, &clones,
             &children, &centres);
    last_round_seconds = SecondsSince(round_start);
    Merge(&children, centres, options, &search, &result);
  }
  result.upper = search.GlobalUpper();
  result.seconds = SecondsSince(start);
  if (options.progress) PrintProgress(ToString(result.stop), search, result, options, start, nullptr);
  return result;
}

}  // namespace wg2
