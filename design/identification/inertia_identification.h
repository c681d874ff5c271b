// Identification of the links' inertial parameters together with the joints' friction from a log of
// an exciting trajectory (issue: "better identification of the robot's model parameters"), with
// the rigid-body dynamics of observer/dynamics.h (paper eq 1, docs/conventions.md section 6):
//
//   tau = M(q) ddq + C(q, dq) dq + G(q) + tau_fri(dq) = W(q, dq, ddq) pi + W_fri(dq) phi
//
// Standard parameters per link i, in DH frame {i}: pi_i = (m, m c_x, m c_y, m c_z, I_xx, I_yy, I_zz,
// I_xy, I_yz, I_xz), I the inertia about the frame's origin (I = I_c + m (|c|^2 1 - c c^T), entries of
// the tensor as in the model file). The torque is linear in pi, so the regressor W is the Jacobian of
// the dynamics with respect to pi: computed exactly by evaluating the one templated dynamics with
// ceres::Jet scalars (mass, COM and inertia of the chain as functions of pi), no second dynamics.
// Friction phi: the coefficients of the chosen form with its shape held at the model's (breakpoints
// of eqs 10-13; Stribeck and smoothing velocities of the smooth form), linear as well.
//
// Base parameters: a chain's torque depends on pi only through some combinations; those the data
// determine are found from the regressor stacked over the log, columns scaled to unit norm, by QR with
// column pivoting (Gautier 1990): rank r, independent columns B, and W_D = W_B K, so that
//   W theta = W_B beta,   beta = theta_B + K theta_D   (the base parameters),
// and theta_D (with the directions of the null space) is not determined by the data.
//
// Physical consistency (Wensing, Kim and Slotine 2017; Rucker and Wensing 2022): each link's
// pseudo-inertia J = [[Sigma, h], [h^T, m]], Sigma = tr(I)/2 1 - I, h = m c, is positive definite
// exactly when m > 0 and I_c is positive definite with the triangle inequality. Ceres fits the
// log-Cholesky factor J = U U^T, U = e^alpha [[e^d1, s12, s13, t1], [0, e^d2, s23, t2],
// [0, 0, e^d3, t3], [0, 0, 0, 1]], so every iterate is a physical body. A weak prior towards the
// CAD values (prior_weight) holds the directions the data do not determine where the CAD puts
// them; it does not move the determined ones measurably. Robust loss: Huber, scale from the MAD
// of the least-squares residuals.
//
// States: q, dq, ddq from the logged positions by zero-phase filtering (zero_phase_filter.h,
// offline); the regressor's columns and the torque then pass through one more zero-phase low-pass
// (parallel filtering, see IdentifyInertia) and are decimated: the filtered signals are
// band-limited far below the log's rate. The log's velocity columns are never used: a drive's
// logged velocity is often a filtered difference, and its lag biases the inertias.
//
// Rests: where a joint stands still or turns round (its velocity below rest_speed) its friction is
// at its least predictable: a joint with Coulomb friction sticks at a turnaround until the
// controller's torque overcomes it, and while it sticks the friction is static, whatever the other
// torques need, which no law of dq describes (on the paper's original law the FE joint of the WG2
// rests for a fifth of an exciting run). Over a rest, widened by the state filter's reach
// (1.5 / state_filter_hz) on each side, that joint's torque and regressor row are set to 0 before the
// parallel filter (0 = 0 theta holds there, so the filtered rows near the rest stay exact), and its
// rows inside it are left out of the fit. The other joints' rows at those samples stay: the
// rigid-body model holds at rest. A joint's turnarounds (every passage below rest_speed) are left
// out as well when that lowers its torque residual by a quarter or more: its friction law fails
// there (a jump at zero velocity, brief sticking); a continuous law's turnarounds stay, where
// gravity shows alone against a small friction.
#ifndef WG2_DESIGN_IDENTIFICATION_INERTIA_IDENTIFICATION_H_
#define WG2_DESIGN_IDENTIFICATION_INERTIA_IDENTIFICATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "observer/io/log_files.h"
#include "observer/robot_model.h"

namespace wg2 {

inline constexpr int kLinkParameters = 10;  // m, m c (3), I about the frame origin (6)

struct InertiaIdentificationOptions {
  double state_filter_hz = 30.0; // [Hz] zero-phase low-pass of q before differentiation
  double filter_hz = 5.0;        // [Hz] parallel filter of the regressor columns and the torque
  int decimation = 100;          // every decimation-th sample enters the fit (after filtering)
  double edge_seconds = 0.5;     // [s] dropped at each end of the log (filter transients)
  FrictionForm friction_form = FrictionForm::kSimplified;  // identified with the links
  double prior_weight = 1e-3;    // weight of the CAD prior, relative to the data (see above)
  double rank_tolerance = 1e-7;  // relative R_jj of the scaled regressor below which a column is dependent
  double min_range = 0.2;        // [rad] each joint must move at least this much (peak to peak)
  double min_speed = 0.1;        // [rad/s] and this fast
  // A base parameter counts as determined by the log when its standard error is at most this
  // fraction of its value; the others are reported as poorly determined (weakly excited).
  double determined_relative_error = 0.005;
  // A joint rests where its zero-phase |dq| stays below rest_speed for rest_seconds or longer (a
  // continuous friction law's zero crossings pass quicker, and are kept: they carry gravity).
  double rest_speed = 0.005;     // [rad/s]
  double rest_seconds = 0.01;    // [s]
  // Each joint's armature (reflected rotor inertia, >= 0) is identified with the links, its
  // regressor column ddq_i; otherwise the model's armature is known and its torque armature_i ddq_i
  // is subtracted from the measured one.
  bool identify_armature = false;
  bool robust = true;
  bool zero_order_hold = true;   // the logged torque is held over the following sample period
  int max_iterations = 200;
  // False when a value is unusable, with "option: reason" in *why (the Ceres habit).
  bool IsValid(std::string* why = nullptr) const;
};

struct BaseParameter {
  std::string expression;      // e.g. "I_zz1 + 0.0025 m2 + 0.1 m_x2"
  double cad = 0.0;            // value for the CAD model (and friction of the starting model)
  double identified = 0.0;
  double std_error = 0.0;      // from s^2 (W_B^T W_B)^-1
  bool determined = false;     // std_error <= determined_relative_error |identified|
  double torque_rms = 0.0;     // RMS over the log of its regressor column (the torque per unit) [N*m/unit]
};

struct InertiaIdentification {
  InertiaIdentificationOptions options;   // as used
  RobotModel model;                       // the identified model (links and the chosen friction form)
  std::vector<std::string> names;         // names of theta = (pi, phi)
  Eigen::VectorXd theta_cad, theta;       // starting (CAD) and identified standard parameters
  int rank = 0;
  Eigen::MatrixXd base_map;               // rank x theta.size(): beta = base_map theta
  std::vector<BaseParameter> base;
  std::vector<std::string> undetermined;  // standard parameters outside the base set, and why
  std::vector<double> rms_cad, rms_identified;  // torque residual RMS per joint on the rows fitted [N*m]
  int samples = 0;                        // samples used
  std::vector<double> rest_time;          // per joint: time the joint rests in the log [s]
  std::vector<int> rows_fitted;           // per joint: its rows in the fit (samples less those near rests)
  std::vector<bool> turnarounds_left_out; // per joint: every passage below rest_speed left out
  Eigen::VectorXd row_fitted;             // per row of W: 1 in the fit, 0 left out (near a rest)
  std::vector<double> t;                  // times of the samples used [s]
  Eigen::MatrixXd W;                      // the stacked regressor (sample-major: row s * dof + i)
  Eigen::VectorXd y;                      // the filtered torques (the fit uses the rows row_fitted marks)
  int iterations = 0;
  bool converged = false;
  std::string message;

  // The base parameters of any theta (e.g. the truth's, for a test).
  Eigen::VectorXd Base(const Eigen::VectorXd& theta_any) const { return base_map * theta_any; }
};

// theta of a model: its links' standard parameters, then its friction coefficients of `form`
// (layout as FrictionColumns), then with `armature` the joints' armatures. Also the names.
Eigen::VectorXd StandardParameters(const RobotModel& model, FrictionForm form,
                                   std::vector<std::string>* names = nullptr, bool armature = false);

// The model with its links (and friction of `form`, and with `armature` the joints' armatures) set
// from theta. Throws std::invalid_argument when a link's mass is not positive.
RobotModel ModelFromParameters(const RobotModel& model, FrictionForm form, const Eigen::VectorXd& theta,
                               bool armature = false);

// Rigid-body regressor of one state: tau_rigid = W pi, dof x (kLinkParameters dof), by Jets through
// observer/dynamics.h (the model supplies the kinematics and gravity; its mass properties are not used).
Eigen::MatrixXd RigidBodyRegressor(const RobotModel& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq);

// Identification from `log` (both/all joints must move), starting from `model`. Throws InputError
// naming the log for a log that cannot be used (see log_checks.h).
InertiaIdentification IdentifyInertia(const RobotModel& model, const RecordedLog& log,
                                      const InertiaIdentificationOptions& options = {});

// A report: the columns used, the rests left out, base parameters (CAD, identified, standard
// error), the undetermined ones, RMS.
std::string DescribeIdentification(const InertiaIdentification& id);

}  // namespace wg2

#endif  // WG2_DESIGN_IDENTIFICATION_INERTIA_IDENTIFICATION_H_
