// The C interface (drivers/wg2_ndo.h) over the certified C++ observer. Every entry point catches
// everything: no exception crosses into C.
#include "drivers/wg2_ndo.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "observer/array_ndo.h"
#include "observer/io/builtin_models.h"
#include "observer/io/certificate_json.h"
#include "observer/io/gain_header.h"
#include "observer/io/input_error.h"
#include "observer/ndo.h"
#include "verify/certificate_gate.h"

static_assert(WG2_NDO_STATUS_NON_FINITE_INPUT == wg2::NdoStatus::kNonFiniteInput);
static_assert(WG2_NDO_STATUS_INPUT_OUT_OF_RANGE == wg2::NdoStatus::kInputOutOfRange);
static_assert(WG2_NDO_STATUS_TIME_STEP_MISMATCH == wg2::NdoStatus::kTimeStepMismatch);
static_assert(WG2_NDO_STATUS_OUTSIDE_WORKSPACE == wg2::NdoStatus::kOutsideWorkspace);
static_assert(WG2_NDO_STATUS_NOT_INITIALISED == wg2::NdoStatus::kNotInitialised);
static_assert(WG2_NDO_STATUS_NUMERICAL_FAULT == wg2::NdoStatus::kNumericalFault);
static_assert(WG2_NDO_STATUS_FAULT_MASK == wg2::NdoStatus::kFaultMask);

namespace {

void SetError(char* error, std::size_t size, const std::string& message) {
  if (error == nullptr || size == 0) return;
  std::snprintf(error, size, "%s", message.c_str());
}


}  // namespace

struct wg2_ndo {
  std::unique_ptr<wg2::ArrayNdo> observer;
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
  handle->observer = wg2::ArrayNdo::Make(*gate.gains);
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
    wg2::ModelAndCertificateFromGainData(*data, &model, &certificate);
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
