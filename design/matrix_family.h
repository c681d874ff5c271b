// The functions the branch-and-bound of design/ bounds: a finite family of symmetric matrices
// A_l(q), l = 1..count, each a function of the joint positions built from M(q) and its derivatives,
// and the quantity sup_{q in box} max_l lambda_max(A_l(q)). docs/design.md:
//
//   zeta  >= sup |dM/dt(q, dq)|_2 over q-box x velocity box. dM/dt = sum_j dM/dq_j(q) dq_j is linear
//            in dq and the spectral norm is convex, so its maximum over the velocity box is reached
//            at a vertex (the velocity-vertex reduction); |A|_2 = max(lambda_max(A), lambda_max(-A))
//            and |A(-v)| = |A(v)|, so the family is {+A_v, -A_v} over half of the vertices
//            (MdotFamily). Only the velocities of coordinates M depends on enter (the others have
//            dM/dq_j = 0 identically).
//   M_*    = M_c + rho I with rho >= sup lambda_max(M(q) - M_c)       (AffineMassFamily: K = -M_c)
//   m_min <= inf lambda_min(M(q)) = -sup lambda_max(-M(q))              (AffineMassFamily: sigma = -1)
//   the bandwidth cap W M(q) W - Y >= 0 <=> sup lambda_max(Y - W M(q) W) <= 0  (K = Y, sigma = -1)
//
// Each family gives two things: enclosures for a box (the value at the box centre as a point
// interval evaluation, and the slopes dA_l/dq_k over the whole box), from which
// branch_and_bound.h builds a second-order (mean-value) bound; and real evaluations with gradients,
// for the lower bounds (grid plus Ceres refinement).
#ifndef WG2_DESIGN_MATRIX_FAMILY_H_
#define WG2_DESIGN_MATRIX_FAMILY_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "design/interval_linalg.h"
#include "observer/math/mass_matrix_eval.h"
#include "observer/robot_model.h"

namespace wg2 {

// A box [lo, hi] of joint positions with its centre (coordinates not split have lo = hi = centre).
struct PositionBox {
  Eigen::VectorXd lo, hi, centre;
};

// The enclosures of a family over a box: at_centre[l] encloses A_l(centre); slopes[l][s] encloses
// dA_l/dq_{split[s]} over the whole box.
struct FamilyEnclosure {
  std::vector<IntervalMatrix> at_centre;
  std::vector<std::vector<IntervalMatrix>> slopes;
};

// The real values of a family at a point q: values[l] = A_l(q); gradients[l][s] =
// dA_l/dq_{split[s]}(q) (empty unless asked for).
struct FamilyValues {
  std::vector<Eigen::MatrixXd> values;
  std::vector<std::vector<Eigen::MatrixXd>> gradients;
};

class MatrixFamily {
 public:
  virtual ~MatrixFamily() = default;
  virtual int count() const = 0;
  // Enclosures over `box`, which spans the coordinates in `split` (the others are at its centre).
  virtual FamilyEnclosure Enclose(const PositionBox& box, const std::vector<int>& split) = 0;
  // Real values at q, with the gradients along the coordinates in `split` when with_gradients.
  virtual FamilyValues Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split,
                                bool with_gradients) = 0;
  // An independent copy (own scratch): one per thread of a parallel branch-and-bound.
  virtual std::unique_ptr<MatrixFamily> Clone() const = 0;
};

// {+dM/dt(q, v), -dM/dt(q, v)} for the velocity vertices v of prod_j [-dq_max_j, dq_max_j] over the
// coordinates j in `dependent` (the first of them fixed at +dq_max: |A(-v)| = |A(v)|).
class MdotFamily : public MatrixFamily {
 public:
  MdotFamily(const RobotModel& model, std::vector<int> dependent);
  int count() const override { return static_cast<int>(2 * vertices_.size()); }
  FamilyEnclosure Enclose(const PositionBox& box, const std::vector<int>& split) override;
  FamilyValues Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split, bool with_gradients) override;
  std::unique_ptr<MatrixFamily> Clone() const override { return std::make_unique<MdotFamily>(*this); }
  // The velocity of family member l (the state at which a value is attained).
  Eigen::VectorXd Velocity(int l) const;

 private:
  int n_;
  std::vector<int> dependent_;
  std::vector<Eigen::VectorXd> vertices_;
  MassMatrixDouble value_;
  MassMatrixSecondDouble second_;
  MassMatrixInterval enclose_;
  MassMatrixSecondInterval enclose_second_;
};

// The single matrix A(q) = K + sigma W M(q) W, W = diag(sqrt(w_i)) (w_i > 0, w = 1 for W = I),
// sigma = +1 or -1, K a constant symmetric matrix (given in doubles, used exactly).
class AffineMassFamily : public MatrixFamily {
 public:
  AffineMassFamily(const RobotModel& model, const Eigen::MatrixXd& K, double sigma,
                   const Eigen::VectorXd& w);
  int count() const override { return 1; }
  FamilyEnclosure Enclose(const PositionBox& box, const std::vector<int>& split) override;
  FamilyValues Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split, bool with_gradients) override;
  std::unique_ptr<MatrixFamily> Clone() const override { return std::make_unique<AffineMassFamily>(*this); }

 private:
  IntervalMatrix Weighted(const IntervalMatrix& m) const;  // sigma W m W, in intervals
  int n_;
  Eigen::MatrixXd K_;
  double sigma_;
  Eigen::VectorXd sqrt_w_;       // for real evaluations
  IntervalMatrix weight_;        // sqrt(w_i w_j), enclosed
  MassMatrixDouble value_;
  MassMatrixInterval enclose_;
};

// A_l(q) + B(q) for every member A_l of `a` and the single member B of `b` (b.count() == 1): the
// direct form's decay condition dM/dt(q, v) + 2 alpha M(q) - (Y + Y^T) is MdotFamily plus
// AffineMassFamily. Enclosures and slopes add entrywise (both enclose their terms over the box).
class SumFamily : public MatrixFamily {
 public:
  SumFamily(std::unique_ptr<MatrixFamily> a, std::unique_ptr<MatrixFamily> b);
  int count() const override { return a_->count(); }
  FamilyEnclosure Enclose(const PositionBox& box, const std::vector<int>& split) override;
  FamilyValues Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split, bool with_gradients) override;
  std::unique_ptr<MatrixFamily> Clone() const override {
    return std::make_unique<SumFamily>(a_->Clone(), b_->Clone());
  }

 private:
  std::unique_ptr<MatrixFamily> a_, b_;
};

// The single matrix A(q) = sigma T^T M(q) T for a constant n x n matrix T (given in doubles, used
// exactly), sigma = +1 or -1. With T = Y^-1/2 its eigenvalues are those of the pencil (M(q), Y), the
// inverses of the eigenvalues of L = Y M(q)^-1.
class CongruentMassFamily : public MatrixFamily {
 public:
  CongruentMassFamily(const RobotModel& model, const Eigen::MatrixXd& T, double sigma);
  int count() const override { return 1; }
  FamilyEnclosure Enclose(const PositionBox& box, const std::vector<int>& split) override;
  FamilyValues Evaluate(const Eigen::VectorXd& q, const std::vector<int>& split, bool with_gradients) override;
  std::unique_ptr<MatrixFamily> Clone() const override { return std::make_unique<CongruentMassFamily>(*this); }

 private:
  IntervalMatrix Congruent(const IntervalMatrix& m) const;  // sigma T^T m T, in intervals
  Eigen::MatrixXd T_;
  double sigma_;
  IntervalMatrix T_interval_;
  MassMatrixDouble value_;
  MassMatrixInterval enclose_;
};

// Coordinates the mass matrix depends on over the workspace q-box; the others are not split by the
// branch-and-bound and their velocities drop out of dM/dt. Sound, for any serial chain:
//  - joint 1 never: it moves the whole chain rigidly about (or along) the fixed base axis z0, and
//    kinetic energy, hence M, is invariant under a rigid motion of everything (every link's COM
//    Jacobian and world inertia turn with it, M = sum m Jv^T Jv + Jw^T I0 Jw does not);
//  - joint k > 1 when the interval enclosure of dM/dq_k over the whole q-box is exactly {0} in
//    every entry: then M is constant along q_k on the (convex) box;
//  - the last joint when it turns a link symmetric about its axis (MassIndependentOfLastJoint,
//    observer/robot_model.h): interval arithmetic cannot see that cos^2 + sin^2 terms cancel.
std::vector<int> DependentCoordinates(const RobotModel& model);

}  // namespace wg2

#endif  // WG2_DESIGN_MATRIX_FAMILY_H_
