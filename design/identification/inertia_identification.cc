#include "design/identification/inertia_identification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <ceres/ceres.h>

#include "design/identification/log_checks.h"
#include "design/identification/zero_phase_filter.h"
#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/friction.h"
#include "observer/io/input_error.h"
#include "observer/math/jet.h"

namespace wg2 {
namespace {

constexpr double kHuberEfficiency = 1.345;
constexpr double kMadToSigma = 1.4826;
constexpr int kIrlsRounds = 4;  // reweighting rounds of the robust fit
constexpr double kZeroColumn = 1e-10;  // relative norm of a regressor column that is rounding only

std::string Num(double v, int digits = 6) {
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

using Jet10 = ceres::Jet<double, kLinkParameters>;

// ---- log-Cholesky parametrization of the pseudo-inertia (see the header) ------------------------

// x = (alpha, d1, d2, d3, s12, s23, s13, t1, t2, t3) -> pi = (m, h, Ixx, Iyy, Izz, Ixy, Iyz, Ixz).
template <typename T>
void LogCholeskyToStandard(const T* x, T* pi) {
  using std::exp;
  const T e = exp(x[0]);
  Eigen::Matrix<T, 4, 4> U = Eigen::Matrix<T, 4, 4>::Zero();
  U(0, 0) = exp(x[1]);
  U(1, 1) = exp(x[2]);
  U(2, 2) = exp(x[3]);
  U(0, 1) = x[4];
  U(1, 2) = x[5];
  U(0, 2) = x[6];
  U(0, 3) = x[7];
  U(1, 3) = x[8];
  U(2, 3) = x[9];
  U(3, 3) = T(1.0);
  U *= e;
  const Eigen::Matrix<T, 4, 4> J = U * U.transpose();
  const T trace = J(0, 0) + J(1, 1) + J(2, 2);
  pi[0] = J(3, 3);
  pi[1] = J(0, 3);
  pi[2] = J(1, 3);
  pi[3] = J(2, 3);
  // I = tr(Sigma) 1 - Sigma.
  pi[4] = trace - J(0, 0);
  pi[5] = trace - J(1, 1);
  pi[6] = trace - J(2, 2);
  pi[7] = -J(0, 1);
  pi[8] = -J(1, 2);
  pi[9] = -J(0, 2);
}

// The inverse: pi (physically consistent, J positive definite) -> x. False when J is not.
bool StandardToLogCholesky(const double* pi, double* x) {
  Eigen::Matrix3d I;
  I << pi[4], pi[7], pi[9], pi[7], pi[5], pi[8], pi[9], pi[8], pi[6];
  const Eigen::Matrix3d Sigma = 0.5 * I.trace() * Eigen::Matrix3d::Identity() - I;
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() = Sigma;
  J(0, 3) = J(3, 0) = pi[1];
  J(1, 3) = J(3, 1) = pi[2];
  J(2, 3) = J(3, 2) = pi[3];
  J(3, 3) = pi[0];
  // J = U U^T with U upper triangular: the Cholesky factor of the reversed matrix, reversed.
  const Eigen::Matrix4d P = Eigen::Matrix4d::Identity().rowwise().reverse();
  const Eigen::LLT<Eigen::Matrix4d> llt(P * J * P);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix4d L = llt.matrixL();
  const Eigen::Matrix4d U = P * L * P;
  if (!(U(3, 3) > 0.0)) return false;
  const Eigen::Matrix4d V = U / U(3, 3);
  x[0] = std::log(U(3, 3));
  x[1] = std::log(V(0, 0));
  x[2] = std::log(V(1, 1));
  x[3] = std::log(V(2, 2));
  x[4] = V(0, 1);
  x[5] = V(1, 2);
  x[6] = V(0, 2);
  x[7] = V(0, 3);
  x[8] = V(1, 3);
  x[9] = V(2, 3);
  return std::isfinite(x[1]) && std::isfinite(x[2]) && std::isfinite(x[3]);
}

// ---- friction coefficients as parameters --------------------------------------------------------

const PiecewiseLinearFriction& Piecewise(const JointFriction& f, FrictionForm form) {
  return form == FrictionForm::kOriginal ? f.original : f.simplified;
}

// The piece through the origin of a form without a breakpoint at 0: its intercept is 0, not a
// parameter (paper eqs 12-13). -1 when there is none.
int ZeroPiece(const PiecewiseLinearFriction& f) {
  if (HasBreakpointAtZero(f)) return -1;
  return static_cast<int>(FrictionPieceIndex(f, 0.0));
}

int FrictionParameterCount(const JointFriction& f, FrictionForm form) {
  if (form == FrictionForm::kSmooth) return 3;  // coulomb, stiction, viscous
  const PiecewiseLinearFriction& p = Piecewise(f, form);
  return 2 * static_cast<int>(p.slopes.size()) - (ZeroPiece(p) >= 0 ? 1 : 0);
}

// d tau_fri / d phi of joint friction `f` at dq (tau_fri is linear in phi for a fixed shape).
void FrictionColumns(const JointFriction& f, FrictionForm form, double dq, double* out) {
  if (form == FrictionForm::kSmooth) {
    const SmoothFriction& s = f.smooth;
    const double x = dq / s.stribeck_velocity;
    const double e = std::exp(-x * x), th = std::tanh(dq / s.smoothing_velocity);
    out[0] = (1.0 - e) * th;
    out[1] = e * th;
    out[2] = dq;
    return;
  }
  const PiecewiseLinearFriction& p = Piecewise(f, form);
  const int zero = ZeroPiece(p);
  const int pieces = static_cast<int>(p.slopes.size());
  const int active = (dq == 0.0 && zero < 0) ? -1 : static_cast<int>(FrictionPieceIndex(p, dq));
  int c = 0;
  for (int k = 0; k < pieces; ++k) {
    out[c++] = k == active ? dq : 0.0;
    if (k != zero) out[c++] = k == active ? 1.0 : 0.0;
  }
}

void FrictionValues(const JointFriction& f, FrictionForm form, double* out) {
  if (form == FrictionForm::kSmooth) {
    out[0] = f.smooth.coulomb;
    out[1] = f.smooth.stiction;
    out[2] = f.smooth.viscous;
    return;
  }
  const PiecewiseLinearFriction& p = Piecewise(f, form);
  const int zero = ZeroPiece(p);
  int c = 0;
  for (size_t k = 0; k < p.slopes.size(); ++k) {
    out[c++] = p.slopes[k];
    if (static_cast<int>(k) != zero) out[c++] = p.intercepts[k];
  }
}

void SetFrictionValues(const double* in, FrictionForm form, JointFriction* f) {
  if (form == FrictionForm::kSmooth) {
    f->smooth.coulomb = in[0];
    f->smooth.stiction = in[1];
    f->smooth.viscous = in[2];
    return;
  }
  PiecewiseLinearFriction& p = form == FrictionForm::kOriginal ? f->original : f->simplified;
  const int zero = ZeroPiece(p);
  int c = 0;
  for (size_t k = 0; k < p.slopes.size(); ++k) {
    p.slopes[k] = in[c++];
    p.intercepts[k] = static_cast<int>(k) != zero ? in[c++] : 0.0;
  }
}

std::string PieceName(const PiecewiseLinearFriction& p, size_t k) {
  const auto& b = p.breakpoints;
  if (b.empty()) return "all dq";
  if (k == 0) return "dq<" + Num(b[0], 4);
  if (k == b.size()) return "dq>" + Num(b.back(), 4);
  return Num(b[k - 1], 4) + "<dq<" + Num(b[k], 4);
}

// ---- the fit ------------------------------------------------------------------------------------

// r = sqrt(w) (W [pi(x); phi] - y) stacked with the prior lambda (pi(x) - pi_cad) / scale; the
// Jacobian through d pi / d x (Jets of the log-Cholesky map, one link at a time).
class RegressionCost : public ceres::DynamicCostFunction {
 public:
  RegressionCost(const Eigen::MatrixXd* W, const Eigen::VectorXd* y, const Eigen::VectorXd* sqrt_w,
                 int links, int friction, const Eigen::VectorXd& pi_cad,
                 const Eigen::VectorXd& prior_scale)
      : W_(W), y_(y), sqrt_w_(sqrt_w), links_(links), friction_(friction), pi_cad_(pi_cad),
        prior_scale_(prior_scale) {
    AddParameterBlock(kLinkParameters * links);
    if (friction > 0) AddParameterBlock(friction);
    SetNumResiduals(static_cast<int>(W->rows()) + kLinkParameters * links);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int p = kLinkParameters * links_;
    const int rows = static_cast<int>(W_->rows());
    Eigen::VectorXd theta(p + friction_);
    Eigen::MatrixXd dpi = Eigen::MatrixXd::Zero(p, p);
    for (int l = 0; l < links_; ++l) {
      Jet10 x[kLinkParameters], pi[kLinkParameters];
      for (int j = 0; j < kLinkParameters; ++j) {
        x[j] = Jet10(parameters[0][kLinkParameters * l + j], j);
      }
      LogCholeskyToStandard(x, pi);
      for (int j = 0; j < kLinkParameters; ++j) {
        theta(kLinkParameters * l + j) = pi[j].a;
        dpi.block<1, kLinkParameters>(kLinkParameters * l + j, kLinkParameters * l) = pi[j].v.transpose();
      }
    }
    for (int j = 0; j < friction_; ++j) theta(p + j) = parameters[1][j];
    for (int j = 0; j < p + friction_; ++j) {
      if (!std::isfinite(theta(j))) return false;
    }
    Eigen::Map<Eigen::VectorXd> r(residuals, rows + p);
    r.head(rows) = sqrt_w_->cwiseProduct(*W_ * theta - *y_);
    const double lambda = prior_scale_(p);  // stored after the per-parameter scales
    r.tail(p) = lambda * (theta.head(p) - pi_cad_).cwiseQuotient(prior_scale_.head(p));
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
            jacobians[0], rows + p, p);
        J.topRows(rows) = sqrt_w_->asDiagonal() * (W_->leftCols(p) * dpi);
        J.bottomRows(p) = (lambda * prior_scale_.head(p).cwiseInverse()).asDiagonal() * dpi;
      }
      if (friction_ > 0 && jacobians[1] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
            jacobians[1], rows + p, friction_);
        J.topRows(rows) = sqrt_w_->asDiagonal() * W_->rightCols(friction_);
        J.bottomRows(p).setZero();
      }
    }
    return true;
  }

 private:
  const Eigen::MatrixXd* W_;
  const Eigen::VectorXd* y_;
  const Eigen::VectorXd* sqrt_w_;
  int links_, friction_;
  Eigen::VectorXd pi_cad_, prior_scale_;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

std::string Term(double coefficient, const std::string& name, bool first) {
  std::string out;
  if (first) {
    out = coefficient < 0 ? "-" : "";
  } else {
    out = coefficient < 0 ? " - " : " + ";
  }
  const double a = std::abs(coefficient);
  if (std::abs(a - 1.0) > 1e-12) out += Num(a, 4) + " ";
  return out + name;
}

}  // namespace

void InertiaIdentificationOptions::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) throw InputError("", 0, name, "must be positive, got " + Num(v));
  };
  positive(filter_hz, "--filter-hz");
  positive(state_filter_hz, "--state-filter-hz");
  if (decimation < 1) throw InputError("", 0, "--decimate", "must be at least 1");
  if (!(std::isfinite(edge_seconds) && edge_seconds >= 0.0)) {
    throw InputError("", 0, "--edge-seconds", "must not be negative");
  }
  if (!(std::isfinite(prior_weight) && prior_weight >= 0.0)) {
    throw InputError("", 0, "--prior-weight", "must not be negative");
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    throw InputError("", 0, "--rank-tolerance", "must lie in (0, 1)");
  }
  positive(min_range, "--min-range");
  positive(min_speed, "--min-speed");
  if (max_iterations < 1) throw InputError("", 0, "--max-iterations", "must be at least 1");
}

Eigen::VectorXd StandardParameters(const RobotModel& model, FrictionForm form,
                                   std::vector<std::string>* names) {
  const int n = model.dof();
  int nf = 0;
  for (const JointSpec& j : model.joints) {
    if (form == FrictionForm::kSmooth && !j.friction.has_smooth) {
      throw InputError("", 0, "--friction-form",
                       "joint '" + j.name + "' has no smooth friction model to start from; fit it "
                       "first with wg2-identify-friction --form smooth, or choose another form");
    }
    nf += FrictionParameterCount(j.friction, form);
  }
  Eigen::VectorXd theta(kLinkParameters * n + nf);
  if (names) names->clear();
  static const char* kNames[kLinkParameters] = {"m", "mcx", "mcy", "mcz", "Ixx",
                                                "Iyy", "Izz", "Ixy", "Iyz", "Ixz"};
  for (int i = 0; i < n; ++i) {
    const LinkInertia& l = model.joints[i].link;
    const Eigen::Vector3d c(l.com[0], l.com[1], l.com[2]);
    Eigen::Matrix3d Ic;
    Ic << l.ixx, l.ixy, l.ixz, l.ixy, l.iyy, l.iyz, l.ixz, l.iyz, l.izz;
    const Eigen::Matrix3d Io = Ic + l.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    double* p = theta.data() + kLinkParameters * i;
    p[0] = l.mass;
    p[1] = l.mass * c(0);
    p[2] = l.mass * c(1);
    p[3] = l.mass * c(2);
    p[4] = Io(0, 0);
    p[5] = Io(1, 1);
    p[6] = Io(2, 2);
    p[7] = Io(0, 1);
    p[8] = Io(1, 2);
    p[9] = Io(0, 2);
    if (names) {
      for (const char* name : kNames) names->push_back(name + std::to_string(i + 1));
    }
  }
  int c = kLinkParameters * n;
  for (int i = 0; i < n; ++i) {
    const JointFriction& f = model.joints[i].friction;
    FrictionValues(f, form, theta.data() + c);
    const int count = FrictionParameterCount(f, form);
    if (names) {
      const std::string j = "fri" + std::to_string(i + 1) + ".";
      if (form == FrictionForm::kSmooth) {
        names->push_back(j + "coulomb");
        names->push_back(j + "stiction");
        names->push_back(j + "viscous");
      } else {
        const PiecewiseLinearFriction& p = Piecewise(f, form);
        const int zero = ZeroPiece(p);
        for (size_t k = 0; k < p.slopes.size(); ++k) {
          names->push_back(j + "slope(" + PieceName(p, k) + ")");
          if (static_cast<int>(k) != zero) names->push_back(j + "intercept(" + PieceName(p, k) + ")");
        }
      }
    }
    c += count;
  }
  return theta;
}

RobotModel ModelFromParameters(const RobotModel& model, FrictionForm form, const Eigen::VectorXd& theta) {
  RobotModel out = model;
  const int n = model.dof();
  for (int i = 0; i < n; ++i) {
    const double* p = theta.data() + kLinkParameters * i;
    if (!(p[0] > 0.0)) {
      throw std::invalid_argument("link " + std::to_string(i + 1) + ": mass " + Num(p[0]) +
                                  " is not positive");
    }
    LinkInertia& l = out.joints[i].link;
    l.mass = p[0];
    const Eigen::Vector3d c(p[1] / p[0], p[2] / p[0], p[3] / p[0]);
    Eigen::Matrix3d Io;
    Io << p[4], p[7], p[9], p[7], p[5], p[8], p[9], p[8], p[6];
    const Eigen::Matrix3d Ic = Io - p[0] * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    l.com = {c(0), c(1), c(2)};
    l.ixx = Ic(0, 0);
    l.iyy = Ic(1, 1);
    l.izz = Ic(2, 2);
    l.ixy = Ic(0, 1);
    l.iyz = Ic(1, 2);
    l.ixz = Ic(0, 2);
  }
  int c = kLinkParameters * n;
  for (int i = 0; i < n; ++i) {
    JointFriction& f = out.joints[i].friction;
    SetFrictionValues(theta.data() + c, form, &f);
    c += FrictionParameterCount(f, form);
  }
  return out;
}

namespace {

// W(q, dq, ddq) of RigidBodyRegressor with its chain and workspace made once (for a whole log).
class RegressorEvaluator {
 public:
  explicit RegressorEvaluator(const RobotModel& model)
      : n_(model.dof()),
        chain_(MakeChain<Jet10, Eigen::Dynamic>(model)),
        data_(model.dof()),
        // The linearization point: the model's own parameters (the torque is linear in pi, so W
        // does not depend on them; the model is valid, so every mass is positive).
        pi0_(StandardParameters(model, FrictionForm::kOriginal).head(kLinkParameters * model.dof())),
        q_(n_), dq_(n_), ddq_(n_), tau_(n_) {}

  // Writes W (dof x kLinkParameters dof) into out.
  template <typename Out>
  void Evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq,
                Out out) {
    for (int i = 0; i < n_; ++i) {
      q_(i) = Jet10(q(i));
      dq_(i) = Jet10(dq(i));
      ddq_(i) = Jet10(ddq(i));
    }
    for (int seeded = 0; seeded < n_; ++seeded) {
      for (int i = 0; i < n_; ++i) SetLink(i, i == seeded);
      ComputeDynamics(chain_, q_, dq_, &data_);
      tau_ = data_.M * ddq_ + data_.C_dq + data_.G;
      for (int r = 0; r < n_; ++r) {
        out.template block<1, kLinkParameters>(r, kLinkParameters * seeded) = tau_(r).v.transpose();
      }
    }
  }

 private:
  // Link i's mass properties as functions of its pi (derivatives seeded when `seeded`).
  void SetLink(int i, bool seeded) {
    Jet10 p[kLinkParameters];
    for (int j = 0; j < kLinkParameters; ++j) {
      const double v = pi0_(kLinkParameters * i + j);
      p[j] = seeded ? Jet10(v, j) : Jet10(v);
    }
    ChainLink<Jet10>& link = chain_.links[i];
    link.mass = p[0];
    const Vector3<Jet10> c(p[1] / p[0], p[2] / p[0], p[3] / p[0]);
    Matrix3<Jet10> Io;
    Io << p[4], p[7], p[9], p[7], p[5], p[8], p[9], p[8], p[6];
    link.com = c;
    // I_c = I_o - m (|c|^2 1 - c c^T): the parallel-axis theorem.
    link.inertia = Io - p[0] * (c.squaredNorm() * Matrix3<Jet10>::Identity() - c * c.transpose());
  }

  int n_;
  ChainTpl<Jet10, Eigen::Dynamic> chain_;
  DynamicsData<Jet10, Eigen::Dynamic> data_;
  Eigen::VectorXd pi0_;
  VectorN<Jet10, Eigen::Dynamic> q_, dq_, ddq_, tau_;
};

}  // namespace

Eigen::MatrixXd RigidBodyRegressor(const RobotModel& model, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& dq, const Eigen::VectorXd& ddq) {
  Eigen::MatrixXd W(model.dof(), kLinkParameters * model.dof());
  RegressorEvaluator(model).Evaluate(q, dq, ddq, W.block(0, 0, W.rows(), W.cols()));
  return W;
}

InertiaIdentification IdentifyInertia(const RobotModel& model, const RecordedLog& log,
                                      const InertiaIdentificationOptions& options) {
  options.Validate();
  const int n = model.dof();
  if (log.dof != n) {
    throw InputError(log.source, 0, "",
                     "the log has " + std::to_string(log.dof) + " joints, the model " + std::to_string(n));
  }
  LogRequirements req;
  req.purpose = "inertia identification";
  req.min_duration = 5.0;
  req.min_samples = 500;
  const double rate = CheckIdentificationLog(log, req);
  if (!(options.filter_hz < 0.5 * rate)) {
    throw InputError("", 0, "--filter-hz", "must be below half the log's rate " + Num(rate) + " Hz");
  }
  if (!(options.state_filter_hz < 0.5 * rate)) {
    throw InputError("", 0, "--state-filter-hz",
                     "must be below half the log's rate " + Num(rate) + " Hz");
  }
  // Every joint's parameters enter the chain: each must move (the chain's base parameters of a
  // joint that stands still are not excited).
  for (int i = 0; i < n; ++i) {
    RequireJointMotion(log, i, options.min_range, options.min_speed,
                       "inertia identification (every joint must move; use an exciting trajectory)");
  }
  InertiaIdentification id;
  id.theta_cad = StandardParameters(model, options.friction_form, &id.names);
  const int p = kLinkParameters * n;
  const int P = static_cast<int>(id.theta_cad.size());
  const int nf = P - p;

  // Parallel filtering (Gautier 1997): the regressor is evaluated at every sample from lightly
  // filtered states (state_filter_hz, enough to differentiate the quantized encoder twice), then
  // each of its columns and the torque pass through the same zero-phase low-pass (filter_hz).
  // tau = W theta is linear in theta, so F(tau) = F(W) theta holds exactly for the linear filter F,
  // whatever the nonlinearity of W in the states (friction kinks, zero-velocity crossings), while F
  // removes the PD loop's jitter and the noise from both sides alike.
  const int count = log.samples();
  Eigen::MatrixXd q(n, count), dq(n, count), ddq(n, count);
  for (int i = 0; i < n; ++i) {
    const ZeroPhaseStates s =
        ZeroPhaseDerivatives(log.q.row(i).transpose(), options.state_filter_hz, rate);
    q.row(i) = s.q.transpose();
    dq.row(i) = s.dq.transpose();
    ddq.row(i) = s.ddq.transpose();
  }
  const int edge = static_cast<int>(std::ceil(options.edge_seconds * rate));
  std::vector<int> used;
  for (int k = edge; k < count - edge; k += options.decimation) used.push_back(k);
  if (static_cast<int>(used.size()) * n < 3 * P) {
    throw InputError(log.source, 0, "",
                     "log too short for inertia identification: " + std::to_string(used.size()) +
                         " samples after dropping " + Num(options.edge_seconds) +
                         " s at each end and decimating by " + std::to_string(options.decimation) +
                         "; needs " + std::to_string((3 * P + n - 1) / n));
  }
  // Full-rate regressor, one row block per joint: rows [i * count, (i + 1) * count) are joint i.
  Eigen::MatrixXd W_full(n * count, P);
  {
    RegressorEvaluator evaluator(model);
    Eigen::MatrixXd block(n, p);
    std::vector<double> columns;
    for (int k = 0; k < count; ++k) {
      evaluator.Evaluate(q.col(k), dq.col(k), ddq.col(k), block.block(0, 0, n, p));
      for (int i = 0; i < n; ++i) {
        W_full.row(i * count + k).head(p) = block.row(i);
        W_full.row(i * count + k).tail(P - p).setZero();
      }
      int c = p;
      for (int i = 0; i < n; ++i) {
        const JointFriction& f = model.joints[i].friction;
        const int count_i = FrictionParameterCount(f, options.friction_form);
        columns.assign(count_i, 0.0);
        FrictionColumns(f, options.friction_form, dq(i, k), columns.data());
        for (int j = 0; j < count_i; ++j) W_full(i * count + k, c + j) = columns[j];
        c += count_i;
      }
    }
  }
  const int N = static_cast<int>(used.size());
  id.samples = N;
  for (int k : used) id.t.push_back(log.t[k]);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(N * n, P);
  Eigen::VectorXd y(N * n);
  for (int i = 0; i < n; ++i) {
    // A motor torque is held over the sample period after its timestamp (zero-order hold), so it
    // acts on average half a sample later: the mean of consecutive samples is the torque at the
    // timestamp (a 0.5 ms lag would otherwise bias the inertias by about 0.2% at 0.5 Hz).
    Eigen::VectorXd tau_i = log.tau.row(i).transpose();
    if (options.zero_order_hold) {
      for (int k = count - 1; k > 0; --k) tau_i(k) = 0.5 * (tau_i(k) + tau_i(k - 1));
    }
    const Eigen::VectorXd tau_f = ZeroPhaseLowPass(tau_i, options.filter_hz, rate);
    for (int s = 0; s < N; ++s) y(s * n + i) = tau_f(used[s]);
    for (int c = 0; c < P; ++c) {
      const Eigen::VectorXd column = W_full.block(i * count, c, count, 1);
      if (column.cwiseAbs().maxCoeff() == 0.0) continue;
      const Eigen::VectorXd filtered = ZeroPhaseLowPass(column, options.filter_hz, rate);
      for (int s = 0; s < N; ++s) W(s * n + i, c) = filtered(used[s]);
    }
  }

  // Columns at rounding level (a parameter the chain's geometry hides, computed through
  // cos(pi/2) = 6e-17) are exactly zero: no effect on the torque.
  Eigen::VectorXd scale = W.colwise().norm().transpose();
  const double largest = scale.maxCoeff();
  for (int j = 0; j < P; ++j) {
    if (!(scale(j) > kZeroColumn * largest)) {
      W.col(j).setZero();
      scale(j) = 1.0;
    }
  }
  // Base parameters: QR with column pivoting of the column-scaled regressor.
  const Eigen::MatrixXd Ws = W * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ws);
  qr.setThreshold(options.rank_tolerance);
  const int r = static_cast<int>(qr.rank());
  id.rank = r;
  const Eigen::VectorXi perm = qr.colsPermutation().indices();
  const Eigen::MatrixXd R = qr.matrixR().topRows(std::min<Eigen::Index>(P, W.rows()))
                                .template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd K = R.topLeftCorner(r, r).triangularView<Eigen::Upper>().solve(
      R.block(0, r, r, P - r));
  id.base_map = Eigen::MatrixXd::Zero(r, P);
  for (int j = 0; j < r; ++j) {
    const int b = perm(j);
    id.base_map(j, b) = 1.0;
    for (int d = 0; d < P - r; ++d) {
      const int col = perm(r + d);
      const double coefficient = K(j, d) * scale(col) / scale(b);
      if (std::abs(coefficient) > 1e-10) id.base_map(j, col) = coefficient;
    }
  }
  Eigen::MatrixXd W_base(N * n, r);
  for (int j = 0; j < r; ++j) W_base.col(j) = W.col(perm(j));

  // Physically consistent fit in log-Cholesky coordinates, friction free, weak CAD prior.
  std::vector<double> x(p), phi(nf > 0 ? nf : 1, 0.0);
  for (int l = 0; l < n; ++l) {
    if (!StandardToLogCholesky(id.theta_cad.data() + kLinkParameters * l, x.data() + kLinkParameters * l)) {
      throw InputError("", 0, "joints[" + std::to_string(l) + "].link",
                       "the starting model's link is not physically consistent");
    }
  }
  for (int j = 0; j < nf; ++j) phi[j] = id.theta_cad(p + j);
  Eigen::VectorXd prior_scale(p + 1);
  for (int l = 0; l < n; ++l) {
    const double* pc = id.theta_cad.data() + kLinkParameters * l;
    const double m = pc[0];
    const double inertia = std::max({std::abs(pc[4]), std::abs(pc[5]), std::abs(pc[6])});
    for (int j = 0; j < kLinkParameters; ++j) {
      const double floor = j == 0 ? 0.0 : (j < 4 ? 0.01 * m : 0.1 * inertia);  // 1 cm, 10% of I
      prior_scale(kLinkParameters * l + j) = std::max(std::abs(pc[j]), floor);
    }
  }
  const double tau_rms = std::sqrt(y.squaredNorm() / y.size());
  prior_scale(p) = options.prior_weight * tau_rms * std::sqrt(static_cast<double>(N * n));
  Eigen::VectorXd sqrt_w = Eigen::VectorXd::Ones(N * n);

  auto theta_of = [&]() {
    Eigen::VectorXd t(P);
    for (int l = 0; l < n; ++l) LogCholeskyToStandard(x.data() + kLinkParameters * l, t.data() + kLinkParameters * l);
    for (int j = 0; j < nf; ++j) t(p + j) = phi[j];
    return t;
  };
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  id.converged = true;
  double delta = 0.0;
  for (int round = 0; round <= (options.robust ? kIrlsRounds : 0); ++round) {
    ceres::Problem problem;
    auto* cost = new RegressionCost(&W, &y, &sqrt_w, n, nf, id.theta_cad.head(p), prior_scale);
    if (nf > 0) {
      problem.AddResidualBlock(cost, nullptr, x.data(), phi.data());
    } else {
      problem.AddResidualBlock(cost, nullptr, x.data());
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    id.iterations += static_cast<int>(summary.iterations.size());
    if (summary.termination_type == ceres::FAILURE) {
      id.converged = false;
      id.message += "Ceres failed: " + summary.message + "; ";
      break;
    }
    if (summary.termination_type == ceres::NO_CONVERGENCE) id.converged = false;
    // Huber weights (iteratively reweighted least squares): scale from the MAD of the first,
    // least-squares residuals, then w = min(1, delta / |r|).
    const Eigen::VectorXd res = W * theta_of() - y;
    if (round == 0) {
      std::vector<double> a(res.size());
      for (int k = 0; k < res.size(); ++k) a[k] = std::abs(res(k));
      delta = kHuberEfficiency * std::max(kMadToSigma * Median(a), 1e-12 * tau_rms);
    }
    for (int k = 0; k < res.size(); ++k) {
      const double ar = std::abs(res(k));
      sqrt_w(k) = ar > delta ? std::sqrt(delta / ar) : 1.0;
    }
  }
  id.theta = theta_of();
  id.W = W;
  id.y = y;
  id.model = ModelFromParameters(model, options.friction_form, id.theta);
  const std::vector<ModelProblem> problems = ValidateRobotModel(id.model);
  if (!problems.empty()) {
    id.message += "the identified model is not valid: " + problems.front().field + ": " +
                  problems.front().reason + "; ";
  }

  // Base parameters with standard errors s^2 (W_B^T W_B)^-1, s from the weighted residuals.
  const Eigen::VectorXd res = W * id.theta - y;
  const double s2 = (sqrt_w.cwiseProduct(res)).squaredNorm() / std::max(1, N * n - r);
  const Eigen::MatrixXd cov = s2 * (W_base.transpose() * W_base).inverse();
  const Eigen::VectorXd beta_cad = id.base_map * id.theta_cad, beta = id.base_map * id.theta;
  for (int j = 0; j < r; ++j) {
    BaseParameter b;
    bool first = true;
    for (int c = 0; c < P; ++c) {
      const double a = id.base_map(j, c);
      if (a == 0.0) continue;
      b.expression += Term(a, id.names[c], first);
      first = false;
    }
    b.cad = beta_cad(j);
    b.identified = beta(j);
    b.std_error = std::sqrt(std::max(0.0, cov(j, j)));
    b.determined = b.std_error <= options.determined_relative_error * std::abs(b.identified);
    b.torque_rms = W_base.col(j).norm() / std::sqrt(static_cast<double>(N));
    id.base.push_back(b);
  }
  for (int d = r; d < P; ++d) {
    const int c = perm(d);
    if (W.col(c).norm() == 0.0) {
      id.undetermined.push_back(id.names[c] + ": no effect on the joint torques");
    } else {
      std::string in;
      for (int j = 0; j < r; ++j) {
        if (id.base_map(j, c) != 0.0) in += (in.empty() ? "" : ", ") + std::string("beta") + std::to_string(j + 1);
      }
      id.undetermined.push_back(id.names[c] + ": only in combination (" + in + ")");
    }
  }
  // RMS per joint on this log.
  const Eigen::VectorXd res_cad = W * id.theta_cad - y;
  for (int i = 0; i < n; ++i) {
    double a = 0.0, b = 0.0;
    for (int s = 0; s < N; ++s) {
      a += res_cad(s * n + i) * res_cad(s * n + i);
      b += res(s * n + i) * res(s * n + i);
    }
    id.rms_cad.push_back(std::sqrt(a / N));
    id.rms_identified.push_back(std::sqrt(b / N));
  }
  return id;
}

std::string DescribeIdentification(const InertiaIdentification& id) {
  std::ostringstream out;
  out << "inertia identification: " << id.samples << " samples, " << id.theta.size()
      << " standard parameters, " << id.rank << " base parameters determined by the data, "
      << id.iterations << " Ceres iterations" << (id.converged ? "" : " (not converged)") << "\n";
  char line[512];
  for (size_t j = 0; j < id.base.size(); ++j) {
    const BaseParameter& b = id.base[j];
    std::snprintf(line, sizeof(line), "  beta%-2zu = %-12.6g (CAD %-12.6g) +- %-9.3g %-6s = %s\n", j + 1,
                  b.identified, b.cad, b.std_error, b.determined ? "" : "(weak)", b.expression.c_str());
    out << line;
  }
  out << "(weak): standard error above the determined fraction of the value; excite it more\n";
  out << "not determined by this log (the CAD value is kept along these directions):\n";
  for (const std::string& u : id.undetermined) out << "  " << u << "\n";
  out << "torque residual rms per joint (N*m), CAD -> identified:";
  for (size_t i = 0; i < id.rms_cad.size(); ++i) {
    out << " joint " << i + 1 << " " << Num(id.rms_cad[i], 4) << " -> " << Num(id.rms_identified[i], 4)
        << (i + 1 < id.rms_cad.size() ? "," : "\n");
  }
  if (!id.message.empty()) out << "note: " << id.message << "\n";
  return out.str();
}

}  // namespace wg2
