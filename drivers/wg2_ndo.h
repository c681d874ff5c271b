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

/* Status bits of a step (observer/ndo.h, NdoStatus; docs/conventions.md section 9). Fault bits: the sample was not
 * used, the outputs hold the last good estimate, the observer resumes by itself. */
#define WG2_NDO_STATUS_OK 0u
#define WG2_NDO_STATUS_NON_FINITE_INPUT (1u << 0)   /* fault: NaN or Inf in an input */
#define WG2_NDO_STATUS_INPUT_OUT_OF_RANGE (1u << 1) /* fault: beyond the sanity limits */
#define WG2_NDO_STATUS_TIME_STEP_MISMATCH (1u << 2) /* fault: t - t_prev more than 5% off 1 / rate_hz */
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

/* How an observer compensates friction (paper eqs 10-13, docs/notation.md): NULL or "" for a field
 * keeps the model's choice. */
typedef struct wg2_ndo_options {
  const char* friction_form;      /* "original", "simplified" or "smooth" */
  const char* friction_placement; /* "inside" or "after" */
} wg2_ndo_options;

/* wg2_ndo_create with options (NULL: the defaults, as wg2_ndo_create). */
wg2_ndo_result wg2_ndo_create_with_options(const char* model_path, const char* certificate_path,
                                           const wg2_ndo_options* options, wg2_ndo** ndo,
                                           char* error, size_t error_size);

/* `count` consecutive samples through wg2_ndo_step, sample k's q at q[k * dof .. k * dof + dof - 1]
 * (row-major count x dof), and likewise for dq, tau and the outputs; t and status hold `count`
 * entries. Outputs may be NULL. Real-time safe (no allocation), as wg2_ndo_step. */
wg2_ndo_result wg2_ndo_step_many(wg2_ndo* ndo, size_t count, const double* t, const double* q,
                                 const double* dq, const double* tau, double* tau_d_hat,
                                 double* tau_fri_hat, double* tau_int_hat, uint32_t* status);

/* A recorded log (README.md, "File formats": t, q1..qn, dq1..dqn, tau1..taun and any further
 * columns), read and checked as wg2-replay reads it: a refused log's message names the file, row and column. */
typedef struct wg2_log wg2_log;

/* Reads a log of `dof` joints. On failure *log is NULL and `error` says why. Not real-time. */
wg2_ndo_result wg2_log_read(const char* path, int dof, wg2_log** log, char* error, size_t error_size);

/* A log of `samples` rows made from arrays (t [samples]; q, dq, tau [samples x dof, row-major]),
 * with the checks of wg2_log_read: times finite and strictly increasing ("row k" in messages, from
 * 1). `source` names it in messages (NULL: "arrays"). */
wg2_ndo_result wg2_log_create(const char* source, int dof, size_t samples, const double* t,
                              const double* q, const double* dq, const double* tau, wg2_log** log,
                              char* error, size_t error_size);

/* WG2_NDO_OK when an observer at rate_hz can run the log (as wg2-replay checks it): its median time
 * step is 1 / rate_hz within the step jitter the observer integrates (5%); steps beyond it (jitter,
 * dropped rows) are then held by the observer, each flagged with the time-step-mismatch status bit.
 * Otherwise WG2_NDO_ERROR_INPUT and the log's rate in `error`. */
wg2_ndo_result wg2_log_check_rate(const wg2_log* log, double rate_hz, char* error, size_t error_size);

/* Runs a whole log as wg2-replay does, to the bit: the log's rate checked against the certificate's,
 * then a fresh observer of the same certified gains and options (the Eigen::Dynamic observer
 * wg2-replay runs; wg2_ndo_step runs the fixed-size one of two joints, whose estimates agree with it
 * to about 1e-16 relative, not to the bit) over every row. Outputs [samples x dof, row-major] and
 * status [samples]; NULL skips one. The handle's own state is not touched. Not real-time. */
wg2_ndo_result wg2_ndo_replay_log(const wg2_ndo* ndo, const wg2_log* log, double* tau_d_hat,
                                  double* tau_fri_hat, double* tau_int_hat, uint32_t* status,
                                  char* error, size_t error_size);

/* Rows, joints and further columns; 0 for a NULL handle. */
size_t wg2_log_samples(const wg2_log* log);
int wg2_log_dof(const wg2_log* log);
int wg2_log_extra_count(const wg2_log* log);
/* The name of further column `column` (0-based), NULL when there is none. */
const char* wg2_log_extra_name(const wg2_log* log, int column);

/* Copies the columns out: t [samples], q, dq, tau [samples x dof, row-major]; NULL skips one. */
wg2_ndo_result wg2_log_copy(const wg2_log* log, double* t, double* q, double* dq, double* tau);
/* Further column `column` [samples]. */
wg2_ndo_result wg2_log_copy_extra(const wg2_log* log, int column, double* values);

void wg2_log_destroy(wg2_log* log);

/* A robot model (README.md, "File formats"; examples/wg2/wg2.yaml) for analysis: names, limits
 * and the rigid-body terms of M(q) ddq + C(q, dq) dq + G(q) (the one templated dynamics the observer runs, observer/dynamics.h).
 * Not real-time (the evaluations may allocate for more than two joints); one thread at a time. */
typedef struct wg2_model wg2_model;

/* Loads and validates a model file (NULL or "": the built-in WG2). Non-physical models are refused. */
wg2_ndo_result wg2_model_load(const char* path, wg2_model** model, char* error, size_t error_size);

int wg2_model_dof(const wg2_model* model);
const char* wg2_model_name(const wg2_model* model);
double wg2_model_rate_hz(const wg2_model* model);
/* Joint `joint`'s name, and its type ("revolute" or "prismatic"); NULL for a joint out of range. */
const char* wg2_model_joint_name(const wg2_model* model, int joint);
const char* wg2_model_joint_type(const wg2_model* model, int joint);

/* The certified workspace and limits of joint `joint` (0-based): q in [q_min, q_max] [rad or m],
 * |dq| <= dq_max [rad/s or m/s], |tau| <= torque_limit [N*m or N]. */
typedef struct wg2_joint_limits {
  double q_min, q_max, dq_max, torque_limit;
} wg2_joint_limits;
wg2_ndo_result wg2_model_joint_limits(const wg2_model* model, int joint, wg2_joint_limits* limits);

/* M(q) [dof x dof, row-major], C(q, dq) dq [dof] and G(q) [dof] at q, dq [dof]. */
wg2_ndo_result wg2_model_mass_matrix(wg2_model* model, const double* q, double* mass_matrix);
wg2_ndo_result wg2_model_coriolis(wg2_model* model, const double* q, const double* dq, double* c_dq);
wg2_ndo_result wg2_model_gravity(wg2_model* model, const double* q, double* gravity);

void wg2_model_destroy(wg2_model* model);

/* "ok", "argument", "input", "refused", "internal". */
const char* wg2_ndo_result_string(wg2_ndo_result result);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* WG2_DRIVERS_WG2_NDO_H_ */
