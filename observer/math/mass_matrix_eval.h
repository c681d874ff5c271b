// M(q) and its first and second partial derivatives, evaluated through the one templated dynamics
// (observer/dynamics.h, ComputeMassMatrixDerivatives) in the scalar types design/ and verify/ need:
//   double                  real evaluations (lower bounds, samples, incumbents);
//   ceres::Jet<double, 1>   d/dq_k of dM/dq_j at a point (gradients of |dM/dt| for Ceres);
//   wg2::Interval           enclosures of M and dM/dq_k over a box (certified bounds);
//   ceres::Jet<Interval, 1> enclosures of M, dM/dq_j and of their derivatives along one joint over a
//                           box (the mean-value forms of the branch and bounds).
// MassMatrixEvaluator<Scalar, N> is the one evaluator, for a fixed joint count N or Eigen::Dynamic;
// each (Scalar, N) used is instantiated once, in its own translation unit (mass_matrix_eval_*.cc),
// so the heavy template code is compiled once and in parallel. The classes below wrap it for the
// dynamic-size callers with plain Eigen outputs. Not real-time: allocates, owns scratch.
#ifndef WG2_OBSERVER_MATH_MASS_MATRIX_EVAL_H_
#define WG2_OBSERVER_MATH_MASS_MATRIX_EVAL_H_

#include <memory>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/math/interval_matrix.h"
#include "observer/math/jet.h"
#include "observer/robot_model.h"

namespace wg2 {

// M(q) and dM/dq_k(q), k = 0..n-1, for q a point (double), a Jet or an interval box, into data().
//
// Over interval scalars, M and dM/dq are tightened by the frame invariance of the mass matrix:
// M_ij (i <= j) depends on q_{i+1}, ..., q_{n-1} alone. Joint i and every joint before it move all
// that enters M_ij (the links j..n-1 it sums over, the axes s_i, s_j and their points) rigidly, and
// kinetic energy is invariant under a rigid motion (joint i's own motion fixes its axis s_i); the
// armature is constant. Interval arithmetic cannot see this: in base axes every entry picks up the
// width of every joint before it, through the chain of rotations: the light wrist entries of the
// PUMA 560 came out as wide as the shoulder's variation, and its proofs refined the flat bandwidth
// cap for minutes without closing it (docs/design.md 3c). So the evaluator
//  - sets dM_ij/dq_m = 0 exactly for m <= min(i, j), and
//  - for each k after the first joint whose coordinate has width (or a Jet seed), evaluates again
//    with q_0..q_k at 0 and intersects the entries with min(i, j) = k (both enclose the same
//    function of q_{k+1}..q_{n-1}); once q_{k+1}..q_{n-1} are all points, that evaluation is a
//    point evaluation of every entry with min(i, j) >= k, and it is the last.
// The other members of data() are those of the first evaluation, over the given box.
template <typename Scalar, int N>
class MassMatrixEvaluator {
 public:
  using Vector = VectorN<Scalar, N>;
  explicit MassMatrixEvaluator(const RobotModel& model)
      : chain_(MakeChain<Scalar, N>(model)), data_(model.dof()), rebased_(model.dof()) {}
  const DynamicsData<Scalar, N>& Evaluate(const Vector& q);
  const DynamicsData<Scalar, N>& data() const { return data_; }

 private:
  static constexpr bool kInterval =
      std::is_same_v<Scalar, Interval> || std::is_same_v<Scalar, ceres::Jet<Interval, 1>>;
  void TightenByFrameInvariance(const Vector& q);
  ChainTpl<Scalar, N> chain_;
  DynamicsData<Scalar, N> data_;
  DynamicsData<Scalar, N> rebased_;  // the evaluations with q_0..q_k at 0 (intervals only)
  Vector q_rebased_;
};

namespace mass_matrix_internal {

// Whether x varies over its box (an interval of width, or a Jet with a derivative seed).
inline bool Varies(const Interval& x) { return x.lower() != x.upper(); }
inline bool Varies(const ceres::Jet<Interval, 1>& x) {
  return Varies(x.a) || !(x.v(0).lower() == 0.0 && x.v(0).upper() == 0.0);
}

// *a intersected with b, by the intersection policy of interval_matrix.h (both enclose the same
// value).
inline void IntersectInto(Interval* a, const Interval& b) {
  *a = Intersect(*a, b, "an entry of M or dM/dq (frame invariance)");
}
inline void IntersectInto(ceres::Jet<Interval, 1>* a, const ceres::Jet<Interval, 1>& b) {
  IntersectInto(&a->a, b.a);
  IntersectInto(&a->v(0), b.v(0));
}

}  // namespace mass_matrix_internal

template <typename Scalar, int N>
void MassMatrixEvaluator<Scalar, N>::TightenByFrameInvariance(const Vector& q) {
  if constexpr (kInterval) {  // an explicit instantiation compiles every member, for doubles too
    using mass_matrix_internal::IntersectInto;
    using mass_matrix_internal::Varies;
    const int n = chain_.dof();
    for (int m = 0; m < n; ++m) {
      for (int i = m; i < n; ++i) {
        for (int j = m; j < n; ++j) data_.dM_dq[m](i, j) = Scalar(0);
      }
    }
    q_rebased_ = q;
    bool varied_before = false;  // some q_0..q_k varies
    for (int k = 0; k < n; ++k) {
      varied_before = varied_before || Varies(q(k));
      q_rebased_(k) = Scalar(0);
      if (!varied_before) continue;
      bool varies_after = false;
      for (int m = k + 1; m < n; ++m) varies_after = varies_after || Varies(q(m));
      ComputeMassMatrixDerivatives(chain_, q_rebased_, &rebased_, k);  // the block from k: all that is read
      // Entries (i, j) with min(i, j) = k, or >= k once nothing after k varies.
      const int last = varies_after ? k : n - 1;
      for (int i = k; i <= last; ++i) {
        for (int j = i; j < n; ++j) {
          // M is symmetric: (i, j) and (j, i) of both evaluations enclose the same value.
          IntersectInto(&data_.M(i, j), data_.M(j, i));
          IntersectInto(&data_.M(i, j), rebased_.M(i, j));
          IntersectInto(&data_.M(i, j), rebased_.M(j, i));
          data_.M(j, i) = data_.M(i, j);
          for (int m = i + 1; m < n; ++m) {
            IntersectInto(&data_.dM_dq[m](i, j), rebased_.dM_dq[m](i, j));
            IntersectInto(&data_.dM_dq[m](j, i), rebased_.dM_dq[m](j, i));
          }
        }
      }
      if (!varies_after) break;
    }
  }
}

template <typename Scalar, int N>
const DynamicsData<Scalar, N>& MassMatrixEvaluator<Scalar, N>::Evaluate(const Vector& q) {
  if constexpr (kInterval) {
    // Nothing but interval arithmetic in the dynamics over interval scalars: one mode switch for
    // the whole evaluation instead of three per operation (interval.h, UpwardRoundingScope).
    const UpwardRoundingScope upward;
    ComputeMassMatrixDerivatives(chain_, q, &data_);
    TightenByFrameInvariance(q);
  } else {
    ComputeMassMatrixDerivatives(chain_, q, &data_);
  }
  return data_;
}

using DoubleJet = ceres::Jet<double, 1>;
using IntervalJet = ceres::Jet<Interval, 1>;

// The instantiations (mass_matrix_eval_double.cc, _interval.cc, _jet_interval.cc).
extern template class MassMatrixEvaluator<double, 2>;
extern template class MassMatrixEvaluator<double, Eigen::Dynamic>;
extern template class MassMatrixEvaluator<DoubleJet, Eigen::Dynamic>;
extern template class MassMatrixEvaluator<Interval, 2>;
extern template class MassMatrixEvaluator<Interval, Eigen::Dynamic>;
extern template class MassMatrixEvaluator<IntervalJet, 2>;
extern template class MassMatrixEvaluator<IntervalJet, Eigen::Dynamic>;

// The dynamic-size evaluators of design/, with plain Eigen outputs.

// Double: M(q) and dM/dq_k(q), k = 0..n-1.
class MassMatrixDouble {
 public:
  explicit MassMatrixDouble(const RobotModel& model) : evaluator_(model) {}
  void Evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* M, std::vector<Eigen::MatrixXd>* dM_dq);

 private:
  MassMatrixEvaluator<double, Eigen::Dynamic> evaluator_;
};

// Jet<double, 1> seeded on q_k: d2M[j] = d/dq_k (dM/dq_j) at q, j = 0..n-1.
class MassMatrixSecondDouble {
 public:
  explicit MassMatrixSecondDouble(const RobotModel& model) : evaluator_(model), q_(model.dof()) {}
  void Evaluate(const Eigen::VectorXd& q, int k, std::vector<Eigen::MatrixXd>* d2M);

 private:
  MassMatrixEvaluator<DoubleJet, Eigen::Dynamic> evaluator_;
  VectorN<DoubleJet, Eigen::Dynamic> q_;
};

// Interval: M and dM/dq_k enclosed over every q in the box `q` (a point interval gives a rigorous
// enclosure of the value at that point).
class MassMatrixInterval {
 public:
  explicit MassMatrixInterval(const RobotModel& model) : evaluator_(model) {}
  void Enclose(const IntervalVector& q, IntervalMatrix* M, std::vector<IntervalMatrix>* dM_dq);

 private:
  MassMatrixEvaluator<Interval, Eigen::Dynamic> evaluator_;
};

// Jet<Interval, 1> seeded on q_k: d2M[j] encloses d/dq_k (dM/dq_j) over every q in the box.
class MassMatrixSecondInterval {
 public:
  explicit MassMatrixSecondInterval(const RobotModel& model) : evaluator_(model), q_(model.dof()) {}
  void Enclose(const IntervalVector& q, int k, std::vector<IntervalMatrix>* d2M);

 private:
  MassMatrixEvaluator<IntervalJet, Eigen::Dynamic> evaluator_;
  VectorN<IntervalJet, Eigen::Dynamic> q_;
};

}  // namespace wg2

#endif  // WG2_OBSERVER_MATH_MASS_MATRIX_EVAL_H_
