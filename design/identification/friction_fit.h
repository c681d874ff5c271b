// Fits of the friction models of paper eqs 10-13 and of a smooth model to friction points (velocity,
// friction torque) with Ceres, robust loss and standard errors (paper section 3.3, Figure 4).
//
// Piecewise-linear forms ("original" eqs 10-11, "simplified" eqs 12-13): pieces between breakpoints
// b_1 < ... < b_m (observer/robot_model.h: PiecewiseLinearFriction), each with its own line
// tau = s_k dq + c_k. When 0 is not a breakpoint (the simplified form's linear zone, eqs 12-13
// "-0.1 < dq < 0.1: 1.210 dq"), the piece containing 0 passes through the origin: its intercept is
// held at 0 (a Ceres SubsetManifold), because friction vanishes at rest. When 0 is a breakpoint (the
// original form), the two sides are independent and the model jumps there.
//   Breakpoints given (fixed), or fitted: each breakpoint other than 0 moves over the gaps between
//   consecutive point velocities between its neighbours, on its own side of 0 (coordinate descent
//   over the gaps, robust cost, until no move improves). The data only say in which gap a breakpoint
//   lies: the estimate is where the two adjacent lines cross when that is inside the gap (a kink,
//   like eq 10's at +-0.5), else the gap's middle; the gap is reported as its uncertainty.
// Smooth form (observer/robot_model.h: SmoothFriction), continuous at 0:
//   tau = (F_c + (F_s - F_c) exp(-(dq / v_s)^2)) tanh(dq / v_e) + b dq
//   with bounds F_c, F_s >= 0, v_s in [1e-3, 100], v_e in [min_smoothing_velocity, 1], several starts
//   (v_s, v_e); a parameter that ends on its bound is held there and reported so.
//
// Robust loss: a least-squares fit first, then Huber with scale delta = 1.345 sigma, sigma =
// 1.4826 MAD of the least-squares residuals (the classical 95%-efficiency choice), unless given.
// Standard errors: ceres::Covariance (DENSE_SVD, the loss applied) times the residual variance
// s^2 = sum w_i r_i^2 / (n - p), w_i the Huber weights: the points' noise is not known beforehand.
#ifndef WG2_DESIGN_IDENTIFICATION_FRICTION_FIT_H_
#define WG2_DESIGN_IDENTIFICATION_FRICTION_FIT_H_

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "design/identification/friction_points.h"
#include "observer/robot_model.h"

namespace wg2 {

struct FrictionFitOptions {
  double loss_scale = 0.0;            // [N*m] Huber delta; 0: automatic (see the file comment)
  bool robust = true;                 // false: plain least squares
  double near_zero_speed = 0.2;       // [rad/s] |dq| below this counts as "near zero" in rms_near_zero
  double min_smoothing_velocity = 1e-3;  // [rad/s] lower bound of v_e
  double smoothing_velocity = 0.0;    // [rad/s] > 0: v_e held at this value, not fitted
  int max_iterations = 100;           // per Ceres solve
  double time_limit_seconds = 30.0;   // per Ceres solve
  bool progress = false;              // a line per fit on stderr
  // False when a value is unusable, with "option: reason" in *why (the Ceres habit).
  bool IsValid(std::string* why = nullptr) const;
};

// One fitted coefficient (a slope, an intercept, or a smooth-form parameter).
struct FittedCoefficient {
  std::string name;           // e.g. "slope (0 < dq < 0.5)", "coulomb"
  double value = 0.0;
  double std_error = 0.0;     // NaN when not determined (no redundancy, or held)
  bool held = false;          // held at 0 (zone intercept) or at a bound
};

struct FittedBreakpoint {
  double value = 0.0;     // [rad/s]
  bool fitted = false;    // false: given
  double low = 0.0, high = 0.0;  // fitted: the gap between the point velocities it lies in
};

struct FrictionFit {
  FrictionForm form = FrictionForm::kOriginal;
  PiecewiseLinearFriction piecewise;  // original / simplified
  SmoothFriction smooth;              // smooth
  std::vector<FittedCoefficient> coefficients;
  std::vector<FittedBreakpoint> breakpoints;
  int points = 0;
  double rms = 0.0;             // of the residuals over all points [N*m]
  double rms_near_zero = 0.0;   // over |dq| < near_zero_speed [N*m]; NaN when no such point
  int points_near_zero = 0;
  double sigma = 0.0;           // residual standard deviation s [N*m]
  double loss_scale = 0.0;      // Huber delta used [N*m] (0: least squares)
  int iterations = 0;           // Ceres iterations, all solves
  bool converged = true;
  std::string message;          // notes (held parameters, solver trouble)

  // The fitted friction at dq (the functions of observer/friction.h, as the observer evaluates it).
  double Evaluate(double dq) const;
};

// Breakpoints of a piecewise fit; fit_breakpoints: move them (except 0) over the data gaps.
struct PiecewiseStructure {
  std::vector<double> breakpoints;  // strictly increasing [rad/s]
  bool fit_breakpoints = false;
};

// Throws InputError("", 0, "--breakpoints", ...) when a piece has too few points (2, or 1 for a
// piece through the origin) for its line, or the breakpoints are not increasing.
FrictionFit FitPiecewiseFriction(const std::vector<FrictionPoint>& points, FrictionForm form,
                                 const PiecewiseStructure& structure,
                                 const FrictionFitOptions& options = {});

// Throws InputError when there are fewer than 5 points or no point on one side of zero.
FrictionFit FitSmoothFriction(const std::vector<FrictionPoint>& points,
                              const FrictionFitOptions& options = {});

// Residual RMS of an arbitrary friction law over the points, all and near zero (as in FrictionFit).
struct FitQuality {
  double rms = 0.0, rms_near_zero = 0.0;
  int points_near_zero = 0;
};
template <typename Law>
FitQuality EvaluateFit(const std::vector<FrictionPoint>& points, const Law& law,
                       double near_zero_speed);

// "original (breakpoints -0.5, 0, 0.5): 12 points, rms 0.0012 N*m ..." and one line per
// coefficient with its standard error; for reports.
std::string DescribeFit(const FrictionFit& fit);

// ---------------------------------------------------------------------------------------------

template <typename Law>
FitQuality EvaluateFit(const std::vector<FrictionPoint>& points, const Law& law,
                       double near_zero_speed) {
  FitQuality q;
  double all = 0.0, near = 0.0;
  for (const FrictionPoint& p : points) {
    const double r = law(p.velocity) - p.friction;
    all += r * r;
    if (std::abs(p.velocity) < near_zero_speed) {
      near += r * r;
      ++q.points_near_zero;
    }
  }
  q.rms = points.empty() ? 0.0 : std::sqrt(all / points.size());
  q.rms_near_zero = q.points_near_zero > 0 ? std::sqrt(near / q.points_near_zero)
                                           : std::numeric_limits<double>::quiet_NaN();
  return q;
}

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_FRICTION_FIT_H_
