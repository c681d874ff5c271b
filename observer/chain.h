// The compact, scalar-templated form of a RobotModel that the dynamics (observer/dynamics.h) run on:
// per link, the joint type and direction, the constant part of its DH transform, and its mass
// properties, all in the scalar type Scalar (double, ceres::Jet or an interval).
//
// Each DH row A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) is kept as its constants: theta_i =
// theta0 + direction * q_i for a revolute joint, d_i = d0 + direction * q_i for a prismatic one, and
// a_i, cos/sin alpha_i. The dynamics apply the row axis by axis (ForwardKinematics), which is cheaper
// than 4 x 4 products. The constants are computed in Scalar arithmetic from the model's numbers, so an
// interval chain encloses the model exactly as written in its file.
//
// Typical use (not real-time: MakeChain validates sizes and may throw):
//   const wg2::RobotModel model = wg2::BuiltinWg2Model();
//   const wg2::ChainTpl<double, 2> chain = wg2::MakeChain<double, 2>(model);
//   wg2::DynamicsData<double, 2> data(chain.dof());
//   wg2::ComputeDynamics(chain, q, dq, &data);   // data.M, data.C, data.G, data.Mdot, ...
#ifndef WG2_OBSERVER_CHAIN_H_
#define WG2_OBSERVER_CHAIN_H_

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "observer/math/scalar.h"
#include "observer/robot_model.h"

namespace wg2 {

// std::array for a compile-time size N, std::vector for Eigen::Dynamic.
template <typename T, int N>
using PerJoint = std::conditional_t<N == Eigen::Dynamic, std::vector<T>, std::array<T, (N > 0 ? N : 1)>>;

template <typename Scalar>
struct ChainLink {
  JointType type = JointType::kRevolute;
  Scalar direction = Scalar(1);      // +1 or -1
  // The DH row's constants (the moving entry's value at q = 0 for theta or d).
  Scalar theta0 = Scalar(0), d0 = Scalar(0), a = Scalar(0);  // [rad], [m], [m]
  Scalar cos_theta0 = Scalar(1), sin_theta0 = Scalar(0);     // of theta0 (prismatic joints)
  Scalar cos_alpha = Scalar(1), sin_alpha = Scalar(0);       // of the twist alpha
  Scalar mass = Scalar(0);            // [kg]
  Vector3<Scalar> com;                // COM in frame {i} [m]
  Matrix3<Scalar> inertia;            // about the COM, axes of frame {i} [kg*m^2]
  Scalar armature = Scalar(0);        // reflected rotor inertia, added to M(i, i) [kg*m^2] or [kg]
};

template <typename Scalar, int N>
struct ChainTpl {
  static_assert(N == Eigen::Dynamic || N > 0, "N is a positive joint count or Eigen::Dynamic");
  using LinkType = ChainLink<Scalar>;

  PerJoint<LinkType, N> links;
  Vector3<Scalar> gravity;  // in frame {0} [m/s^2]

  int dof() const { return static_cast<int>(links.size()); }
};

using Chain2d = ChainTpl<double, 2>;
using ChainXd = ChainTpl<double, Eigen::Dynamic>;

// Builds the chain of `model` in scalar type Scalar. For a fixed N, throws std::invalid_argument
// when the model does not have N joints. The model is expected to be valid (ValidateRobotModel).
template <typename Scalar, int N>
ChainTpl<Scalar, N> MakeChain(const RobotModel& model) {
  using std::cos;
  using std::sin;
  ChainTpl<Scalar, N> chain;
  const int n = model.dof();
  if constexpr (N == Eigen::Dynamic) {
    chain.links.resize(n);
  } else {
    if (n != N) {
      throw std::invalid_argument("model '" + model.name + "' has " + std::to_string(n) +
                                  " joints; this build expects " + std::to_string(N));
    }
  }
  for (int i = 0; i < n; ++i) {
    const JointSpec& joint = model.joints[i];
    ChainLink<Scalar>& link = chain.links[i];
    link.type = joint.type;
    link.direction = Scalar(joint.direction);
    link.theta0 = Scalar(joint.dh.theta);
    link.d0 = Scalar(joint.dh.d);
    link.a = Scalar(joint.dh.a);
    link.cos_theta0 = cos(link.theta0);
    link.sin_theta0 = sin(link.theta0);
    link.cos_alpha = cos(Scalar(joint.dh.alpha));
    link.sin_alpha = sin(Scalar(joint.dh.alpha));
    link.mass = Scalar(joint.link.mass);
    link.com << Scalar(joint.link.com[0]), Scalar(joint.link.com[1]), Scalar(joint.link.com[2]);
    const LinkInertia& in = joint.link;
    link.inertia << Scalar(in.ixx), Scalar(in.ixy), Scalar(in.ixz),  //
        Scalar(in.ixy), Scalar(in.iyy), Scalar(in.iyz),              //
        Scalar(in.ixz), Scalar(in.iyz), Scalar(in.izz);
    link.armature = Scalar(joint.armature);
  }
  chain.gravity << Scalar(model.gravity[0]), Scalar(model.gravity[1]), Scalar(model.gravity[2]);
  return chain;
}

}  // namespace wg2

#endif  // WG2_OBSERVER_CHAIN_H_
