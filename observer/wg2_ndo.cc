// The C interface (observer/wg2_ndo.h) over the certified C++ observer. Every entry point catches
// everything: no exception crosses into C.
#include "observer/wg2_ndo.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "observer/certified_observer.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/input_error.h"
#include "observer/ndo.h"

static_assert(WG2_NDO_STATUS_NON_FINITE_INPUT == wg2::NdoStatus::kNonFiniteInput);
static_assert(WG2_NDO_STATUS_INPUT_OUT_OF_RANGE == wg2::NdoStatus::kInputOutOfRange);
static_assert(WG2_NDO_STATUS_TIME_STEP_MISMATCH == wg2::NdoStatus::kTimeStepMismatch);
static_assert(WG2_NDO_STATUS_OUTSIDE_WORKSPACE == wg2::NdoStatus::kOutsideWorkspace);
static_assert(WG2_NDO_STATUS_NOT_INITIALISED == wg2::NdoStatus::kNotInitialised);
static_assert(WG2_NDO_STATUS_NUMERICAL_FAULT == wg2::NdoStatus::kNumericalFault);
static_assert(WG2_NDO_STATUS_FAULT_MASK == wg2::NdoStatus::kFaultMask);

namespace {

// The observer behind plain arrays: the fixed-size (allocation-free) NDO for 2 joints.
class ArrayObserver {
 public:
  virtual ~ArrayObserver() = default;
  virtual int dof() const noexcept = 0;
  virtual double rate_hz() const noexcept = 0;
  virtual void Step(double t, const double* q, const double* dq, const double* tau,
                    double* tau_d_hat, double* tau_fri_hat, double* tau_int_hat,
                    std::uint32_t* status) noexcept = 0;
  virtual void Reset() noexcept = 0;
};

template <int N>
class ArrayObserverImpl final : public ArrayObserver {
 public:
  using Vector = typename wg2::NdoTpl<N>::Vector;
  explicit ArrayObserverImpl(const wg2::CertifiedGains& gains)
      : ndo_(gains),
        q_(Vector::Zero(gains.dof())),
        dq_(Vector::Zero(gains.dof())),
        tau_(Vector::Zero(gains.dof())) {}
  int dof() const noexcept override { return ndo_.dof(); }
  double rate_hz() const noexcept override { return 1.0 / ndo_.time_step(); }
  void Step(double t, const double* q, const double* dq, const double* tau, double* tau_d_hat,
            double* tau_fri_hat, double* tau_int_hat, std::uint32_t* status) noexcept override {
    const int n = ndo_.dof();
    for (int i = 0; i < n; ++i) {
      q_(i) = q[i];
      dq_(i) = dq[i];
      tau_(i) = tau[i];
    }
    const wg2::NdoOutputTpl<N>& out = ndo_.Step(t, q_, dq_, tau_);
    for (int i = 0; i < n; ++i) {
      if (tau_d_hat != nullptr) tau_d_hat[i] = out.tau_d_hat(i);
      if (tau_fri_hat != nullptr) tau_fri_hat[i] = out.tau_fri_hat(i);
      if (tau_int_hat != nullptr) tau_int_hat[i] = out.tau_int_hat(i);
    }
    if (status != nullptr) *status = out.status;
  }
  void Reset() noexcept override { ndo_.Reset(); }

 private:
  wg2::NdoTpl<N> ndo_;
  Vector q_, dq_, tau_;
};

void SetError(char* error, std::size_t size, const std::string& message) {
  if (error == nullptr || size == 0) return;
  std::snprintf(error, size, "%s", message.c_str());
}

std::string Text(const char* s, const char* field) {
  if (s == nullptr) throw wg2::InputError("gain data", 0, field, "must not be NULL");
  return s;
}

wg2::PiecewiseLinearFriction FrictionFromData(const wg2_gain_friction& f, const std::string& field) {
  if (f.pieces < 1 || f.pieces > WG2_GAIN_MAX_FRICTION_PIECES) {
    throw wg2::InputError("gain data", 0, field, "pieces must lie in 1.." +
                                                     std::to_string(WG2_GAIN_MAX_FRICTION_PIECES));
  }
  wg2::PiecewiseLinearFriction out;
  out.breakpoints.assign(f.breakpoints, f.breakpoints + f.pieces - 1);
  out.slopes.assign(f.slopes, f.slopes + f.pieces);
  out.intercepts.assign(f.intercepts, f.intercepts + f.pieces);
  return out;
}

Eigen::MatrixXd MatrixFromData(const double (&m)[WG2_GAIN_MAX_JOINTS][WG2_GAIN_MAX_JOINTS], int n) {
  Eigen::MatrixXd out(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// The model and certificate a generated header holds (the inverse of design/gain_header.cc).
void FromGainData(const wg2_gain_data& d, wg2::RobotModel* model, wg2::Certificate* certificate) {
  if (d.format == nullptr || std::strcmp(d.format, WG2_GAIN_DATA_FORMAT) != 0) {
    throw wg2::InputError("gain data", 0, "format", "expected " WG2_GAIN_DATA_FORMAT);
  }
  const int n = d.dof;
  if (n < 1 || n > WG2_GAIN_MAX_JOINTS) {
    throw wg2::InputError("gain data", 0, "dof", "must lie in 1.." + std::to_string(WG2_GAIN_MAX_JOINTS));
  }
  if (d.friction_form < 0 || d.friction_form > 2 || d.friction_placement < 0 ||
      d.friction_placement > 1) {
    throw wg2::InputError("gain data", 0, "friction", "form must be 0..2 and placement 0..1");
  }
  wg2::RobotModel& m = *model;
  m.name = Text(d.model_name, "model_name");
  m.rate_hz = d.model_rate_hz;
  for (int i = 0; i < 3; ++i) m.gravity[i] = d.gravity[i];
  m.friction_form = static_cast<wg2::FrictionForm>(d.friction_form);
  m.friction_placement = static_cast<wg2::FrictionPlacement>(d.friction_placement);
  m.joints.resize(n);
  for (int i = 0; i < n; ++i) {
    const wg2_gain_joint& j = d.joints[i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    wg2::JointSpec& s = m.joints[i];
    s.name = Text(j.name, (field + ".name").c_str());
    s.type = j.prismatic ? wg2::JointType::kPrismatic : wg2::JointType::kRevolute;
    s.dh = {j.dh_a, j.dh_alpha, j.dh_d, j.dh_theta};
    s.direction = j.direction;
    s.gear_ratio = j.gear_ratio;
    s.q_min = j.q_min;
    s.q_max = j.q_max;
    s.dq_max = j.dq_max;
    s.torque_limit = j.torque_limit;
    s.link.mass = j.mass;
    s.link.com = {j.com[0], j.com[1], j.com[2]};
    s.link.ixx = j.inertia[0];
    s.link.iyy = j.inertia[1];
    s.link.izz = j.inertia[2];
    s.link.ixy = j.inertia[3];
    s.link.iyz = j.inertia[4];
    s.link.ixz = j.inertia[5];
    s.friction.original = FrictionFromData(j.friction_original, field + ".friction_original");
    s.friction.simplified = FrictionFromData(j.friction_simplified, field + ".friction_simplified");
    s.friction.has_smooth = j.has_smooth != 0;
    s.friction.smooth = {j.smooth[0], j.smooth[1], j.smooth[2], j.smooth[3], j.smooth[4]};
  }
  wg2::Certificate& c = *certificate;
  c.model_name = m.name;
  c.model_sha256 = Text(d.model_sha256, "model_sha256");
  c.q_min.assign(d.q_min, d.q_min + n);
  c.q_max.assign(d.q_max, d.q_max + n);
  c.dq_max.assign(d.dq_max, d.dq_max + n);
  c.rate_hz = d.rate_hz;
  c.zeta_upper = d.zeta_upper;
  c.zeta_lower = d.zeta_lower;
  c.M_star = MatrixFromData(d.M_star, n);
  c.m_min = d.m_min;
  c.objective = Text(d.objective, "objective");
  if (d.omega_max_count != 1 && d.omega_max_count != n) {
    throw wg2::InputError("gain data", 0, "omega_max_count", "must be 1 or dof");
  }
  c.omega_max.assign(d.omega_max, d.omega_max + d.omega_max_count);
  c.alpha = d.alpha;
  c.Y = MatrixFromData(d.Y, n);
  c.X = MatrixFromData(d.X, n);
  c.Gamma = MatrixFromData(d.Gamma, n);
  c.Gamma_inv = MatrixFromData(d.Gamma_inv, n);
  c.lmi_min_eigenvalue = d.lmi_min_eigenvalue;
  c.L_eigenvalue_min = d.L_eigenvalue_min;
  c.L_eigenvalue_max = d.L_eigenvalue_max;
  c.ultimate_bound_per_kappa = d.ultimate_bound_per_kappa;
  c.solver.name = Text(d.solver_name, "solver_name");
  c.solver.status = Text(d.solver_status, "solver_status");
  c.solver.iterations = d.solver_iterations;
  c.solver.seconds = d.solver_seconds;
}

}  // namespace

struct wg2_ndo {
  std::unique_ptr<ArrayObserver> observer;
};

namespace {

wg2_ndo_result Create(const wg2::RobotModel& model, const wg2::Certificate& certificate,
                      const std::string& source, wg2_ndo** ndo, char* error, std::size_t error_size) {
  const wg2::GateResult gate = wg2::GateCertificate(model, certificate);
  if (!gate.accepted()) {
    SetError(error, error_size,
             source + ": certificate refused, the observer will not run these gains:\n" + gate.Message());
    return WG2_NDO_ERROR_REFUSED;
  }
  auto handle = std::make_unique<wg2_ndo>();
  if (gate.gains->dof() == 2) {
    handle->observer = std::make_unique<ArrayObserverImpl<2>>(*gate.gains);
  } else {
    handle->observer = std::make_unique<ArrayObserverImpl<Eigen::Dynamic>>(*gate.gains);
  }
  *ndo = handle.release();
  SetError(error, error_size, "");
  return WG2_NDO_OK;
}

template <typename Body>
wg2_ndo_result Guarded(wg2_ndo** ndo, char* error, std::size_t error_size, Body body) {
  if (ndo == nullptr) {
    SetError(error, error_size, "the handle pointer must not be NULL");
    return WG2_NDO_ERROR_ARGUMENT;
  }
  *ndo = nullptr;
  try {
    return body();
  } catch (const wg2::InputError& e) {
    SetError(error, error_size, e.what());
    return WG2_NDO_ERROR_INPUT;
  } catch (const std::invalid_argument& e) {
    SetError(error, error_size, e.what());
    return WG2_NDO_ERROR_INPUT;
  } catch (const std::bad_alloc&) {
    SetError(error, error_size, "out of memory");
    return WG2_NDO_ERROR_INTERNAL;
  } catch (const std::exception& e) {
    SetError(error, error_size, e.what());
    return WG2_NDO_ERROR_INTERNAL;
  } catch (...) {
    SetError(error, error_size, "unknown error");
    return WG2_NDO_ERROR_INTERNAL;
  }
}

}  // namespace

extern "C" {

wg2_ndo_result wg2_ndo_create(const char* model_path, const char* certificate_path, wg2_ndo** ndo,
                              char* error, size_t error_size) {
  return Guarded(ndo, error, error_size, [&]() -> wg2_ndo_result {
    if (certificate_path == nullptr || *certificate_path == '\0') {
      SetError(error, error_size, "the certificate path must not be NULL or empty");
      return WG2_NDO_ERROR_ARGUMENT;
    }
    const wg2::RobotModel model = wg2::LoadModelOrBuiltin(model_path == nullptr ? "" : model_path);
    const wg2::Certificate certificate = wg2::LoadCertificateFile(certificate_path);
    return Create(model, certificate, certificate_path, ndo, error, error_size);
  });
}

wg2_ndo_result wg2_ndo_create_from_gain_data(const wg2_gain_data* data, wg2_ndo** ndo, char* error,
                                             size_t error_size) {
  return Guarded(ndo, error, error_size, [&]() -> wg2_ndo_result {
    if (data == nullptr) {
      SetError(error, error_size, "the gain data must not be NULL");
      return WG2_NDO_ERROR_ARGUMENT;
    }
    wg2::RobotModel model;
    wg2::Certificate certificate;
    FromGainData(*data, &model, &certificate);
    return Create(model, certificate, "gain data", ndo, error, error_size);
  });
}

int wg2_ndo_dof(const wg2_ndo* ndo) { return ndo == nullptr ? 0 : ndo->observer->dof(); }

double wg2_ndo_rate_hz(const wg2_ndo* ndo) { return ndo == nullptr ? 0.0 : ndo->observer->rate_hz(); }

wg2_ndo_result wg2_ndo_step(wg2_ndo* ndo, double t, const double* q, const double* dq,
                            const double* tau, double* tau_d_hat, double* tau_fri_hat,
                            double* tau_int_hat, uint32_t* status) {
  if (ndo == nullptr || q == nullptr || dq == nullptr || tau == nullptr) return WG2_NDO_ERROR_ARGUMENT;
  ndo->observer->Step(t, q, dq, tau, tau_d_hat, tau_fri_hat, tau_int_hat, status);
  return WG2_NDO_OK;
}

wg2_ndo_result wg2_ndo_reset(wg2_ndo* ndo) {
  if (ndo == nullptr) return WG2_NDO_ERROR_ARGUMENT;
  ndo->observer->Reset();
  return WG2_NDO_OK;
}

void wg2_ndo_destroy(wg2_ndo* ndo) { delete ndo; }

const char* wg2_ndo_result_string(wg2_ndo_result result) {
  switch (result) {
    case WG2_NDO_OK: return "ok";
    case WG2_NDO_ERROR_ARGUMENT: return "argument";
    case WG2_NDO_ERROR_INPUT: return "input";
    case WG2_NDO_ERROR_REFUSED: return "refused";
    case WG2_NDO_ERROR_INTERNAL: return "internal";
  }
  return "unknown";
}

}  // extern "C"
