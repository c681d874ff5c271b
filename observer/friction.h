// Joint friction models (paper eqs 10-13, docs/conventions.md section 5), templated on the scalar so that the same
// code serves the run-time observer (double) and identification (ceres::Jet). tau_fri(dq) [N*m] is
// positive for positive velocity; the robot sees tau_d = tau_int - tau_fri(dq) (docs/conventions.md section 6).
//
// The piece of a piecewise-linear model is chosen from the value of dq (ScalarValue), so a Jet
// carries the derivative of the piece it falls in; breakpoints are data, not differentiated.
#ifndef WG2_OBSERVER_FRICTION_H_
#define WG2_OBSERVER_FRICTION_H_

#include <cmath>
#include <cstddef>

#include "observer/math/scalar.h"
#include "observer/robot_model.h"

namespace wg2 {

// Index of the piece that applies at velocity v: piece k lies between breakpoints[k-1] and
// breakpoints[k]. At a breakpoint b != 0 the piece on the side of zero velocity applies.
inline std::size_t FrictionPieceIndex(const PiecewiseLinearFriction& friction, double v) {
  std::size_t k = 0;
  const std::size_t count = friction.breakpoints.size();
  if (v > 0.0) {
    while (k < count && friction.breakpoints[k] < v) ++k;
  } else {
    while (k < count && friction.breakpoints[k] <= v) ++k;
  }
  return k;
}

// True when the model jumps at dq = 0 (0 is one of its breakpoints); its value there is then 0.
inline bool HasBreakpointAtZero(const PiecewiseLinearFriction& friction) {
  for (double b : friction.breakpoints) {
    if (b == 0.0) return true;
  }
  return false;
}

// Paper eqs 10-13: slopes[k] dq + intercepts[k] on the piece dq falls in; 0 at dq == 0 when the
// model jumps there ("at dq = 0 exactly the original models give 0", docs/conventions.md section 5).
template <typename T>
T PiecewiseFrictionTorque(const PiecewiseLinearFriction& friction, const T& dq) {
  const double v = ScalarValue(dq);
  if (v == 0.0 && HasBreakpointAtZero(friction)) return T(0.0);
  const std::size_t k = FrictionPieceIndex(friction, v);
  return T(friction.slopes[k]) * dq + T(friction.intercepts[k]);
}

// (coulomb + (stiction - coulomb) exp(-(dq/v_s)^2)) tanh(dq/v_e) + viscous dq: continuous at 0.
template <typename T>
T SmoothFrictionTorque(const SmoothFriction& friction, const T& dq) {
  using std::exp;
  using std::tanh;
  const T x = dq / T(friction.stribeck_velocity);
  const T level = T(friction.coulomb) + T(friction.stiction - friction.coulomb) * exp(-(x * x));
  return level * tanh(dq / T(friction.smoothing_velocity)) + T(friction.viscous) * dq;
}

// The friction torque of one joint in the given form. A smooth form that the joint lacks gives 0;
// ValidateRobotModel refuses a model that selects it without providing it.
template <typename T>
T FrictionTorque(const JointFriction& friction, FrictionForm form, const T& dq) {
  switch (form) {
    case FrictionForm::kOriginal:
      return PiecewiseFrictionTorque(friction.original, dq);
    case FrictionForm::kSimplified:
      return PiecewiseFrictionTorque(friction.simplified, dq);
    case FrictionForm::kSmooth:
      return friction.has_smooth ? SmoothFrictionTorque(friction.smooth, dq) : T(0.0);
  }
  return T(0.0);
}

// tau_fri(dq) for every joint of `model` in the given form, into `tau_fri` (sized dof).
template <typename Vector>
void ComputeFrictionTorques(const RobotModel& model, FrictionForm form, const Vector& dq,
                            Vector* tau_fri) {
  for (int i = 0; i < model.dof(); ++i) {
    (*tau_fri)(i) = FrictionTorque(model.joints[i].friction, form, dq(i));
  }
}

}  // namespace wg2

#endif  // WG2_OBSERVER_FRICTION_H_
