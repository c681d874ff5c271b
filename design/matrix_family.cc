#include "design/matrix_family.h"

#include <stdexcept>
#include <utility>

namespace wg2 {
namespace {

IntervalVector PointBox(const Eigen::VectorXd& c) {
  IntervalVector box(c.size());
  for (Eigen::Index i = 0; i < c.size(); ++i) box(i) = Interval(c(i));
  return box;
}

IntervalVector Box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  IntervalVector box(lo.size());
  for (Eigen::Index i = 0; i < lo.size(); ++i) box(i) = Interval(lo(i), hi(i));
  return box;
}

bool CertainlyZero(const IntervalMatrix& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!(m(i, j).lower() == 0.0 && m(i, j).upper() == 0.0)) return false;
    }
  }
  return true;
}

// The enclosures of a one-member family A(q) = value(M(q)) whose slopes are slope(dM/dq_k), for an
// affine map `value` with linear part `slope` (AffineMassFamily, CongruentMassFamily). Both return
// an IntervalMatrix (not an Eigen expression, which would refer to their temporaries).
template <typename Value, typename Slope>
FamilyEnclosure EncloseAffineInMass(MassMatrixInterval& enclose, const PositionBox& box,
                                    const std::vector<int>& split, const Value& value, const Slope& slope) {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  IntervalMatrix M_c;
  enclose.Enclose(PointBox(box.centre), &M_c, nullptr);
  std::vector<IntervalMatrix> dM;
  enclose.Enclose(Box(box.lo, box.hi), nullptr, &dM);
  FamilyEnclosure out;
  out.at_centre.assign(1, value(M_c));
  out.slopes.assign(1, std::vector<IntervalMatrix>(split.size()));
  for (std::size_t s = 0; s < split.size(); ++s) out.slopes[0][s] = slope(dM[split[s]]);
  return out;
}

}  // namespace

std::vector<int> DependentCoordinates(const RobotModel& model) {
  const int n = model.dof();
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo(i) = model.joints[i].q_min;
    hi(i) = model.joints[i].q_max;
  }
  MassMatrixInterval enclose(model);
  std::vector<IntervalMatrix> dM;
  enclose.Enclose(Box(lo, hi), nullptr, &dM);
  const bool last_independent = MassIndependentOfLastJoint(model);
  std::vector<int> dependent;
  for (int k = 1; k < n; ++k) {
    if (k == n - 1 && last_independent) continue;
    if (!CertainlyZero(dM[k])) dependent.push_back(k);
  }
  return dependent;
}

MdotFamily::MdotFamily(const RobotModel& model, std::vector<int> dependent)
    : n_(model.dof()),
      dependent_(std::move(dependent)),
      value_(model),
      second_(model),
      enclose_(model),
      enclose_second_(model) {
  const int d = static_cast<int>(dependent_.size());
  if (d == 0) return;
  if (d > 20) throw std::invalid_argument("MdotFamily: too many velocity vertices");
  for (long bits = 0; bits < (1L << (d - 1)); ++bits) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n_);
    for (int s = 0; s < d; ++s) {
      const double vmax = model.joints[dependent_[s]].dq_max;
      v(dependent_[s]) = (s == 0 || ((bits >> (s - 1)) & 1) == 0) ? vmax : -vmax;
    }
    vertices_.push_back(v);
  }
}

Eigen::VectorXd MdotFamily::Velocity(int l) const {
  const Eigen::VectorXd& v = vertices_[l / 2];
  return (l % 2 == 0) ? v : Eigen::VectorXd(-v);
}

FamilyEnclosure MdotFamily::Enclose(const PositionBox& box, const std::vector<int>& split) {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  std::vector<IntervalMatrix> dM_c;
  enclose_.Enclose(PointBox(box.centre), nullptr, &dM_c);
  const IntervalVector q_box = Box(box.lo, box.hi);
  // d2[s][j] encloses d/dq_{split[s]} dM/dq_j over the box.
  std::vector<std::vector<IntervalMatrix>> d2(split.size());
  for (std::size_t s = 0; s < split.size(); ++s) enclose_second_.Enclose(q_box, split[s], &d2[s]);
  FamilyEnclosure out;
  out.at_centre.assign(count(), IntervalMatrix());
  out.slopes.assign(count(), std::vector<IntervalMatrix>(split.size()));
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    IntervalMatrix a = IntervalMatrix::Zero(n_, n_);
    std::vector<IntervalMatrix> da(split.size(), IntervalMatrix::Zero(n_, n_));
    for (int j : dependent_) {
      const Interval vj(vertices_[v](j));
      a += dM_c[j] * vj;
      for (std::size_t s = 0; s < split.size(); ++s) da[s] += d2[s][j] * vj;
    }
    out.at_centre[2 * v] = a;
    out.at_centre[2 * v + 1] = -a;
    for (std::size_t s = 0; s < split.size(); ++s) {
      out.slopes[2 * v][s] = da[s];
      out.slopes[2 * v + 1][s] = -da[s];
    }
  }
  return out;
}

FamilyValues MdotFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                  bool with_gradients) {
  std::vector<Eigen::MatrixXd> dM;
  value_.Evaluate(q, nullptr, &dM);
  std::vector<std::vector<Eigen::MatrixXd>> d2(split.size());
  FamilyValues out;
  if (with_gradients) {
    for (std::size_t s = 0; s < split.size(); ++s) second_.Evaluate(q, split[s], &d2[s]);
    out.gradients.assign(count(), std::vector<Eigen::MatrixXd>(split.size()));
  }
  out.values.assign(count(), Eigen::MatrixXd());
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_, n_);
    for (int j : dependent_) a += vertices_[v](j) * dM[j];
    out.values[2 * v] = a;
    out.values[2 * v + 1] = -a;
    if (!with_gradients) continue;
    for (std::size_t s = 0; s < split.size(); ++s) {
      Eigen::MatrixXd da = Eigen::MatrixXd::Zero(n_, n_);
      for (int j : dependent_) da += vertices_[v](j) * d2[s][j];
      out.gradients[2 * v][s] = da;
      out.gradients[2 * v + 1][s] = -da;
    }
  }
  return out;
}

AffineMassFamily::AffineMassFamily(const RobotModel& model, const Eigen::MatrixXd& K, double sigma,
                                   const Eigen::VectorXd& w)
    : n_(model.dof()), K_(K), sigma_(sigma), value_(model), enclose_(model) {
  if (K.rows() != n_ || K.cols() != n_ || w.size() != n_ || !(sigma == 1.0 || sigma == -1.0)) {
    throw std::invalid_argument("AffineMassFamily: sizes do not match the model");
  }
  sqrt_w_ = w.cwiseSqrt();
  weight_.resize(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) weight_(i, j) = sqrt(Interval(w(i)) * Interval(w(j)));
  }
}

IntervalMatrix AffineMassFamily::Weighted(const IntervalMatrix& m) const {
  IntervalMatrix out(n_, n_);
  const Interval sigma(sigma_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) out(i, j) = sigma * weight_(i, j) * m(i, j);
  }
  return out;
}

FamilyEnclosure AffineMassFamily::Enclose(const PositionBox& box, const std::vector<int>& split) {
  const IntervalMatrix K = ToInterval(K_);
  return EncloseAffineInMass(
      enclose_, box, split, [&](const IntervalMatrix& M) -> IntervalMatrix { return K + Weighted(M); },
      [&](const IntervalMatrix& dM) -> IntervalMatrix { return Weighted(dM); });
}

FamilyValues AffineMassFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                        bool with_gradients) {
  Eigen::MatrixXd M;
  std::vector<Eigen::MatrixXd> dM;
  value_.Evaluate(q, &M, &dM);
  const Eigen::MatrixXd W = sqrt_w_.asDiagonal();
  FamilyValues out;
  out.values.assign(1, K_ + sigma_ * W * M * W);
  if (with_gradients) {
    out.gradients.assign(1, std::vector<Eigen::MatrixXd>(split.size()));
    for (std::size_t s = 0; s < split.size(); ++s) {
      out.gradients[0][s] = sigma_ * W * dM[split[s]] * W;
    }
  }
  return out;
}

SumFamily::SumFamily(std::unique_ptr<MatrixFamily> a, std::unique_ptr<MatrixFamily> b)
    : a_(std::move(a)), b_(std::move(b)) {
  if (b_->count() != 1) throw std::invalid_argument("SumFamily: the second family must have one member");
}

FamilyEnclosure SumFamily::Enclose(const PositionBox& box, const std::vector<int>& split) {
  const UpwardRoundingScope upward;  // interval arithmetic only (observer/math/interval.h)
  FamilyEnclosure sum = a_->Enclose(box, split);
  const FamilyEnclosure b = b_->Enclose(box, split);
  for (std::size_t l = 0; l < sum.at_centre.size(); ++l) {
    sum.at_centre[l] += b.at_centre[0];
    for (std::size_t s = 0; s < split.size(); ++s) sum.slopes[l][s] += b.slopes[0][s];
  }
  return sum;
}

FamilyValues SumFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                 bool with_gradients) {
  FamilyValues sum = a_->Evaluate(q, split, with_gradients);
  const FamilyValues b = b_->Evaluate(q, split, with_gradients);
  for (std::size_t l = 0; l < sum.values.size(); ++l) {
    sum.values[l] += b.values[0];
    if (!with_gradients) continue;
    for (std::size_t s = 0; s < split.size(); ++s) sum.gradients[l][s] += b.gradients[0][s];
  }
  return sum;
}

CongruentMassFamily::CongruentMassFamily(const RobotModel& model, const Eigen::MatrixXd& T,
                                         double sigma)
    : T_(T), sigma_(sigma), T_interval_(ToInterval(T)), value_(model), enclose_(model) {
  if (T.rows() != model.dof() || T.cols() != model.dof() || !(sigma == 1.0 || sigma == -1.0)) {
    throw std::invalid_argument("CongruentMassFamily: sizes do not match the model");
  }
}

IntervalMatrix CongruentMassFamily::Congruent(const IntervalMatrix& m) const {
  return T_interval_.transpose().lazyProduct(m.lazyProduct(T_interval_)) * Interval(sigma_);
}

FamilyEnclosure CongruentMassFamily::Enclose(const PositionBox& box, const std::vector<int>& split) {
  auto congruent = [&](const IntervalMatrix& m) -> IntervalMatrix { return Congruent(m); };
  return EncloseAffineInMass(enclose_, box, split, congruent, congruent);
}

FamilyValues CongruentMassFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                           bool with_gradients) {
  Eigen::MatrixXd M;
  std::vector<Eigen::MatrixXd> dM;
  value_.Evaluate(q, &M, &dM);
  FamilyValues out;
  out.values.assign(1, sigma_ * T_.transpose() * M * T_);
  if (with_gradients) {
    out.gradients.assign(1, std::vector<Eigen::MatrixXd>(split.size()));
    for (std::size_t s = 0; s < split.size(); ++s) {
      out.gradients[0][s] = sigma_ * T_.transpose() * dM[split[s]] * T_;
    }
  }
  return out;
}

}  // namespace wg2
