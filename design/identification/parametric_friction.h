// The friction laws of observer/friction.h (paper eqs 10-13 and the smooth form) with the
// coefficients as scalars too, so that Ceres can differentiate with respect to them. observer/friction.h
// takes its coefficients as doubles (the observer's case); identification needs them as Jets. A test
// (tests/design/identification) checks that both give the same torque for double coefficients.
#ifndef WG2_DESIGN_IDENTIFICATION_PARAMETRIC_FRICTION_H_
#define WG2_DESIGN_IDENTIFICATION_PARAMETRIC_FRICTION_H_

#include <cmath>

namespace wg2 {

// One piece of eqs 10-13: slope dq + intercept.
template <typename T>
T PieceTorque(const T& slope, const T& intercept, double dq) {
  return slope * T(dq) + intercept;
}

// The smooth form (observer/friction.h SmoothFrictionTorque):
//   (coulomb + (stiction - coulomb) exp(-(dq/v_s)^2)) tanh(dq/v_e) + viscous dq.
// p = {coulomb, stiction, stribeck_velocity, smoothing_velocity, viscous}.
template <typename T>
T SmoothTorque(const T& coulomb, const T& stiction, const T& stribeck_velocity,
               const T& smoothing_velocity, const T& viscous, double dq) {
  using std::exp;
  using std::tanh;
  const T x = T(dq) / stribeck_velocity;
  const T level = coulomb + (stiction - coulomb) * exp(-(x * x));
  return level * tanh(T(dq) / smoothing_velocity) + viscous * T(dq);
}

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_PARAMETRIC_FRICTION_H_
