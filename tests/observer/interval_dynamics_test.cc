// Property test: "Interval dynamics enclose the double dynamics at random points of random boxes".
// The one templated implementation (observer/dynamics.h) is evaluated with Scalar = wg2::Interval
// over boxes of (q, dq), and with double at points of each box (its corners and random points);
// every entry of M, dM/dq_k, Mdot, C, C dq and G at a point must lie in the interval entry. Also:
// point intervals are tight (within kPointWidthUlps eps of the size of the terms), and the
// enclosure width of a small box shrinks linearly with it (interval evaluation is first order).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/interval.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

constexpr int kBoxesPerModel = 60;
constexpr int kRandomPointsPerBox = 50;
// Box widths, as a fraction of each joint's range: log-uniform from this to 1 (the workspace).
constexpr double kMinBoxFraction = 1e-6;
// Point intervals: every width within this many eps times the size of the terms summed. Each
// interval operation rounds outward by about one ulp of its operands, and sin/cos are widened by 3
// ulps, so widths grow with the depth of the expression: measured worst cases (600 states of the
// three models) are ~55 eps for M and G, ~115 for dM/dq, ~180 for Mdot and C and ~330 for C dq
// (3-DOF arm, ten levels of products). The bound keeps a 3x margin and still fails on any real
// loosening (a 1e-12 relative widening of sin/cos alone is 4500 eps).
constexpr double kPointWidthUlps = 1024.0;
// First-order convergence: shrinking a box of half-widths kConvergenceBoxFraction of the ranges by
// kShrink shrinks the total width by kShrink, within this relative tolerance (the second-order
// term is O(box) relative to the first-order one).
constexpr double kShrink = 10.0;
constexpr double kConvergenceBoxFraction = 1e-3;
constexpr double kFirstOrderTolerance = 0.05;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The outputs in a fixed order: M, dM_dq[0..n-1], Mdot, C, C_dq, G (row-major within each).
template <typename Scalar, int N>
std::vector<Scalar> Flatten(const DynamicsData<Scalar, N>& d) {
  const int n = d.dof();
  std::vector<Scalar> out;
  out.reserve((n + 3) * n * n + 2 * n);
  auto add_matrix = [&](const auto& m) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) out.push_back(m(i, j));
  };
  add_matrix(d.M);
  for (int k = 0; k < n; ++k) add_matrix(d.dM_dq[k]);
  add_matrix(d.Mdot);
  add_matrix(d.C);
  for (int i = 0; i < n; ++i) out.push_back(d.C_dq(i));
  for (int i = 0; i < n; ++i) out.push_back(d.G(i));
  return out;
}

// Which output an index of Flatten is, and the size of the terms it sums (for tightness).
enum class Quantity { kM, kdM, kMdot, kC, kCdq, kG };
struct Entry {
  Quantity quantity;
  std::string label;
};
Entry EntryOf(int index, int n) {
  const int nn = n * n;
  auto matrix_label = [n](const std::string& name, int r) {
    return name + "(" + std::to_string(r / n) + "," + std::to_string(r % n) + ")";
  };
  if (index < nn) return {Quantity::kM, matrix_label("M", index)};
  index -= nn;
  if (index < n * nn) {
    return {Quantity::kdM, matrix_label("dM_dq[" + std::to_string(index / nn) + "]", index % nn)};
  }
  index -= n * nn;
  if (index < nn) return {Quantity::kMdot, matrix_label("Mdot", index)};
  index -= nn;
  if (index < nn) return {Quantity::kC, matrix_label("C", index)};
  index -= nn;
  if (index < n) return {Quantity::kCdq, "C_dq(" + std::to_string(index) + ")"};
  return {Quantity::kG, "G(" + std::to_string(index - n) + ")"};
}

struct Box {
  Eigen::VectorXd q_lo, q_hi, dq_lo, dq_hi;
};

std::string Describe(const Box& box) {
  std::ostringstream s;
  s.precision(17);
  s << "q in [" << box.q_lo.transpose() << "] .. [" << box.q_hi.transpose() << "], dq in ["
    << box.dq_lo.transpose() << "] .. [" << box.dq_hi.transpose() << "]";
  return s.str();
}

// A random box inside the workspace [q_min, q_max] x [-dq_max, dq_max]; each side a log-uniform
// fraction (kMinBoxFraction .. 1) of its range. whole = true gives the workspace itself.
Box RandomBox(const RobotModel& model, std::mt19937_64& rng, bool whole) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = model.dof();
  Box box{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  auto side = [&](double lo, double hi, double* out_lo, double* out_hi) {
    const double fraction = whole ? 1.0 : std::pow(kMinBoxFraction, unit(rng));
    const double w = fraction * (hi - lo);
    *out_lo = lo + (hi - lo - w) * unit(rng);
    *out_hi = std::min(*out_lo + w, hi);
  };
  for (int i = 0; i < n; ++i) {
    const JointSpec& joint = model.joints[i];
    side(joint.q_min, joint.q_max, &box.q_lo(i), &box.q_hi(i));
    side(-joint.dq_max, joint.dq_max, &box.dq_lo(i), &box.dq_hi(i));
  }
  return box;
}

// The corners of the box (for n <= 3) and kRandomPointsPerBox random points in it.
std::vector<wg2::testing::JointState> PointsOf(const Box& box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = static_cast<int>(box.q_lo.size());
  std::vector<wg2::testing::JointState> points;
  auto pick = [](double lo, double hi, double t) { return std::clamp(lo + (hi - lo) * t, lo, hi); };
  if (n <= 3) {
    for (int mask = 0; mask < (1 << (2 * n)); ++mask) {
      wg2::testing::JointState s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
      for (int i = 0; i < n; ++i) {
        s.q(i) = (mask >> i) & 1 ? box.q_hi(i) : box.q_lo(i);
        s.dq(i) = (mask >> (n + i)) & 1 ? box.dq_hi(i) : box.dq_lo(i);
      }
      points.push_back(s);
    }
  }
  for (int p = 0; p < kRandomPointsPerBox; ++p) {
    wg2::testing::JointState s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) {
      s.q(i) = pick(box.q_lo(i), box.q_hi(i), unit(rng));
      s.dq(i) = pick(box.dq_lo(i), box.dq_hi(i), unit(rng));
    }
    points.push_back(s);
  }
  return points;
}

template <int N>
VectorN<Interval, N> BoxOf(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  return MakeBox<N>(VectorN<double, N>(lo), VectorN<double, N>(hi));
}

// Evaluates the interval dynamics over boxes and the double dynamics at points of each box.
template <int N>
class EnclosureChecker {
 public:
  explicit EnclosureChecker(const RobotModel& model)
      : model_(model),
        chain_i_(MakeChain<Interval, N>(model)),
        chain_d_(MakeChain<double, N>(model)),
        data_i_(model.dof()),
        data_d_(model.dof()) {}

  const std::vector<Interval>& EvaluateBox(const Box& box) {
    const VectorN<Interval, N> q = BoxOf<N>(box.q_lo, box.q_hi);
    const VectorN<Interval, N> dq = BoxOf<N>(box.dq_lo, box.dq_hi);
    ComputeDynamics(chain_i_, q, dq, &data_i_);
    flat_i_ = Flatten(data_i_);
    return flat_i_;
  }

  const std::vector<double>& EvaluatePoint(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    ComputeDynamics(chain_d_, VectorN<double, N>(q), VectorN<double, N>(dq), &data_d_);
    flat_d_ = Flatten(data_d_);
    return flat_d_;
  }

  // Runs kBoxesPerModel boxes (the first is the whole workspace); returns the number of
  // (entry, point) pairs checked and reports every miss (the first few in detail).
  long RunRandomBoxes(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    long checked = 0, misses = 0;
    const int n = model_.dof();
    for (int b = 0; b < kBoxesPerModel; ++b) {
      const Box box = RandomBox(model_, rng, b == 0);
      const std::vector<Interval> enclosure = EvaluateBox(box);
      for (const wg2::testing::JointState& point : PointsOf(box, rng)) {
        const std::vector<double>& value = EvaluatePoint(point.q, point.dq);
        for (size_t e = 0; e < value.size(); ++e) {
          ++checked;
          if (!Contains(enclosure[e], value[e]) && ++misses <= 5) {
            ADD_FAILURE() << model_.name << ": " << EntryOf(static_cast<int>(e), n).label << " = "
                          << value[e] << " at q = " << point.q.transpose()
                          << ", dq = " << point.dq.transpose() << " is outside " << enclosure[e]
                          << " over " << Describe(box);
          }
        }
      }
    }
    EXPECT_EQ(misses, 0) << model_.name << ": of " << checked;
    return checked;
  }

  // The size of the terms behind each entry at a state (ScalesOf of the shared test models).
  double ScaleOf(Quantity quantity, const Eigen::VectorXd& dq) const {
    const double inertia = scales_.inertia, speed = dq.lpNorm<Eigen::Infinity>();
    switch (quantity) {
      case Quantity::kM:
      case Quantity::kdM:
        return inertia;
      case Quantity::kMdot:
      case Quantity::kC:
        return inertia * speed;
      case Quantity::kCdq:
        return scales_.Coriolis(dq);
      case Quantity::kG:
        return scales_.gravity;
    }
    return 0.0;
  }

  // Point intervals at random states: each width <= kPointWidthUlps eps scale, and the double
  // value within that of the interval. Returns the largest width / (eps scale) seen.
  double RunPointIntervals(int count, std::uint64_t seed) {
    const int n = model_.dof();
    double worst = 0.0;
    int misses = 0;
    for (const wg2::testing::JointState& s : wg2::testing::RandomStates(model_, count, 1.0, seed)) {
      const Box point{s.q, s.q, s.dq, s.dq};
      const std::vector<Interval> enclosure = EvaluateBox(point);
      const std::vector<double>& value = EvaluatePoint(s.q, s.dq);
      for (size_t e = 0; e < value.size(); ++e) {
        const Entry entry = EntryOf(static_cast<int>(e), n);
        const double scale = std::max(ScaleOf(entry.quantity, s.dq), std::abs(value[e]));
        const double tolerance = kPointWidthUlps * kEps * scale;
        worst = std::max(worst, enclosure[e].width() / (kEps * scale));
        const bool ok = enclosure[e].width() <= tolerance &&
                        enclosure[e].lower() - tolerance <= value[e] &&
                        value[e] <= enclosure[e].upper() + tolerance;
        if (!ok && ++misses <= 5) {
          ADD_FAILURE() << model_.name << ": " << entry.label << " = " << value[e] << " vs point "
                        << "interval " << enclosure[e] << " (width " << enclosure[e].width()
                        << ", allowed " << tolerance << ") at q = " << s.q.transpose()
                        << ", dq = " << s.dq.transpose();
        }
      }
    }
    EXPECT_EQ(misses, 0) << model_.name;
    return worst;
  }

  // Total enclosure width over all outputs, on the box centre +- h (h a fraction of each range).
  double TotalWidth(const wg2::testing::JointState& centre, double fraction) {
    const int n = model_.dof();
    Box box{centre.q, centre.q, centre.dq, centre.dq};
    for (int i = 0; i < n; ++i) {
      const JointSpec& joint = model_.joints[i];
      const double hq = fraction * (joint.q_max - joint.q_min);
      const double hdq = fraction * 2.0 * joint.dq_max;
      box.q_lo(i) -= hq;
      box.q_hi(i) += hq;
      box.dq_lo(i) -= hdq;
      box.dq_hi(i) += hdq;
    }
    double total = 0.0;
    for (const Interval& x : EvaluateBox(box)) total += x.width();
    return total;
  }

  DynamicsData<Interval, N>& interval_data() { return data_i_; }
  const ChainTpl<Interval, N>& interval_chain() const { return chain_i_; }

 private:
  RobotModel model_;
  ChainTpl<Interval, N> chain_i_;
  ChainTpl<double, N> chain_d_;
  DynamicsData<Interval, N> data_i_;
  DynamicsData<double, N> data_d_;
  wg2::testing::ReferenceScales scales_ = wg2::testing::ScalesOf(model_, 1.0);
  std::vector<Interval> flat_i_;
  std::vector<double> flat_d_;
};

// Minimum number of (entry, point) checks per model: every box has at least
// kRandomPointsPerBox points and every point (n + 3) n^2 + 2n entries.
long MinimumChecks(int n) {
  return long{kBoxesPerModel} * kRandomPointsPerBox * ((n + 3) * n * n + 2 * n);
}

TEST(IntervalDynamics, Wg2BoxesEncloseDoubleDynamicsAtSampledPoints) {
  EnclosureChecker<2> checker(wg2::testing::Wg2ModelFromSpec());
  EXPECT_GE(checker.RunRandomBoxes(101), MinimumChecks(2));
}

TEST(IntervalDynamics, Wg2DynamicSizeBoxesEncloseDoubleDynamicsAtSampledPoints) {
  EnclosureChecker<Eigen::Dynamic> checker(wg2::testing::Wg2ModelFromSpec());
  EXPECT_GE(checker.RunRandomBoxes(102), MinimumChecks(2));
}

TEST(IntervalDynamics, PrismaticArmBoxesEncloseDoubleDynamicsAtSampledPoints) {
  EnclosureChecker<Eigen::Dynamic> checker(wg2::testing::ThreeDofPrismaticArm());
  EXPECT_GE(checker.RunRandomBoxes(103), MinimumChecks(3));
}

TEST(IntervalDynamics, GearedArmBoxesEncloseDoubleDynamicsAtSampledPoints) {
  EnclosureChecker<Eigen::Dynamic> checker(wg2::testing::GearedThreeDofArm());
  EXPECT_GE(checker.RunRandomBoxes(105), MinimumChecks(3));
}

TEST(IntervalDynamics, FastHeavyArmBoxesEncloseDoubleDynamicsAtSampledPoints) {
  EnclosureChecker<2> checker(wg2::testing::FastHeavyArm());
  EXPECT_GE(checker.RunRandomBoxes(104), MinimumChecks(2));
}

TEST(IntervalDynamics, PointIntervalsAreTightToRoundingLevel) {
  EnclosureChecker<2> wg2_checker(wg2::testing::Wg2ModelFromSpec());
  EnclosureChecker<Eigen::Dynamic> arm_checker(wg2::testing::ThreeDofPrismaticArm());
  EnclosureChecker<2> fast_checker(wg2::testing::FastHeavyArm());
  const double worst_wg2 = wg2_checker.RunPointIntervals(200, 201);
  const double worst_arm = arm_checker.RunPointIntervals(200, 202);
  const double worst_fast = fast_checker.RunPointIntervals(200, 203);
  std::cout << "[ info     ] largest point-interval width / (eps scale): wg2 " << worst_wg2
            << ", prismatic arm " << worst_arm << ", fast heavy arm " << worst_fast << "\n";
  // Not trivially tight either: rounding is outward, so some width is positive.
  EXPECT_GT(worst_wg2, 0.0);
}

template <int N>
void ExpectFirstOrderConvergence(const RobotModel& model, std::uint64_t seed) {
  EnclosureChecker<N> checker(model);
  double lowest = std::numeric_limits<double>::infinity(), highest = 0.0;
  for (const wg2::testing::JointState& centre : wg2::testing::RandomStates(model, 20, 1.0, seed)) {
    const double wide = checker.TotalWidth(centre, kConvergenceBoxFraction);
    const double narrow = checker.TotalWidth(centre, kConvergenceBoxFraction / kShrink);
    ASSERT_GT(narrow, 0.0);
    const double ratio = wide / narrow;
    lowest = std::min(lowest, ratio);
    highest = std::max(highest, ratio);
    EXPECT_NEAR(ratio / kShrink, 1.0, kFirstOrderTolerance)
        << model.name << ": width " << wide << " -> " << narrow
        << " at q = " << centre.q.transpose() << ", dq = " << centre.dq.transpose();
  }
  std::cout << "[ info     ] " << model.name << ": width ratio for a " << kShrink
            << "x smaller box in [" << lowest << ", " << highest << "]\n";
}

TEST(IntervalDynamics, EnclosureWidthShrinksLinearlyWithTheBox) {
  ExpectFirstOrderConvergence<2>(wg2::testing::Wg2ModelFromSpec(), 301);
  ExpectFirstOrderConvergence<Eigen::Dynamic>(wg2::testing::ThreeDofPrismaticArm(), 302);
  ExpectFirstOrderConvergence<2>(wg2::testing::FastHeavyArm(), 303);
}

// The partial entry points (ComputeGravity, ComputeMassMatrixDerivatives) give the same enclosures
// as ComputeDynamics, which the tests above check against the double dynamics.
template <int N>
void ExpectPartialEntryPointsAgree(const RobotModel& model, std::uint64_t seed) {
  EnclosureChecker<N> checker(model);
  std::mt19937_64 rng(seed);
  const int n = model.dof();
  for (int b = 0; b < 10; ++b) {
    const Box box = RandomBox(model, rng, b == 0);
    const VectorN<Interval, N> q = BoxOf<N>(box.q_lo, box.q_hi);
    checker.EvaluateBox(box);
    const DynamicsData<Interval, N> full = checker.interval_data();
    DynamicsData<Interval, N> partial(n);
    ComputeGravity(checker.interval_chain(), q, &partial);
    for (int i = 0; i < n; ++i) EXPECT_TRUE(Identical(partial.G(i), full.G(i))) << model.name;
    ComputeMassMatrixDerivatives(checker.interval_chain(), q, &partial);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        EXPECT_TRUE(Identical(partial.M(i, j), full.M(i, j))) << model.name;
        for (int k = 0; k < n; ++k) {
          EXPECT_TRUE(Identical(partial.dM_dq[k](i, j), full.dM_dq[k](i, j))) << model.name;
        }
      }
    }
  }
}

TEST(IntervalDynamics, GravityAndMassMatrixEntryPointsMatchComputeDynamics) {
  ExpectPartialEntryPointsAgree<2>(wg2::testing::Wg2ModelFromSpec(), 401);
  ExpectPartialEntryPointsAgree<Eigen::Dynamic>(wg2::testing::ThreeDofPrismaticArm(), 402);
}

// ComputeMassMatrixDerivatives from joint `first` on (what the frame invariance re-evaluates,
// observer/math/mass_matrix_eval.h): the block of rows and columns first.. of M and of dM/dq_k,
// k > first, is the full evaluation's, to the bit, over boxes and in double; the rest is zero. Run
// on a scratch that held another evaluation before, as the evaluator's does.
template <int N>
void ExpectBlockFromFirstJointMatchesTheFullEvaluation(const RobotModel& model, std::uint64_t seed) {
  const auto chain = MakeChain<Interval, N>(model);
  const auto chain_double = MakeChain<double, N>(model);
  std::mt19937_64 rng(seed);
  const int n = model.dof();
  DynamicsData<Interval, N> full(n), block(n);
  DynamicsData<double, N> full_double(n), block_double(n);
  for (int b = 0; b < 6; ++b) {
    const Box box = RandomBox(model, rng, b == 0);
    const VectorN<Interval, N> q = BoxOf<N>(box.q_lo, box.q_hi);
    VectorN<double, N> point(n);
    for (int i = 0; i < n; ++i) point(i) = q(i).mid();
    ComputeMassMatrixDerivatives(chain, q, &full);
    ComputeMassMatrixDerivatives(chain_double, point, &full_double);
    for (int first = 0; first < n; ++first) {
      ComputeMassMatrixDerivatives(chain, q, &block, first);
      ComputeMassMatrixDerivatives(chain_double, point, &block_double, first);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const bool inside = i >= first && j >= first;
          const std::string where = model.name + ": first " + std::to_string(first) + ", entry (" +
                                    std::to_string(i) + ", " + std::to_string(j) + ")";
          EXPECT_TRUE(Identical(block.M(i, j), inside ? full.M(i, j) : Interval(0.0))) << where;
          EXPECT_EQ(block_double.M(i, j), inside ? full_double.M(i, j) : 0.0) << where;
          for (int k = 0; k < n; ++k) {
            const bool wanted = inside && k > first;
            EXPECT_TRUE(Identical(block.dM_dq[k](i, j), wanted ? full.dM_dq[k](i, j) : Interval(0.0)))
                << where << ", dM/dq_" << k;
            EXPECT_EQ(block_double.dM_dq[k](i, j), wanted ? full_double.dM_dq[k](i, j) : 0.0)
                << where << ", dM/dq_" << k;
          }
        }
      }
    }
  }
}

TEST(IntervalDynamics, MassMatrixBlockFromAJointIsTheFullEvaluationsBlock) {
  ExpectBlockFromFirstJointMatchesTheFullEvaluation<2>(wg2::testing::Wg2ModelFromSpec(), 501);
  ExpectBlockFromFirstJointMatchesTheFullEvaluation<Eigen::Dynamic>(wg2::testing::ThreeDofPrismaticArm(), 502);
  ExpectBlockFromFirstJointMatchesTheFullEvaluation<Eigen::Dynamic>(wg2::testing::PlacedFiveDofArm(), 503);
  ExpectBlockFromFirstJointMatchesTheFullEvaluation<Eigen::Dynamic>(wg2::testing::Puma560Example(), 504);
}

}  // namespace
}  // namespace wg2
