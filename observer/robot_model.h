// Robot model data: a serial chain of revolute and prismatic joints, each placed by a standard
// Denavit-Hartenberg row or by a fixed transform and an axis (URDF's form), with per-link mass properties, gravity, the workspace the gains are
// certified over, friction models per joint and the control-loop rate.
//
// This is plain data in SI units (m, kg, kg*m^2, rad, rad/s, N*m, s). It is filled by the YAML
// loader (observer/io/model_yaml.h) or built in code, checked by ValidateRobotModel(), and turned
// into the compact, scalar-templated form the dynamics use by MakeChain() (observer/chain.h).
//
// Kinematics, docs/conventions.md section 1: link i's frame {i} follows from frame {i-1} by
//   A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
// where for a revolute joint theta_i = dh.theta + direction * q_i (d_i = dh.d fixed) and for a
// prismatic joint d_i = dh.d + direction * q_i (theta_i = dh.theta fixed). WG2's joint 2 has
// theta_2 = -q2 - pi/2, i.e. dh.theta = -pi/2 and direction = -1: it turns about -z1.
//
// A placed joint (JointSpec::placement, docs/conventions.md section 1b) instead follows URDF: the
// body frame it moves is {i} = {i-1} * Trans(xyz) * Rot(rotation) * Motion(axis, q_i), with Motion a
// turn by q_i about the unit axis (revolute) or a shift by q_i along it (prismatic); its DH row is
// zero and its direction +1 (the axis carries the sign), and its link's mass properties are in {i}.
#ifndef WG2_OBSERVER_ROBOT_MODEL_H_
#define WG2_OBSERVER_ROBOT_MODEL_H_

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wg2 {

enum class JointType { kRevolute, kPrismatic };

// Which friction model the observer compensates (docs/conventions.md section 5, paper eqs 10-13).
enum class FrictionForm { kOriginal, kSimplified, kSmooth };

// Where the friction model enters the observer (docs/conventions.md section 6): "inside" puts tau_fri_hat(dq) into
// the observer's model term so the observer estimates tau_int directly; "after" adds it to the
// observer's lumped-disturbance estimate, as the paper does.
enum class FrictionPlacement { kInside, kAfter };

// Standard DH constants of one row; the entry the joint variable moves (theta for a revolute joint,
// d for a prismatic one) is its value at q = 0.
struct DhRow {
  double a = 0.0;      // [m]
  double alpha = 0.0;  // [rad]
  double d = 0.0;      // [m]
  double theta = 0.0;  // [rad]
};

// A joint's fixed placement in its parent body's frame {i-1} and its unit axis in the joint frame.
struct JointPlacement {
  std::array<double, 3> xyz{};  // [m], joint frame origin in {i-1}
  // Joint frame axes in {i-1}, row-major (files give it as rpy or as the matrix); a rotation.
  std::array<double, 9> rotation{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  std::array<double, 3> axis{0.0, 0.0, 1.0};  // unit, in the joint frame, sign included
};

// The rotation of roll-pitch-yaw angles (URDF's rpy: Rz(yaw) Ry(pitch) Rx(roll)), row-major.
std::array<double, 9> RotationFromRpy(const std::array<double, 3>& rpy);

// Mass properties of one link, in its body frame {i} (docs/conventions.md section 2).
struct LinkInertia {
  double mass = 0.0;                      // [kg]
  std::array<double, 3> com{};            // [m], COM position in frame {i}
  // Rotational inertia about the COM in the axes of frame {i} [kg*m^2]: the tensor's entries
  // (the off-diagonal ones as printed in the paper's Table 2, not negated products of inertia).
  double ixx = 0.0, iyy = 0.0, izz = 0.0, ixy = 0.0, iyz = 0.0, ixz = 0.0;
};

// Piecewise-linear friction torque tau_fri(dq) [N*m] (paper eqs 10-13). Pieces are ordered by
// increasing velocity: piece k covers (breakpoints[k-1], breakpoints[k]), with -inf and +inf at the
// ends, and has the value slopes[k] * dq + intercepts[k]. At a breakpoint b != 0 the value is that
// of the piece on the side of zero velocity; at dq = 0 exactly it is 0 (docs/conventions.md section 5).
struct PiecewiseLinearFriction {
  std::vector<double> breakpoints;  // [rad/s], strictly increasing
  std::vector<double> slopes;       // [N*m*s/rad], breakpoints.size() + 1 entries
  std::vector<double> intercepts;   // [N*m], breakpoints.size() + 1 entries
};

// Smooth friction, continuous at zero velocity (used by identification):
//   tau_fri(dq) = (coulomb + (stiction - coulomb) exp(-(dq / stribeck_velocity)^2))
//                 tanh(dq / smoothing_velocity) + viscous dq.
struct SmoothFriction {
  double coulomb = 0.0;             // [N*m]
  double stiction = 0.0;            // [N*m]
  double stribeck_velocity = 1.0;   // [rad/s], > 0
  double smoothing_velocity = 0.01; // [rad/s], > 0
  double viscous = 0.0;             // [N*m*s/rad]
};

struct JointFriction {
  PiecewiseLinearFriction original;    // paper eqs 10-11
  PiecewiseLinearFriction simplified;  // paper eqs 12-13
  bool has_smooth = false;
  SmoothFriction smooth;
};

struct JointSpec {
  std::string name;
  JointType type = JointType::kRevolute;
  DhRow dh;                   // zero for a placed joint
  double direction = 1.0;     // +1 or -1: sign of q in the moving DH entry (+1 for a placed joint)
  std::optional<JointPlacement> placement;  // set: placed by transform and axis, not by dh
  double gear_ratio = 1.0;    // motor turns per joint turn (cable drive), > 0
  // Reflected rotor inertia at the joint, J_motor * gear_ratio^2 [kg*m^2] ([kg] for a prismatic
  // joint), >= 0: it adds to M's diagonal (docs/notation.md). On a geared arm it dominates M at the
  // wrist; the WG2's cable drive has none to speak of (0).
  double armature = 0.0;
  double q_min = 0.0;         // [rad] or [m], certified workspace
  double q_max = 0.0;
  double dq_max = 0.0;        // [rad/s] or [m/s], |dq| <= dq_max in the certified workspace
  double torque_limit = 0.0;  // [N*m] or [N] at the joint, motor saturation (simulation)
  LinkInertia link;           // the link this joint moves (link i for joint i)
  JointFriction friction;
};

struct RobotModel {
  std::string name;
  double rate_hz = 1000.0;                     // control and observer loop rate [Hz]
  std::array<double, 3> gravity{0.0, 0.0, 0.0};  // gravity acceleration in frame {0} [m/s^2]
  FrictionForm friction_form = FrictionForm::kSimplified;
  FrictionPlacement friction_placement = FrictionPlacement::kInside;
  std::vector<JointSpec> joints;

  int dof() const { return static_cast<int>(joints.size()); }
};

// Bounds of a physical model (docs/conventions.md section 2a): far beyond any robot arm, but small
// enough that M(q), C(q, dq) dq, G(q) and dM/dt stay finite over the workspace for any joint count
// a model file can hold (with these, |M| < 1e20 kg*m^2 for a thousand joints). A model beyond them
// (e.g. dh.a = 1e300) would be "valid" with an infinite M and NaN eigenvalues.
inline constexpr double kMaxModelLength = 1e3;    // [m]: |dh.a|, |dh.d|, |com|, prismatic |limits|
inline constexpr double kMaxLinkMass = 1e6;       // [kg]
inline constexpr double kMaxLinkInertia = 1e12;   // [kg*m^2]: |inertia entries| (1e6 kg at 1e3 m)
inline constexpr double kMaxJointVelocity = 1e6;  // [rad/s or m/s]: velocity_limit
inline constexpr double kMaxGravity = 1e3;        // [m/s^2]: |gravity[k]| (about 100 g)

// One reason a model is not physical or not usable, with the field it concerns as a path such as
// "joints[1].link.inertia" (the YAML loader turns the path into file:line).
struct ModelProblem {
  std::string field;
  std::string reason;
};

// Checks everything a model must satisfy: finite numbers, positive mass, inertia about the COM
// positive definite and obeying the triangle inequality of its principal moments, direction +-1,
// non-empty position and velocity ranges, increasing friction breakpoints with matching lengths,
// positive rate and gear ratios, lengths, masses, inertias, velocity limits and gravity within the
// bounds above. Returns all problems found (empty when the model is valid).
std::vector<ModelProblem> ValidateRobotModel(const RobotModel& model);

// A lower bound of lambda_min(M(q)) that holds at every q: M(q) = diag(armature) + sum over the
// links of m J_v^T J_v + J_w^T R I R^T J_w, and that sum is positive semidefinite when every link's
// mass is >= 0 and its inertia positive semidefinite, so lambda_min(M(q)) >= min_i armature_i
// (Weyl). 0 (no bound) when some link's inertia is not clearly positive definite (or zero), or
// some joint has no armature. For a geared arm it is within a fraction of a percent of the true
// minimum (PUMA 560: 0.17071 against 0.17134 attained), where interval bounds of M over a wide
// 5-D box are loose by orders of magnitude.
double ArmatureLowerBound(const RobotModel& model);

// Whether M(q) does not depend on the last joint's position at all: a revolute last joint only turns
// the last link about its own axis, which changes no other link's motion, and that link's velocity
// and world inertia not either when its mass is symmetric about the axis (COM on the axis, inertia
// about the COM invariant under rotations about it). Decided exactly, on a DH row with alpha = 0
// (the axis is then frame {n}'s z through (-a, 0)): com.x = -a, com.y = 0, Ixx = Iyy and no product
// of inertia (the PUMA 560's wrist, whose flange is such a body). False for anything else (a placed
// joint, alpha != 0, a prismatic joint): then the searches treat the joint as any other.
bool MassIndependentOfLastJoint(const RobotModel& model);

const char* ToString(JointType type);
const char* ToString(FrictionForm form);
const char* ToString(FrictionPlacement placement);

// The inverses of ToString ("original", "simplified", "smooth"; "inside", "after"); nullopt for any
// other text. One table serves both directions (observer/enum_names.h).
std::optional<FrictionForm> FrictionFormFromString(std::string_view text);
std::optional<FrictionPlacement> FrictionPlacementFromString(std::string_view text);
// The same for a command's option: throws InputError("", 0, option, "'text' is not one of ...").
FrictionForm ParseFrictionForm(const std::string& text, const std::string& option);
FrictionPlacement ParseFrictionPlacement(const std::string& text, const std::string& option);

}  // namespace wg2

#endif  // WG2_OBSERVER_ROBOT_MODEL_H_
