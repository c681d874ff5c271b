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
  std::vector<int> dependent;
  for (int k = 1; k < n; ++k) {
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

void MdotFamily::Enclose(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                         const Eigen::VectorXd& c, const std::vector<int>& split,
                         std::vector<IntervalMatrix>* at_centre,
                         std::vector<std::vector<IntervalMatrix>>* slopes) {
  std::vector<IntervalMatrix> dM_c;
  enclose_.Enclose(PointBox(c), nullptr, &dM_c);
  const IntervalVector box = Box(lo, hi);
  // d2[s][j] encloses d/dq_{split[s]} dM/dq_j over the box.
  std::vector<std::vector<IntervalMatrix>> d2(split.size());
  for (std::size_t s = 0; s < split.size(); ++s) enclose_second_.Enclose(box, split[s], &d2[s]);
  at_centre->assign(count(), IntervalMatrix());
  slopes->assign(count(), std::vector<IntervalMatrix>(split.size()));
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    IntervalMatrix a = IntervalMatrix::Zero(n_, n_);
    std::vector<IntervalMatrix> da(split.size(), IntervalMatrix::Zero(n_, n_));
    for (int j : dependent_) {
      const Interval vj(vertices_[v](j));
      a += dM_c[j] * vj;
      for (std::size_t s = 0; s < split.size(); ++s) da[s] += d2[s][j] * vj;
    }
    (*at_centre)[2 * v] = a;
    (*at_centre)[2 * v + 1] = -a;
    for (std::size_t s = 0; s < split.size(); ++s) {
      (*slopes)[2 * v][s] = da[s];
      (*slopes)[2 * v + 1][s] = -da[s];
    }
  }
}

void MdotFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                          std::vector<Eigen::MatrixXd>* values,
                          std::vector<std::vector<Eigen::MatrixXd>>* gradients) {
  std::vector<Eigen::MatrixXd> dM;
  value_.Evaluate(q, nullptr, &dM);
  std::vector<std::vector<Eigen::MatrixXd>> d2(split.size());
  if (gradients != nullptr) {
    for (std::size_t s = 0; s < split.size(); ++s) second_.Evaluate(q, split[s], &d2[s]);
    gradients->assign(count(), std::vector<Eigen::MatrixXd>(split.size()));
  }
  values->assign(count(), Eigen::MatrixXd());
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_, n_);
    for (int j : dependent_) a += vertices_[v](j) * dM[j];
    (*values)[2 * v] = a;
    (*values)[2 * v + 1] = -a;
    if (gradients == nullptr) continue;
    for (std::size_t s = 0; s < split.size(); ++s) {
      Eigen::MatrixXd da = Eigen::MatrixXd::Zero(n_, n_);
      for (int j : dependent_) da += vertices_[v](j) * d2[s][j];
      (*gradients)[2 * v][s] = da;
      (*gradients)[2 * v + 1][s] = -da;
    }
  }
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

void AffineMassFamily::Enclose(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                               const Eigen::VectorXd& c, const std::vector<int>& split,
                               std::vector<IntervalMatrix>* at_centre,
                               std::vector<std::vector<IntervalMatrix>>* slopes) {
  IntervalMatrix M_c;
  enclose_.Enclose(PointBox(c), &M_c, nullptr);
  std::vector<IntervalMatrix> dM;
  enclose_.Enclose(Box(lo, hi), nullptr, &dM);
  at_centre->assign(1, ToInterval(K_) + Weighted(M_c));
  slopes->assign(1, std::vector<IntervalMatrix>(split.size()));
  for (std::size_t s = 0; s < split.size(); ++s) (*slopes)[0][s] = Weighted(dM[split[s]]);
}

void AffineMassFamily::Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                std::vector<Eigen::MatrixXd>* values,
                                std::vector<std::vector<Eigen::MatrixXd>>* gradients) {
  Eigen::MatrixXd M;
  std::vector<Eigen::MatrixXd> dM;
  value_.Evaluate(q, &M, &dM);
  const Eigen::MatrixXd W = sqrt_w_.asDiagonal();
  values->assign(1, K_ + sigma_ * W * M * W);
  if (gradients != nullptr) {
    gradients->assign(1, std::vector<Eigen::MatrixXd>(split.size()));
    for (std::size_t s = 0; s < split.size(); ++s) {
      (*gradients)[0][s] = sigma_ * W * dM[split[s]] * W;
    }
  }
}

}  // namespace wg2
