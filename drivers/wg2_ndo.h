/* The certified NDO through a C interface, for Simulink S-functions, Python ctypes, LabVIEW and any
 * language with a C foreign-function interface. The C++ observer behind it is observer/ndo.h (paper
 * eqs 3-7, backward Euler at the certificate's rate); it runs only gains that pass the certificate
 * gate (verify/certificate_gate.h: the model's SHA-256 and the independent verification).
 *
 *   char error[512];
 *   wg2_ndo* ndo = NULL;
 *   if (wg2_ndo_create(NULL, "wg2-gains.json", &ndo, error, sizeof error) != WG2_NDO_OK) {
 *     fprintf(stderr, "%s\n", error);  // says which file and field, or why the gate refused
 *     return 1;
 *   }
 *   // every 1 / wg2_ndo_rate_hz(ndo) seconds:
 *   wg2_ndo_step(ndo, t, q, dq, tau, tau_d_hat, tau_fri_hat, tau_int_hat, &status);
 *   if (!(status & WG2_NDO_STATUS_FAULT_MASK)) use(tau_int_hat);
 *   wg2_ndo_destroy(ndo);
 *
 * Arrays hold wg2_ndo_dof(ndo) doubles each. Units: q [rad or m], dq [rad/s or m/s], torques [N*m],
 * t [s]. Creation is not real-time (it runs the verification: about a second); wg2_ndo_step and
 * wg2_ndo_reset are real-time safe (no allocation for a 2-joint robot such as the WG2, no locks, no
 * I/O, never abort). A handle is used by one thread at a time. No function throws or aborts.
 */
#ifndef WG2_DRIVERS_WG2_NDO_H_
#define WG2_DRIVERS_WG2_NDO_H_

#include <stddef.h>
#include <stdint.h>

#include "observer/io/wg2_gain_data.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wg2_ndo wg2_ndo;

typedef enum wg2_ndo_result {
  WG2_NDO_OK = 0,
  WG2_NDO_ERROR_ARGUMENT = 1, /* a null handle or pointer where one is required */
  WG2_NDO_ERROR_INPUT = 2,    /* a model or certificate that cannot be read or is invalid */
  WG2_NDO_ERROR_REFUSED = 3,  /* the gate refused the certificate (other model, unproven hypothesis) */
  WG2_NDO_ERROR_INTERNAL = 4  /* out of memory or an unexpected failure */
} wg2_ndo_result;

/* Status bits of a step (observer/ndo.h, NdoStatus; spec section 9). Fault bits: the sample was not
 * used, the outputs hold the last good estimate, the observer resumes by itself. */
#define WG2_NDO_STATUS_OK 0u
#define WG2_NDO_STATUS_NON_FINITE_INPUT (1u << 0)   /* fault: NaN or Inf in an input */
#define WG2_NDO_STATUS_INPUT_OUT_OF_RANGE (1u << 1) /* fault: beyond the sanity limits */
#define WG2_NDO_STATUS_TIME_STEP_MISMATCH (1u << 2) /* fault: t - t_prev is not 1 / rate_hz */
#define WG2_NDO_STATUS_OUTSIDE_WORKSPACE (1u << 3)  /* not a fault: outside the certified box */
#define WG2_NDO_STATUS_NOT_INITIALISED (1u << 4)    /* no valid sample yet */
#define WG2_NDO_STATUS_NUMERICAL_FAULT (1u << 5)    /* fault: non-finite state (held) */
#define WG2_NDO_STATUS_FAULT_MASK                                                  \
  (WG2_NDO_STATUS_NON_FINITE_INPUT | WG2_NDO_STATUS_INPUT_OUT_OF_RANGE |          \
   WG2_NDO_STATUS_TIME_STEP_MISMATCH | WG2_NDO_STATUS_NUMERICAL_FAULT)

/* Creates an observer from a robot model file (NULL or "": the built-in WG2) and a certificate file.
 * On success *ndo is the new handle and WG2_NDO_OK is returned; otherwise *ndo is NULL and, when
 * `error` is not NULL, it receives a NUL-terminated message (truncated to error_size bytes). */
wg2_ndo_result wg2_ndo_create(const char* model_path, const char* certificate_path, wg2_ndo** ndo,
                              char* error, size_t error_size);

/* The same from the plain data of a header written by `wg2-design-gains --emit-header` (the model and
 * the certificate it holds go through the same gate). */
wg2_ndo_result wg2_ndo_create_from_gain_data(const wg2_gain_data* data, wg2_ndo** ndo, char* error,
                                             size_t error_size);

/* Joint count and loop rate [Hz]; 0 for a NULL handle. */
int wg2_ndo_dof(const wg2_ndo* ndo);
double wg2_ndo_rate_hz(const wg2_ndo* ndo);

/* One sample at time t [s] (its step from the previous one is checked against 1 / rate_hz). Output
 * pointers may be NULL when not wanted. Returns WG2_NDO_ERROR_ARGUMENT (and changes nothing) for a NULL
 * handle or input. Real-time safe. */
wg2_ndo_result wg2_ndo_step(wg2_ndo* ndo, double t, const double* q, const double* dq,
                            const double* tau, double* tau_d_hat, double* tau_fri_hat,
                            double* tau_int_hat, uint32_t* status);

/* Re-initialisation: the next valid sample restarts the estimate from zero. Real-time safe. */
wg2_ndo_result wg2_ndo_reset(wg2_ndo* ndo);

/* Frees the handle; NULL is allowed. */
void wg2_ndo_destroy(wg2_ndo* ndo);

/* "ok", "argument", "input", "refused", "internal". */
const char* wg2_ndo_result_string(wg2_ndo_result result);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* WG2_DRIVERS_WG2_NDO_H_ */
