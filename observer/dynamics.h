// Rigid-body dynamics of a serial chain (DH rows or placed joints, observer/chain.h), templated on the scalar type: the one implementation the
// whole project uses, for double (run time), ceres::Jet (derivatives, identification) and intervals
// (certified bounds). docs/conventions.md section 6:
//
//   M(q) ddq + C(q, dq) dq + G(q) = tau + tau_d                       (paper eq 1, with tau_d)
//
// Algorithm: the link-Jacobian form of the Euler-Lagrange equations (Spong, Hutchinson and
// Vidyasagar, Robot Modeling and Control, ch. 7), general for any chain of revolute and prismatic
// joints. For link i with COM p_i, world inertia about the COM I_i^0 = R_i I_i R_i^T and COM
// Jacobian J_i = [Jv_i; Jw_i] (3 x n each):
//
//   M      = sum_i  m_i Jv_i^T Jv_i + Jw_i^T I_i^0 Jw_i
//   G      = -sum_i m_i Jv_i^T g                       (holding torque, g the gravity vector)
//   dM/dq_k, exactly, from the derivative of the Jacobians (no differencing):
//     d Jv_i[:, j] / dq_k = w_min(j,k) x Jv_i[:, max(j,k)],    w_j = Jw_i[:, j]
//     d Jw_i[:, j] / dq_k = w_k x w_j  for k < j, 0 otherwise
//     d I_i^0 / dq_k      = [w_k]x I_i^0 - I_i^0 [w_k]x          (w_k = Jw_i[:, k], 0 for k > i)
//   (the rotational products are formed in the axes of frame {i}, where I_i is constant:
//    Jw^T I_i^0 Jw = (R_i^T Jw)^T I_i (R_i^T Jw))
//     dM/dq_1 = 0: joint 1 moves the whole chain rigidly about (along) a base-fixed axis
//   Mdot   = sum_k dM/dq_k dq_k
//   C      = 1/2 (Mdot + B - B^T),  B[:, j] = (dM/dq_j) dq
//
// C is the Christoffel-consistent Coriolis matrix, C_kj = sum_i Gamma_kij dq_i with
// Gamma_kij = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k): Mdot - 2C is skew-symmetric and C(q, x) y =
// C(q, y) x. The functions here allocate nothing, for a fixed joint count N and for Eigen::Dynamic:
// DynamicsData holds every buffer, sized once at construction.
#ifndef WG2_OBSERVER_DYNAMICS_H_
#define WG2_OBSERVER_DYNAMICS_H_

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>  // cross products

#include "observer/chain.h"
#include "observer/math/scalar.h"

namespace wg2 {

// Workspace and results of the dynamics for one state (Pinocchio's Data). Construct once, outside
// any real-time loop, with the chain's joint count (ignored for a fixed N).
template <typename Scalar, int N>
struct DynamicsData {
  using Vector = VectorN<Scalar, N>;
  using Matrix = MatrixN<Scalar, N>;
  using Jacobian = Eigen::Matrix<Scalar, 3, N>;

  explicit DynamicsData(int dof) {
    const int n = (N == Eigen::Dynamic) ? dof : N;
    if constexpr (N == Eigen::Dynamic) {
      rotation.resize(n);
      origin.resize(n);
      axis.resize(n);
      joint_origin.resize(n);
      world_inertia.resize(n);
      composite_mass.resize(n);
      composite_moment.resize(n);
      composite_inertia.resize(n);
      body_force.resize(n);
      body_moment.resize(n);
      com.resize(n);
      Jv.resize(n);
      Jw.resize(n);
      Jw_local.resize(n);
      IJw.resize(n);
      dM_dq.resize(n);
    }
    for (int i = 0; i < n; ++i) {
      Jv[i].setZero(3, n);
      Jw[i].setZero(3, n);
      Jw_local[i].setZero(3, n);
      IJw[i].setZero(3, n);
      dM_dq[i].setZero(n, n);
    }
    M.setZero(n, n);
    Mdot.setZero(n, n);
    C.setZero(n, n);
    B.setZero(n, n);
    G.setZero(n);
    C_dq.setZero(n);
    dJv.setZero(3, n);
    dJw.setZero(3, n);
    SJw.setZero(3, n);
    A.setZero(n, n);
  }

  int dof() const { return static_cast<int>(M.rows()); }

  // Forward kinematics (ForwardKinematics).
  PerJoint<Matrix3<Scalar>, N> rotation;       // R_i: frame {i} in {0} (placed joint: times A(u), chain.h)
  PerJoint<Vector3<Scalar>, N> origin;         // o_i: origin of {i} in {0} [m]
  PerJoint<Vector3<Scalar>, N> axis;           // s_i = direction_i z_{i-1}: joint i's unit axis
  PerJoint<Vector3<Scalar>, N> joint_origin;   // a point of joint i's axis: o_{i-1}, or placed [m]
  PerJoint<Vector3<Scalar>, N> com;            // p_i: COM of link i in {0} [m]
  PerJoint<Jacobian, N> Jv;                    // COM linear-velocity Jacobian of link i
  PerJoint<Jacobian, N> Jw;                    // angular-velocity Jacobian of link i
  // Mass matrix (AccumulateMassMatrix), reused by dM/dq: the rotational terms are computed in the
  // axes of frame {i}, where the link's inertia is constant (no R_i I_i R_i^T).
  PerJoint<Jacobian, N> Jw_local;              // R_i^T Jw_i
  PerJoint<Jacobian, N> IJw;                   // I_i R_i^T Jw_i
  // Dynamics.
  Matrix M;                      // mass matrix [kg*m^2]
  PerJoint<Matrix, N> dM_dq;     // dM/dq_k (ComputeMassMatrixDerivatives)
  Matrix Mdot;                   // dM/dt = sum_k dM/dq_k dq_k
  Matrix C;                      // Christoffel-consistent Coriolis matrix
  Vector C_dq;                   // C(q, dq) dq [N*m]
  Vector G;                      // gravity (holding) torque [N*m]
  // Scratch.
  Matrix B, A;
  Jacobian dJv, dJw, SJw;
  // The composite-body path of ComputeObserverTerms (base axes).
  PerJoint<Matrix3<Scalar>, N> world_inertia;      // R_i I_i R_i^T, about the COM
  PerJoint<Scalar, N> composite_mass;              // sum over bodies k >= i of m_k
  PerJoint<Vector3<Scalar>, N> composite_moment;   // sum m_k p_k
  PerJoint<Matrix3<Scalar>, N> composite_inertia;  // sum I0_k + m_k (|p_k|^2 E - p_k p_k^T), about 0
  PerJoint<Vector3<Scalar>, N> body_force, body_moment;  // velocity-product force, moment about COM
};

// Link frames, joint axes and points, and COM positions at q (ForwardKinematics without the
// Jacobians).
template <typename Scalar, int N>
void ForwardPoses(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                  DynamicsData<Scalar, N>* data) {
  using std::cos;
  using std::sin;
  const int n = chain.dof();
  // Frame {i-1}'s axes and origin in {0}.
  Vector3<Scalar> x_prev(Scalar(1), Scalar(0), Scalar(0)), y_prev(Scalar(0), Scalar(1), Scalar(0)),
      z_prev(Scalar(0), Scalar(0), Scalar(1)), o_prev = Vector3<Scalar>::Zero();
  for (int i = 0; i < n; ++i) {
    const ChainLink<Scalar>& link = chain.links[i];
    if (link.placed) {
      // A placed joint's frame: {i-1} moved by its constant transform, whose z is the joint axis
      // (chain.h). Its DH row below is zero.
      const Matrix3<Scalar>& P = link.placement_rotation;
      o_prev += x_prev * link.placement_translation(0) + y_prev * link.placement_translation(1) +
                z_prev * link.placement_translation(2);
      const Vector3<Scalar> x = x_prev * P(0, 0) + y_prev * P(1, 0) + z_prev * P(2, 0);
      const Vector3<Scalar> y = x_prev * P(0, 1) + y_prev * P(1, 1) + z_prev * P(2, 1);
      z_prev = x_prev * P(0, 2) + y_prev * P(1, 2) + z_prev * P(2, 2);
      x_prev = x;
      y_prev = y;
    }
    // Joint i moves about / along z_{i-1} through o_{i-1}.
    data->axis[i] = link.direction * z_prev;
    data->joint_origin[i] = o_prev;
    // A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), applied to frame {i-1} axis by axis (cheaper than a
    // 3 x 3 product): Rz(theta) turns x, y about z; Rx(alpha) then turns y, z about the new x.
    Scalar c, s, d;
    if (link.type == JointType::kRevolute) {
      const Scalar theta = link.theta0 + link.direction * q(i);
      c = cos(theta);
      s = sin(theta);
      d = link.d0;
    } else {
      c = link.cos_theta0;
      s = link.sin_theta0;
      d = link.d0 + link.direction * q(i);
    }
    const Vector3<Scalar> x = c * x_prev + s * y_prev;
    const Vector3<Scalar> y_turned = c * y_prev - s * x_prev;
    const Vector3<Scalar> y = link.cos_alpha * y_turned + link.sin_alpha * z_prev;
    const Vector3<Scalar> z = link.cos_alpha * z_prev - link.sin_alpha * y_turned;
    Matrix3<Scalar>& R = data->rotation[i];
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = z;
    data->origin[i] = o_prev + d * z_prev + link.a * x;
    data->com[i] = data->origin[i] + R * link.com;
    x_prev = x;
    y_prev = y;
    z_prev = z;
    o_prev = data->origin[i];
  }
}

// Link frames, joint axes, COM positions and the COM Jacobians Jv_i, Jw_i at q (their columns from
// joint `first` on: those before it are left as they were, see ComputeMassMatrixDerivatives).
template <typename Scalar, int N>
void ForwardKinematics(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                       DynamicsData<Scalar, N>* data, int first = 0) {
  ForwardPoses(chain, q, data);
  const int n = chain.dof();
  // Jacobians: column j of link i (j <= i) from joint j's axis s_j through its point o_{j-1}.
  for (int i = first; i < n; ++i) {
    // Columns j > i stay zero from DynamicsData's constructor: nothing writes them.
    auto& Jv = data->Jv[i];
    auto& Jw = data->Jw[i];
    for (int j = first; j <= i; ++j) {
      const Vector3<Scalar>& s = data->axis[j];
      if (chain.links[j].type == JointType::kRevolute) {
        const Vector3<Scalar> r = data->com[i] - data->joint_origin[j];
        Jv.col(j) = s.cross(r);
        Jw.col(j) = s;
      } else {
        Jv.col(j) = s;
        Jw.col(j).setZero();
      }
    }
  }
}

namespace internal {

// M from the kinematics already in data; also leaves R_i^T Jw_i and I_i R_i^T Jw_i in data. Only
// M's block of rows and columns first.. (ComputeMassMatrixDerivatives), the rest zero.
template <typename Scalar, int N>
void AccumulateMassMatrix(const ChainTpl<Scalar, N>& chain, DynamicsData<Scalar, N>* data, int first = 0) {
  const int n = chain.dof();
  data->M.setZero();
  // Link i enters the entries (a, b) with a, b <= i alone: the block needs the links from `first` on.
  for (int i = first; i < n; ++i) {
    const auto& Jv = data->Jv[i];
    const auto& Jw = data->Jw[i];
    // The rotational part in the axes of frame {i}, where the inertia is constant:
    // Jw^T R I R^T Jw = (R^T Jw)^T I (R^T Jw). One product at a time into preallocated buffers: a
    // nested lazyProduct makes Eigen evaluate the inner product into a heap temporary when N is
    // Eigen::Dynamic.
    const int cols = i + 1 - first;  // joints beyond i do not move link i: those columns are zero
    data->Jw_local[i].middleCols(first, cols).noalias() =
        data->rotation[i].transpose().lazyProduct(Jw.middleCols(first, cols));
    data->IJw[i].middleCols(first, cols).noalias() =
        chain.links[i].inertia.lazyProduct(data->Jw_local[i].middleCols(first, cols));
    data->M.block(first, first, cols, cols).noalias() +=
        chain.links[i].mass * Jv.middleCols(first, cols).transpose().lazyProduct(Jv.middleCols(first, cols));
    data->M.block(first, first, cols, cols).noalias() +=
        data->Jw_local[i].middleCols(first, cols).transpose().lazyProduct(data->IJw[i].middleCols(first, cols));
  }
  // The rotor turns with its joint at gear_ratio times its rate: its kinetic energy
  // 1/2 armature dq_i^2 adds armature to M(i, i) alone, constant, so dM/dq, C and G keep none of it.
  for (int i = first; i < n; ++i) data->M(i, i) += chain.links[i].armature;
}

// dM/dq_k from the kinematics already in data and Jw_local, IJw (AccumulateMassMatrix first), in
// the block of rows and columns first.. for k > first (the rest zero).
template <typename Scalar, int N>
void AccumulateMassMatrixDerivatives(const ChainTpl<Scalar, N>& chain,
                                     DynamicsData<Scalar, N>* data, int first = 0) {
  const int n = chain.dof();
  for (int k = 0; k < n; ++k) data->dM_dq[k].setZero();
  auto& dJv = data->dJv;
  auto& dJw = data->dJw;
  auto& SJw = data->SJw;
  for (int i = first; i < n; ++i) {
    const auto& Jv = data->Jv[i];
    const auto& Jw = data->Jw[i];
    const auto& Jl = data->Jw_local[i];
    const auto& IJw = data->IJw[i];
    const Scalar m = chain.links[i].mass;
    // Joints beyond i do not move link i. Joint 1 moves the whole chain rigidly about (along) an
    // axis fixed in the base, which changes no link's kinetic energy: dM/dq_1 = 0, so k starts at
    // the second joint (and after `first`: dM_ab/dq_k = 0 for k <= min(a, b), mass_matrix_eval.h).
    // Only the columns first..i: joints beyond i do not move link i.
    const int cols = i + 1 - first;
    for (int k = std::max(1, first + 1); k <= i; ++k) {
      const Vector3<Scalar> wk = Jw.col(k);
      const Vector3<Scalar> wk_local = Jl.col(k);
      for (int j = first; j <= i; ++j) {
        dJv.col(j) = (j < k) ? Vector3<Scalar>(Jw.col(j).cross(Jv.col(k)))
                             : Vector3<Scalar>(wk.cross(Jv.col(j)));
        // Rotational terms in the axes of {i}, like IJw: R^T (a x b) = (R^T a) x (R^T b).
        SJw.col(j) = wk_local.cross(Jl.col(j));  // [w_k]x Jw
        if (k < j) {
          dJw.col(j) = SJw.col(j);
        } else {
          dJw.col(j).setZero();
        }
      }
      // With dI0/dq_k = [wk]x I0 - I0 [wk]x and [wk]x^T = -[wk]x, and every product a dot product
      // of vectors in one frame (so frame {i}'s axes serve for the rotational ones):
      //   Jw^T dI0 Jw = -(SJw^T IJw) - (SJw^T IJw)^T,   SJw = [wk]x Jw,  IJw = I0 Jw,
      // hence dM_i/dq_k = A + A^T with A = m Jv^T dJv + IJw^T dJw - SJw^T IJw.
      auto A = data->A.topLeftCorner(cols, cols);
      A.noalias() = m * Jv.middleCols(first, cols).transpose().lazyProduct(dJv.middleCols(first, cols));
      A.noalias() += IJw.middleCols(first, cols).transpose().lazyProduct(dJw.middleCols(first, cols));
      A.noalias() -= SJw.middleCols(first, cols).transpose().lazyProduct(IJw.middleCols(first, cols));
      data->dM_dq[k].block(first, first, cols, cols) += A + A.transpose();
    }
  }
}

}  // namespace internal

// M(q): the joint-space mass matrix (symmetric positive definite for a valid model).
template <typename Scalar, int N>
void ComputeMassMatrix(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                       DynamicsData<Scalar, N>* data) {
  ForwardKinematics(chain, q, data);
  internal::AccumulateMassMatrix(chain, data);
}

// M(q) and its partial derivatives dM/dq_k (data->dM_dq[k]). With first > 0, only their block of
// rows and columns first.. (and dM/dq_k for k > first; the rest zero, the Jacobians' columns before
// `first` stale): the entries the frame invariance re-evaluates (observer/math/mass_matrix_eval.h),
// at a fraction of the cost (on a 6-DOF arm the block from joint 2 has 55 of the 91 link-entry
// products, from joint 3 30).
template <typename Scalar, int N>
void ComputeMassMatrixDerivatives(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                                  DynamicsData<Scalar, N>* data, int first = 0) {
  ForwardKinematics(chain, q, data, first);
  internal::AccumulateMassMatrix(chain, data, first);
  internal::AccumulateMassMatrixDerivatives(chain, data, first);
}

// G(q) from the kinematics already in data (call ForwardKinematics or a Compute* function first).
template <typename Scalar, int N>
void AccumulateGravity(const ChainTpl<Scalar, N>& chain, DynamicsData<Scalar, N>* data) {
  data->G.setZero();
  for (int i = 0; i < chain.dof(); ++i) {
    data->G.head(i + 1).noalias() -=
        chain.links[i].mass * data->Jv[i].leftCols(i + 1).transpose().lazyProduct(chain.gravity);
  }
}

// G(q) = dP/dq, P = -sum_i m_i g . p_i: the torque that holds the chain still against gravity.
template <typename Scalar, int N>
void ComputeGravity(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                    DynamicsData<Scalar, N>* data) {
  ForwardKinematics(chain, q, data);
  AccumulateGravity(chain, data);
}

// Everything at (q, dq): M, dM/dq_k, Mdot, C, C dq and G.
template <typename Scalar, int N>
void ComputeDynamics(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                     const VectorN<Scalar, N>& dq, DynamicsData<Scalar, N>* data) {
  ComputeMassMatrixDerivatives(chain, q, data);
  AccumulateGravity(chain, data);
  const int n = chain.dof();
  // dM/dq_1 = 0 (AccumulateMassMatrixDerivatives): joint 1 adds nothing to Mdot, and B's first
  // column is zero.
  data->Mdot.setZero();
  data->B.col(0).setZero();
  for (int k = 1; k < n; ++k) {
    data->Mdot += data->dM_dq[k] * dq(k);
    data->B.col(k).noalias() = data->dM_dq[k].lazyProduct(dq);
  }
  data->C = Scalar(0.5) * (data->Mdot + data->B - data->B.transpose());
  data->C_dq.noalias() = data->C.lazyProduct(dq);
}

namespace internal {

// M, C(q, dq) dq and G from the poses alone (ForwardPoses first), in base axes, without Jacobians or
// dM/dq: O(n^2) for M, O(n) for C dq and G.
//
// M by composite bodies (Walker and Orin 1982): the bodies k >= j, moved rigidly by a unit rate of
// joint j, carry the momentum f = s_j x (h_j - M_j p_j), L_j = I_j(p_j) s_j about the axis point p_j
// (revolute), or f = M_j s_j, L_j = (h_j - M_j p_j) x s_j (prismatic), where M_j, h_j = sum m_k p_k and
// I_j(p) are the composite's mass, first moment and inertia about p; then M_ij = s_i . L about p_i
// (revolute i), s_i . f (prismatic i), with L about p_i = L about p_{i+1} + (p_{i+1} - p_i) x f. The
// inertia about p comes from the one about the origin, J = sum I0_k + m_k S(p_k) with
// S(x) = |x|^2 E - x x^T: I(p) = J + (M |p|^2 - 2 h . p) E + h p^T + p h^T - M p p^T.
//
// C dq: the velocity-product torques of Newton-Euler with ddq = 0 and no gravity (Luh, Walker and
// Paul). Forward, body i-1's material point at joint i's axis point p_i accelerates at
//   a(p_i) = a(p_{i-1}) + alpha_{i-1} x r + w_{i-1} x (w_{i-1} x r),   r = p_i - p_{i-1};
// a revolute joint adds w_i = w_{i-1} + s_i dq_i, alpha_i = alpha_{i-1} + w_{i-1} x s_i dq_i (points on
// its axis keep their acceleration), a prismatic one the Coriolis term 2 w_{i-1} x s_i dq_i. Body i's
// force is m_i a(COM_i), its moment about the COM I0_i alpha_i + w_i x I0_i w_i. Backward, the force F
// and moment N about p_j of the bodies k >= j give tau_j = s_j . N (revolute), s_j . F (prismatic).
// G the same way with the forces -m_k g: F = -M_j g, N = (h_j - M_j p_j) x (-g).
//
// It equals the Jacobian form of ComputeDynamics up to rounding (tests/observer/dynamics_invariants_test.cc).
template <typename Scalar, int N>
void AccumulateCompositeBodyTerms(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& dq,
                                  DynamicsData<Scalar, N>* data) {
  const int n = chain.dof();
  const Matrix3<Scalar> identity = Matrix3<Scalar>::Identity();
  // Forward: world inertias and the velocity-product forces of each body.
  Vector3<Scalar> w = Vector3<Scalar>::Zero(), alpha = Vector3<Scalar>::Zero(), accel = Vector3<Scalar>::Zero();
  for (int i = 0; i < n; ++i) {
    const ChainLink<Scalar>& link = chain.links[i];
    const Vector3<Scalar>& p = data->joint_origin[i];
    if (i > 0) {
      const Vector3<Scalar> r = p - data->joint_origin[i - 1];
      accel += alpha.cross(r) + w.cross(w.cross(r));
    }
    const Vector3<Scalar> joint_rate = data->axis[i] * dq(i);
    if (link.type == JointType::kRevolute) {
      alpha += w.cross(joint_rate);
      w += joint_rate;
    } else {
      accel += Scalar(2) * w.cross(joint_rate);
    }
    const Matrix3<Scalar>& R = data->rotation[i];
    Matrix3<Scalar>& I0 = data->world_inertia[i];
    I0.noalias() = R * link.inertia.lazyProduct(R.transpose());
    const Vector3<Scalar> rc = data->com[i] - p;
    data->body_force[i] = link.mass * (accel + alpha.cross(rc) + w.cross(w.cross(rc)));
    data->body_moment[i] = I0 * alpha + w.cross(I0 * w);
  }
  // Backward: composites, C dq and G.
  Vector3<Scalar> force = Vector3<Scalar>::Zero(), moment = Vector3<Scalar>::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const ChainLink<Scalar>& link = chain.links[j];
    const Vector3<Scalar>& c = data->com[j];
    const Vector3<Scalar>& p = data->joint_origin[j];
    Scalar mass = link.mass;
    Vector3<Scalar> first = link.mass * c;
    Matrix3<Scalar> inertia = data->world_inertia[j] + link.mass * (c.squaredNorm() * identity - c * c.transpose());
    if (j + 1 < n) {
      mass += data->composite_mass[j + 1];
      first += data->composite_moment[j + 1];
      inertia += data->composite_inertia[j + 1];
      moment += (data->joint_origin[j + 1] - p).cross(force);  // about p_j
    }
    data->composite_mass[j] = mass;
    data->composite_moment[j] = first;
    data->composite_inertia[j] = inertia;
    force += data->body_force[j];
    moment += data->body_moment[j] + (c - p).cross(data->body_force[j]);
    const Vector3<Scalar>& s = data->axis[j];
    const Vector3<Scalar> lever = first - mass * p;  // h_j - M_j p_j
    if (link.type == JointType::kRevolute) {
      data->C_dq(j) = s.dot(moment);
      data->G(j) = s.dot(lever.cross(-chain.gravity));
    } else {
      data->C_dq(j) = s.dot(force);
      data->G(j) = -mass * s.dot(chain.gravity);
    }
  }
  // M, column by column.
  for (int j = 0; j < n; ++j) {
    const ChainLink<Scalar>& link = chain.links[j];
    const Vector3<Scalar>& s = data->axis[j];
    const Vector3<Scalar>& p = data->joint_origin[j];
    const Scalar& mass = data->composite_mass[j];
    const Vector3<Scalar>& h = data->composite_moment[j];
    const Vector3<Scalar> lever = h - mass * p;
    Vector3<Scalar> f, L;
    if (link.type == JointType::kRevolute) {
      // I(p_j) s_j, without forming I(p_j).
      const Scalar ps = p.dot(s);
      L = data->composite_inertia[j] * s + (mass * p.squaredNorm() - Scalar(2) * h.dot(p)) * s + ps * h +
          h.dot(s) * p - (mass * ps) * p;
      f = s.cross(lever);
    } else {
      f = mass * s;
      L = lever.cross(s);
    }
    for (int i = j; i >= 0; --i) {
      if (i < j) L += (data->joint_origin[i + 1] - data->joint_origin[i]).cross(f);
      const Scalar value = chain.links[i].type == JointType::kRevolute ? data->axis[i].dot(L) : data->axis[i].dot(f);
      data->M(i, j) = value;
      data->M(j, i) = value;
    }
    data->M(j, j) += link.armature;
  }
}

}  // namespace internal

// What the observer and a simulation need at (q, dq): M, C(q, dq) dq and G. Up to two joints by the
// Jacobian form of ComputeDynamics, the cheaper there (dM/dq_1 = 0 leaves one dM/dq_k: 82 against
// 100 ns for the WG2), from three by composite bodies and Newton-Euler (above). Only M, C_dq and G
// (and the poses) are to be read after it.
template <typename Scalar, int N>
void ComputeObserverTerms(const ChainTpl<Scalar, N>& chain, const VectorN<Scalar, N>& q,
                          const VectorN<Scalar, N>& dq, DynamicsData<Scalar, N>* data) {
  if (chain.dof() <= 2) {
    ComputeDynamics(chain, q, dq, data);
    return;
  }
  ForwardPoses(chain, q, data);
  internal::AccumulateCompositeBodyTerms(chain, dq, data);
}

}  // namespace wg2

#endif  // WG2_OBSERVER_DYNAMICS_H_
