// M(q) and its first and second partial derivatives, evaluated through the one templated dynamics
// (observer/dynamics.h, ComputeMassMatrixDerivatives) in the scalar types design/ needs:
//   double                  real evaluations (lower bounds, samples of the bandwidth cap);
//   ceres::Jet<double, 1>   d/dq_k of dM/dq_j at a point (gradients of |dM/dt| for Ceres);
//   wg2::Interval           enclosures of M and dM/dq_k over a box (certified bounds);
//   ceres::Jet<Interval, 1> enclosures of dM/dq_j and of d^2 M / dq_j dq_k over a box (the
//                           mean-value form of dM/dt in the branch-and-bound).
// Each scalar type is instantiated in its own translation unit (mass_matrix_eval_*.cc), so the
// heavy template code is compiled once and in parallel. Not real-time: allocates, owns scratch.
#ifndef WG2_DESIGN_MASS_MATRIX_EVAL_H_
#define WG2_DESIGN_MASS_MATRIX_EVAL_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "design/interval_linalg.h"
#include "observer/robot_model.h"

namespace wg2 {

// Double: M(q) and dM/dq_k(q), k = 0..n-1.
class MassMatrixDouble {
 public:
  explicit MassMatrixDouble(const RobotModel& model);
  ~MassMatrixDouble();
  void Evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* M, std::vector<Eigen::MatrixXd>* dM_dq);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Jet<double, 1> seeded on q_k: d2M[j] = d/dq_k (dM/dq_j) at q, j = 0..n-1.
class MassMatrixSecondDouble {
 public:
  explicit MassMatrixSecondDouble(const RobotModel& model);
  ~MassMatrixSecondDouble();
  void Evaluate(const Eigen::VectorXd& q, int k, std::vector<Eigen::MatrixXd>* d2M);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Interval: M and dM/dq_k enclosed over every q in the box `q` (a point interval gives a rigorous
// enclosure of the value at that point).
class MassMatrixInterval {
 public:
  explicit MassMatrixInterval(const RobotModel& model);
  ~MassMatrixInterval();
  void Enclose(const IntervalVector& q, IntervalMatrix* M, std::vector<IntervalMatrix>* dM_dq);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Jet<Interval, 1> seeded on q_k: d2M[j] encloses d/dq_k (dM/dq_j) over every q in the box.
class MassMatrixSecondInterval {
 public:
  explicit MassMatrixSecondInterval(const RobotModel& model);
  ~MassMatrixSecondInterval();
  void Enclose(const IntervalVector& q, int k, std::vector<IntervalMatrix>* d2M);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wg2

#endif  // WG2_DESIGN_MASS_MATRIX_EVAL_H_
