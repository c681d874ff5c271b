#include "observer/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "observer/enum_names.h"
#include "observer/format.h"
#include "observer/io/input_error.h"

namespace wg2 {
namespace {

class ProblemList {
 public:
  void Add(std::string field, std::string reason) {
    problems_.push_back({std::move(field), std::move(reason)});
  }
  // True when v is finite; records a problem otherwise.
  bool Finite(const std::string& field, double v) {
    if (std::isfinite(v)) return true;
    Add(field, "must be a finite number, got " + FormatNumber(v, 17));
    return false;
  }
  // True when |v| <= bound; records a problem otherwise (v finite: Finite() reported the others).
  bool Within(const std::string& field, double v, double bound, const char* unit) {
    if (!std::isfinite(v) || std::abs(v) <= bound) return true;
    const DistinctNumbers shown = FormatDistinct(std::abs(v), bound);
    Add(field, (v < 0.0 ? "-" : "") + shown.a + " " + unit + " exceeds the bound |x| <= " + shown.b + " " + unit +
                   " of a physical model (docs/conventions.md section 2a): beyond it M(q) may overflow");
    return false;
  }
  std::vector<ModelProblem> Take() { return std::move(problems_); }

 private:
  std::vector<ModelProblem> problems_;
};

void CheckInertia(const std::string& field, const LinkInertia& link, ProblemList* problems) {
  bool finite = problems->Finite(field + ".mass", link.mass);
  for (int k = 0; k < 3; ++k) {
    finite &= problems->Finite(field + ".com[" + std::to_string(k) + "]", link.com[k]);
  }
  const std::pair<const char*, double> entries[] = {{"xx", link.ixx}, {"yy", link.iyy},
                                                    {"zz", link.izz}, {"xy", link.ixy},
                                                    {"yz", link.iyz}, {"xz", link.ixz}};
  for (const auto& [name, value] : entries) {
    finite &= problems->Finite(field + ".inertia." + name, value);
  }
  if (!finite) return;
  bool bounded = problems->Within(field + ".mass", link.mass, kMaxLinkMass, "kg");
  for (int k = 0; k < 3; ++k) {
    bounded &= problems->Within(field + ".com[" + std::to_string(k) + "]", link.com[k], kMaxModelLength, "m");
  }
  for (const auto& [name, value] : entries) {
    bounded &= problems->Within(field + ".inertia." + name, value, kMaxLinkInertia, "kg*m^2");
  }
  if (!bounded) return;
  if (!(link.mass > 0.0)) {
    problems->Add(field + ".mass", "must be positive, got " + FormatNumber(link.mass, 17) + " kg");
  }
  Eigen::Matrix3d inertia;
  inertia << link.ixx, link.ixy, link.ixz,  //
      link.ixy, link.iyy, link.iyz,         //
      link.ixz, link.iyz, link.izz;
  const Eigen::Vector3d principal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(principal(0) > 0.0)) {
    problems->Add(field + ".inertia", "must be positive definite; its smallest principal moment is " +
                                          FormatNumber(principal(0), 17) + " kg*m^2");
    return;
  }
  // A rigid body's principal moments satisfy I_a + I_b >= I_c (each is an integral of a sum of two
  // squared coordinates). Allow rounding of the eigen-decomposition, relative to the largest moment.
  const double slack = 1e-12 * principal(2);
  if (principal(0) + principal(1) < principal(2) - slack) {
    problems->Add(field + ".inertia",
                  "principal moments " + FormatNumber(principal(0), 17) + ", " + FormatNumber(principal(1), 17) + ", " +
                      FormatNumber(principal(2), 17) + " kg*m^2 violate the triangle inequality I1 + I2 >= I3");
  }
}

void CheckPiecewise(const std::string& field, const PiecewiseLinearFriction& friction,
                    ProblemList* problems) {
  const size_t pieces = friction.breakpoints.size() + 1;
  if (friction.slopes.size() != pieces) {
    problems->Add(field + ".slopes", "needs " + std::to_string(pieces) +
                                         " entries (one more than breakpoints), got " +
                                         std::to_string(friction.slopes.size()));
  }
  if (friction.intercepts.size() != pieces) {
    problems->Add(field + ".intercepts", "needs " + std::to_string(pieces) +
                                             " entries (one more than breakpoints), got " +
                                             std::to_string(friction.intercepts.size()));
  }
  for (size_t k = 0; k < friction.breakpoints.size(); ++k) {
    const std::string name = field + ".breakpoints[" + std::to_string(k) + "]";
    if (!problems->Finite(name, friction.breakpoints[k])) continue;
    if (k > 0 && !(friction.breakpoints[k] > friction.breakpoints[k - 1])) {
      problems->Add(name, "breakpoints must be strictly increasing, got " +
                              FormatNumber(friction.breakpoints[k - 1], 17) + " then " +
                              FormatNumber(friction.breakpoints[k], 17));
    }
  }
  for (size_t k = 0; k < friction.slopes.size(); ++k) {
    problems->Finite(field + ".slopes[" + std::to_string(k) + "]", friction.slopes[k]);
  }
  for (size_t k = 0; k < friction.intercepts.size(); ++k) {
    problems->Finite(field + ".intercepts[" + std::to_string(k) + "]", friction.intercepts[k]);
  }
}

void CheckSmooth(const std::string& field, const SmoothFriction& s, ProblemList* problems) {
  problems->Finite(field + ".coulomb", s.coulomb);
  problems->Finite(field + ".stiction", s.stiction);
  problems->Finite(field + ".viscous", s.viscous);
  if (problems->Finite(field + ".stribeck_velocity", s.stribeck_velocity) &&
      !(s.stribeck_velocity > 0.0)) {
    problems->Add(field + ".stribeck_velocity", "must be positive, got " + FormatNumber(s.stribeck_velocity, 17));
  }
  if (problems->Finite(field + ".smoothing_velocity", s.smoothing_velocity) &&
      !(s.smoothing_velocity > 0.0)) {
    problems->Add(field + ".smoothing_velocity",
                  "must be positive, got " + FormatNumber(s.smoothing_velocity, 17));
  }
}

// A placed joint: a finite placement within the length bound, a rotation matrix (orthonormal to
// 1e-9, determinant +1: files give 17 digits, URDF rpy converts to within 1e-15), a unit axis, and no
// DH row or direction besides it (the axis carries the sign).
void CheckPlacement(const std::string& field, const JointSpec& joint, ProblemList* problems) {
  const JointPlacement& placement = *joint.placement;
  for (int k = 0; k < 3; ++k) {
    const std::string name = field + ".origin.xyz[" + std::to_string(k) + "]";
    if (problems->Finite(name, placement.xyz[k])) problems->Within(name, placement.xyz[k], kMaxModelLength, "m");
  }
  bool finite = true;
  for (int k = 0; k < 9; ++k) {
    finite = problems->Finite(field + ".origin.rotation[" + std::to_string(k / 3) + "][" +
                                  std::to_string(k % 3) + "]",
                              placement.rotation[k]) &&
             finite;
  }
  if (finite) {
    const auto& r = placement.rotation;
    double worst = 0.0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const double dot = r[3 * a] * r[3 * b] + r[3 * a + 1] * r[3 * b + 1] + r[3 * a + 2] * r[3 * b + 2];
        worst = std::max(worst, std::abs(dot - (a == b ? 1.0 : 0.0)));
      }
    }
    const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                       r[2] * (r[3] * r[7] - r[4] * r[6]);
    if (worst > 1e-9 || !(det > 0.0)) {
      problems->Add(field + ".origin.rotation",
                    "must be a rotation (orthonormal, determinant +1), got |R R^T - I| = " +
                        FormatNumber(worst, 3) + ", det " + FormatNumber(det, 6));
    }
  }
  bool axis_finite = true;
  for (int k = 0; k < 3; ++k) {
    axis_finite = problems->Finite(field + ".axis[" + std::to_string(k) + "]", placement.axis[k]) && axis_finite;
  }
  if (axis_finite) {
    const double norm = std::sqrt(placement.axis[0] * placement.axis[0] + placement.axis[1] * placement.axis[1] +
                                  placement.axis[2] * placement.axis[2]);
    if (!(std::abs(norm - 1.0) <= 1e-9)) {
      problems->Add(field + ".axis", "must be a unit vector, got norm " + FormatNumber(norm, 17));
    }
  }
  if (joint.dh.a != 0.0 || joint.dh.alpha != 0.0 || joint.dh.d != 0.0 || joint.dh.theta != 0.0) {
    problems->Add(field + ".dh", "must be absent for a joint placed by origin and axis");
  }
  if (joint.direction != 1.0) {
    problems->Add(field + ".direction", "must be absent for a joint placed by origin and axis (the axis has the sign)");
  }
}

}  // namespace

std::array<double, 9> RotationFromRpy(const std::array<double, 3>& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]);
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  // Rz(yaw) Ry(pitch) Rx(roll), the fixed-axis x-y-z convention of URDF (and KDL::Rotation::RPY).
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
          sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,  //
          -sp,     cp * sr,                cp * cr};
}

namespace {

// Positive definite with room for the rounding of its leading principal minors (a few ulps each),
// or exactly zero (a point mass).
bool ClearlyPositiveSemidefinite(const LinkInertia& l) {
  const double e = 16.0 * std::numeric_limits<double>::epsilon();
  if (l.ixx == 0.0 && l.iyy == 0.0 && l.izz == 0.0 && l.ixy == 0.0 && l.iyz == 0.0 && l.ixz == 0.0) {
    return true;
  }
  if (!(l.ixx > 0.0)) return false;
  // The margins are relative: they bound the rounding only while no product is subnormal.
  constexpr double kSmallest = std::numeric_limits<double>::min();
  const double m2 = l.ixx * l.iyy - l.ixy * l.ixy;
  const double m2_size = l.ixx * l.iyy + l.ixy * l.ixy;
  if (!(e * m2_size >= kSmallest) || !(m2 > e * m2_size)) return false;
  const double det = l.ixx * (l.iyy * l.izz - l.iyz * l.iyz) - l.ixy * (l.ixy * l.izz - l.iyz * l.ixz) +
                     l.ixz * (l.ixy * l.iyz - l.iyy * l.ixz);
  const double size = std::fabs(l.ixx * l.iyy * l.izz) + std::fabs(l.ixx * l.iyz * l.iyz) +
                      std::fabs(l.ixy * l.ixy * l.izz) + 2.0 * std::fabs(l.ixy * l.iyz * l.ixz) +
                      std::fabs(l.ixz * l.ixz * l.iyy);
  return e * size >= kSmallest && det > e * size;
}

}  // namespace

double ArmatureLowerBound(const RobotModel& model) {
  double floor = std::numeric_limits<double>::infinity();
  for (const JointSpec& joint : model.joints) {
    if (!(joint.link.mass >= 0.0) || !ClearlyPositiveSemidefinite(joint.link)) return 0.0;
    floor = std::min(floor, joint.armature);
  }
  return model.joints.empty() || !(floor > 0.0) || !std::isfinite(floor) ? 0.0 : floor;
}

bool MassIndependentOfLastJoint(const RobotModel& model) {
  if (model.joints.size() < 2) return false;  // one joint: M is constant anyway, but joint 1 is the base
  const JointSpec& last = model.joints.back();
  const LinkInertia& l = last.link;
  return last.type == JointType::kRevolute && !last.placement && last.dh.alpha == 0.0 && l.com[0] == -last.dh.a &&
         l.com[1] == 0.0 && l.ixx == l.iyy && l.ixy == 0.0 && l.ixz == 0.0 && l.iyz == 0.0;
}

std::vector<ModelProblem> ValidateRobotModel(const RobotModel& model) {
  ProblemList problems;
  if (model.name.empty()) problems.Add("name", "must not be empty");
  if (problems.Finite("rate_hz", model.rate_hz) && !(model.rate_hz > 0.0)) {
    problems.Add("rate_hz", "must be positive, got " + FormatNumber(model.rate_hz, 17));
  }
  for (int k = 0; k < 3; ++k) {
    const std::string field = "gravity[" + std::to_string(k) + "]";
    if (problems.Finite(field, model.gravity[k])) problems.Within(field, model.gravity[k], kMaxGravity, "m/s^2");
  }
  if (model.joints.empty()) problems.Add("joints", "must list at least one joint");

  for (size_t i = 0; i < model.joints.size(); ++i) {
    const JointSpec& joint = model.joints[i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    if (joint.name.empty()) problems.Add(field + ".name", "must not be empty");
    for (size_t j = 0; j < i; ++j) {
      if (!joint.name.empty() && model.joints[j].name == joint.name) {
        problems.Add(field + ".name", "'" + joint.name + "' is already the name of joints[" +
                                          std::to_string(j) + "]");
      }
    }
    if (joint.placement) CheckPlacement(field, joint, &problems);
    if (problems.Finite(field + ".dh.a", joint.dh.a)) problems.Within(field + ".dh.a", joint.dh.a, kMaxModelLength, "m");
    problems.Finite(field + ".dh.alpha", joint.dh.alpha);
    if (problems.Finite(field + ".dh.d", joint.dh.d)) problems.Within(field + ".dh.d", joint.dh.d, kMaxModelLength, "m");
    problems.Finite(field + ".dh.theta", joint.dh.theta);
    if (joint.direction != 1.0 && joint.direction != -1.0) {
      problems.Add(field + ".direction", "must be 1 or -1, got " + FormatNumber(joint.direction, 17));
    }
    if (problems.Finite(field + ".gear_ratio", joint.gear_ratio) && !(joint.gear_ratio > 0.0)) {
      problems.Add(field + ".gear_ratio", "must be positive, got " + FormatNumber(joint.gear_ratio, 17));
    }
    if (problems.Finite(field + ".armature", joint.armature) && !(joint.armature >= 0.0)) {
      problems.Add(field + ".armature", "must be >= 0 (a rotor inertia), got " + FormatNumber(joint.armature, 17));
    }
    // Both ends checked (and reported) whatever the first gives.
    const bool min_finite = problems.Finite(field + ".position_limits[0]", joint.q_min);
    const bool max_finite = problems.Finite(field + ".position_limits[1]", joint.q_max);
    if (joint.type == JointType::kPrismatic) {  // a prismatic joint's travel is a length
      problems.Within(field + ".position_limits[0]", joint.q_min, kMaxModelLength, "m");
      problems.Within(field + ".position_limits[1]", joint.q_max, kMaxModelLength, "m");
    }
    if (min_finite && max_finite && !(joint.q_min < joint.q_max)) {
      problems.Add(field + ".position_limits", "must be an increasing range [min, max], got [" +
                                                   FormatNumber(joint.q_min, 17) + ", " + FormatNumber(joint.q_max, 17) + "]");
    }
    if (problems.Finite(field + ".velocity_limit", joint.dq_max) && !(joint.dq_max > 0.0)) {
      problems.Add(field + ".velocity_limit", "must be positive, got " + FormatNumber(joint.dq_max, 17));
    }
    problems.Within(field + ".velocity_limit", joint.dq_max, kMaxJointVelocity, joint.type == JointType::kRevolute ? "rad/s" : "m/s");
    if (problems.Finite(field + ".torque_limit", joint.torque_limit) &&
        !(joint.torque_limit > 0.0)) {
      problems.Add(field + ".torque_limit", "must be positive, got " + FormatNumber(joint.torque_limit, 17));
    }
    CheckInertia(field + ".link", joint.link, &problems);
    CheckPiecewise(field + ".friction.original", joint.friction.original, &problems);
    CheckPiecewise(field + ".friction.simplified", joint.friction.simplified, &problems);
    if (joint.friction.has_smooth) {
      CheckSmooth(field + ".friction.smooth", joint.friction.smooth, &problems);
    } else if (model.friction_form == FrictionForm::kSmooth) {
      problems.Add(field + ".friction.smooth",
                   "is required because friction.form is 'smooth', but it is missing");
    }
  }
  return problems.Take();
}

const char* ToString(JointType type) {
  return type == JointType::kRevolute ? "revolute" : "prismatic";
}

namespace {

constexpr EnumNames<FrictionForm, 3> kFrictionFormNames{{{{FrictionForm::kOriginal, "original"},
                                                         {FrictionForm::kSimplified, "simplified"},
                                                         {FrictionForm::kSmooth, "smooth"}}}};
constexpr EnumNames<FrictionPlacement, 2> kFrictionPlacementNames{
    {{{FrictionPlacement::kInside, "inside"}, {FrictionPlacement::kAfter, "after"}}}};

}  // namespace

const char* ToString(FrictionForm form) { return kFrictionFormNames.Name(form); }
const char* ToString(FrictionPlacement placement) { return kFrictionPlacementNames.Name(placement); }

std::optional<FrictionForm> FrictionFormFromString(std::string_view text) {
  return kFrictionFormNames.Find(text);
}
std::optional<FrictionPlacement> FrictionPlacementFromString(std::string_view text) {
  return kFrictionPlacementNames.Find(text);
}

FrictionForm ParseFrictionForm(const std::string& text, const std::string& option) {
  const std::optional<FrictionForm> form = FrictionFormFromString(text);
  if (!form) throw InputError("", 0, option, "'" + text + "' is not one of " + kFrictionFormNames.List());
  return *form;
}

FrictionPlacement ParseFrictionPlacement(const std::string& text, const std::string& option) {
  const std::optional<FrictionPlacement> placement = FrictionPlacementFromString(text);
  if (!placement) {
    throw InputError("", 0, option, "'" + text + "' is not one of " + kFrictionPlacementNames.List());
  }
  return *placement;
}

}  // namespace wg2
